# handeye::refine — + Ceres. Cost functors, manifolds, the refinement problem,
# identifiability, covariance. Never includes io/.
add_library(handeye_refine
  rotation_manifold.h rotation_manifold.cc
  cost_functions.h kinematic_corner_cost.h analytic_corner_cost.h
  parameter_labels.h
  identifiability.h identifiability.cc
  covariance.h covariance.cc
  crlb.h crlb.cc
  refinement.h refinement.cc
  refinement_problem.h refinement_problem.cc refinement_problem_output.cc
)
add_library(handeye::refine ALIAS handeye_refine)
set_target_properties(handeye_refine PROPERTIES EXPORT_NAME refine)
target_include_directories(handeye_refine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handeye>)
target_link_libraries(handeye_refine PUBLIC handeye::core Ceres::ceres
                      PRIVATE glog::glog)

install(TARGETS handeye_refine EXPORT handeyeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handeye/refine
        FILES_MATCHING PATTERN "*.h")
