# handeye::refine — + Ceres. Cost functors, the pose manifold, the refinement
# problem, identifiability, covariance, the Cramer-Rao bound. Never includes
# io/.
handeye_add_library(refine EXPORT refine SOURCES
  pose_manifold.h pose_manifold.cc
  internal/pose_subset_manifold.h internal/pose_subset_manifold.cc
  fixed_parameters.h fixed_parameters.cc
  internal/stacked_cost.h
  internal/cost_functions.h internal/pose_costs.h
  internal/kinematic_corner_cost.h internal/analytic_corner_cost.h
  parameter_labels.h
  internal/identifiability.h internal/identifiability.cc
  covariance.h covariance.cc
  crlb.h crlb.cc
  view_information.h view_information.cc
  refinement.h refinement.cc
  rig_refinement.h rig_refinement.cc
  internal/refinement_problem.h internal/refinement_problem.cc
  internal/refinement_problem_output.cc
  internal/noise_estimation.h internal/noise_estimation.cc
  internal/model_choice.h
  internal/refinement_pipeline.h internal/refinement_pipeline.cc
  internal/held_directions.h internal/held_directions.cc
  internal/refinement_stages.h internal/refinement_stages.cc
  internal/robot_noise_score.h internal/robot_noise_score.cc
  internal/outlier_thresholds.h internal/outlier_thresholds.cc
  internal/outlier_rejection.h internal/outlier_rejection.cc
  internal/problem_size.h
  internal/rig_derived.h internal/rig_derived.cc
  internal/leave_one_out_steps.h internal/leave_one_out_steps.cc
  internal/sandwich_covariance.h internal/sandwich_covariance.cc
  internal/covariance_report.h
  noise_model.h noise_model.cc
  unknowns_prior.h unknowns_prior.cc
)
target_link_libraries(handeye_refine PUBLIC handeye::core Ceres::ceres
                      PRIVATE glog::glog)
