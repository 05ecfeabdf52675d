# handeye::calib — the pipeline behind `handeye calibrate` as a library that
# joins io/ and refine/: detection and PnP, closed forms, refinement,
# leave-one-view-out, motion diversity, the QA verdict, the report data. No
# printing, no gflags.
handeye_add_library(calib EXPORT calib SOURCES
  pipeline.h pipeline.cc
  calibrate.h calibrate.cc calibrate_noise.h calibrate_noise.cc
  intrinsics_plan.h intrinsics_plan.cc camera_or_robot.h camera_or_robot.cc
  calibrate_rig.h calibrate_rig.cc
  calibrate_conventions.h calibrate_conventions.cc
  internal/rig_labels.h internal/rig_labels.cc
  internal/rig_leave_one_out.h internal/rig_leave_one_out.cc
  leave_one_out.h leave_one_out.cc
  noise_model_loo.h noise_model_loo.cc
  motion_diversity.h motion_diversity.cc
  diagnose.h diagnose.cc diagnose_text.cc
  qa_verdict.h qa_verdict.cc plausibility.h plausibility.cc
  chain_evaluation.h chain_evaluation.cc
  report_builder.h report_builder.cc report_loo.cc report_assemble.cc
  report_next_views.cc
  calibrate_outputs.h calibrate_outputs.cc
  calibrate_held.h calibrate_held.cc
  result_files.h result_files.cc
  calibrate_settings.h calibrate_settings.cc
  plan.h plan.cc plan_problem.cc plan_sampling.cc
  progress.h progress.cc
  stored_calibration.h stored_calibration.cc
  working_points.h working_points.cc
  verify.h verify.cc internal/verify_views.h internal/verify_views.cc
)
target_link_libraries(handeye_calib PUBLIC handeye::core handeye::refine
                      handeye::formats handeye::vision handeye::report
                      PRIVATE glog::glog)
