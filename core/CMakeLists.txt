# handeye::core — Eigen only (glog inside .cc files).
add_library(handeye_core
  rigid3.h
  rotation.h rotation.cc
  dual_quaternion.h dual_quaternion.cc
  kinematics.h kinematics.cc
  camera.h
  target.h target.cc
  dataset.h dataset.cc
  synthetic_axyb.h synthetic_axyb.cc
  target_symmetry.h target_symmetry.cc
)
# [closed-form sources]
target_sources(handeye_core PRIVATE
  closed_form.h closed_form.cc
  closed_form_internal.h closed_form_internal.cc)
# [camera / target / scene sources]
target_sources(handeye_core PRIVATE synthetic_scene.h synthetic_scene.cc)
add_library(handeye::core ALIAS handeye_core)
set_target_properties(handeye_core PROPERTIES EXPORT_NAME core)
target_include_directories(handeye_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handeye>)
target_link_libraries(handeye_core PUBLIC Eigen3::Eigen PRIVATE glog::glog)

install(TARGETS handeye_core EXPORT handeyeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handeye/core
        FILES_MATCHING PATTERN "*.h")
