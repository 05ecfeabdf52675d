# handeye::import — + formats: the importers of public layouts (ViSP,
# ROS-Industrial, Tabb, CSV), each in its own file.
handeye_add_library(import EXPORT import SOURCES
  importers.h importers.cc
  internal/import_util.h internal/import_util.cc
  import_visp.cc import_industrial.cc import_tabb.cc import_csv.cc
)
target_link_libraries(handeye_import PUBLIC handeye::formats
                      PRIVATE yaml-cpp glog::glog)
