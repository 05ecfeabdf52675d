# handeye::formats — + yaml-cpp, OpenSSL libcrypto, urdfdom and tinyxml2
# (private), no OpenCV: dataset, result and report-data files, URDF robot
# models, YAML/JSON reading and writing, atomic writes, SHA-256.
handeye_add_library(formats EXPORT formats SOURCES
  atomic_file.h atomic_file.cc
  camera_file.h camera_file.cc
  input_file.h input_file.cc
  temp_files.h temp_files.cc
  internal/read_input.cc internal/yaml_reader_checks.cc
  sha256.h sha256.cc
  json_writer.h json_writer.cc
  internal/yaml_writer.h internal/yaml_writer.cc
  internal/yaml_reader.h internal/yaml_reader.cc
  internal/yaml_reader_models.cc internal/yaml_reader_urdf.cc
  internal/yaml_reader_rig.h internal/yaml_reader_rig.cc
  internal/camera_provenance_io.h internal/camera_provenance_io.cc
  dataset_io.h dataset_io.cc dataset_write.cc
  dataset_angle_unit.h dataset_angle_unit.cc
  diagnose_io.h diagnose_io.cc
  verify_io.h verify_io.cc
  working_point_io.h working_point_io.cc internal/working_point_writer.h
  result_io.h result_writer.cc result_reader.cc result_reader_rig.cc
  internal/result_parser.h
  report_data.h report_data_io.h report_data_io.cc
  report_next_views_io.cc
  candidates_io.h candidates_io.cc
  plan_io.h plan_io.cc
  urdf_chain.h urdf_chain.cc
  internal/urdf_diagnose.h internal/urdf_diagnose.cc
)
target_link_libraries(handeye_formats PUBLIC handeye::core
                      PRIVATE yaml-cpp OpenSSL::Crypto urdfdom::urdfdom_model
                              tinyxml2::tinyxml2 glog::glog)
