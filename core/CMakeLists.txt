# handeye::core — Eigen only (glog inside .cc files): transforms, rotations,
# dual quaternions, kinematics, the AX=YB frame mapping, statistics, closed
# forms; sim/: synthetic scenes.
handeye_add_library(core EXPORT core SOURCES
  rigid3.h pose_error.h pose_error.cc
  rotation.h rotation.cc
  dual_quaternion.h dual_quaternion.cc
  kinematics.h kinematics.cc
  camera.h camera.cc camera_models.h camera_jacobian.h camera_jacobian.cc
  camera_unproject.h camera_unproject.cc
  intrinsics_provenance.h
  target.h target.cc
  dataset.h dataset.cc
  rig.h rig.cc
  axyb_mapping.h
  statistics.h statistics.cc
  chi_square.h chi_square.cc
  target_symmetry.h target_symmetry.cc
  closed_form.h closed_form.cc closed_form_one_axis.cc
  diagnosis.h diagnosis.cc
  internal/closed_form_internal.h internal/closed_form_internal.cc
  sim/synthetic_axyb.h sim/synthetic_axyb.cc
  sim/synthetic_scene.h sim/synthetic_scene.cc sim/scene_options.cc
  sim/scene_camera.h sim/scene_camera.cc
  sim/synthetic_rig.h sim/synthetic_rig.cc
  sim/inverse_kinematics.h sim/inverse_kinematics.cc
  sim/planar_views.h sim/planar_views.cc
)
target_link_libraries(handeye_core PUBLIC Eigen3::Eigen PRIVATE glog::glog)
