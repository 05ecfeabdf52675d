# handeye::import — + formats: the importers of public layouts (ViSP,
# ROS-Industrial, Tabb, CSV), each in its own file; + tinyxml2 (private)
# for ViSP's XML camera files.
handeye_add_library(import EXPORT import SOURCES
  importers.h importers.cc
  internal/import_util.h internal/import_util.cc
  internal/import_rotation.h internal/import_rotation.cc
  internal/import_xml.h internal/import_xml.cc
  import_visp.cc
  internal/visp_readers.h internal/visp_camera.cc internal/visp_target.cc
  import_industrial.cc import_tabb.cc import_csv.cc
  import_streams.h import_streams.cc
  internal/opencv_yaml.h internal/opencv_yaml.cc
  import_opencv_pairs.cc import_detections.cc
  internal/pose_stream.h internal/pose_stream.cc
  internal/clock_offset.h internal/clock_offset.cc
  import_folder.cc internal/pose_layout.h internal/pose_layout.cc
  import_ros_samples.cc import_industrial_kinematic.cc
)
target_link_libraries(handeye_import PUBLIC handeye::formats
                      PRIVATE yaml-cpp tinyxml2::tinyxml2 glog::glog)
