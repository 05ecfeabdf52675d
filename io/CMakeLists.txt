# handeye::io — dataset and result files (yaml-cpp), atomic writes, SHA-256.
# Later: target detection, PnP, intrinsics, importers, report, rendering
# (OpenCV), added through target_sources below.
add_library(handeye_io
  atomic_file.h atomic_file.cc
  sha256.h sha256.cc
  yaml_writer.h yaml_writer.cc
  yaml_reader.h yaml_reader.cc yaml_reader_models.cc
  dataset_io.h dataset_io.cc
  result_io.h result_io.cc
)
# [detection / render sources]
target_sources(handeye_io PRIVATE
  render.h render.cc
  circle_grid.h circle_grid.cc
  detect.h detect.cc
  pnp.h pnp.cc
  aruco.h aruco.cc
  marker_edges.h marker_edges.cc
  intrinsics.h intrinsics.cc
)
target_link_libraries(handeye_io PUBLIC handeye_opencv::core
                      handeye_opencv::imgproc handeye_opencv::calib3d
                      handeye_opencv::imgcodecs handeye_opencv::aruco)
# [importer sources]
target_sources(handeye_io PRIVATE
  importers.h importers.cc
  import_util.h import_util.cc
  import_visp.cc import_industrial.cc import_tabb.cc import_csv.cc
)
# [report data and overlay sources]
target_sources(handeye_io PRIVATE
  report_data.h report_data_io.h report_data_io.cc
  overlay.h overlay.cc
)
# [report html sources]
target_sources(handeye_io PRIVATE
  report_html.h report_html.cc
  report_html_answer.cc report_html_sections.h report_html_sections.cc
  report_html_plots.h report_html_residual_plots.cc
  report_html_model_plots.cc report_html_view_plots.cc
  report_html_util.h report_html_util.cc
  report_svg.h report_svg.cc
)
add_library(handeye::io ALIAS handeye_io)
set_target_properties(handeye_io PROPERTIES EXPORT_NAME io)
target_include_directories(handeye_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handeye>)
target_link_libraries(handeye_io PUBLIC handeye::core PRIVATE yaml-cpp glog::glog)

install(TARGETS handeye_io EXPORT handeyeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# yaml_reader.h includes yaml-cpp, a private dependency: not installed.
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handeye/io
        FILES_MATCHING PATTERN "*.h" PATTERN "yaml_reader.h" EXCLUDE)
