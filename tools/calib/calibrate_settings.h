// The options of `handeye calibrate` as a user gives them (the command
// line's names and units: degrees, millimetres, pixels, method and loss
// names) and the CalibrateOptions they make, checked with one line naming
// the option. The command line and the Python module build their options
// through this one function, so that both refuse the same values with the
// same words.
#ifndef HANDEYE_TOOLS_CALIB_CALIBRATE_SETTINGS_H_
#define HANDEYE_TOOLS_CALIB_CALIBRATE_SETTINGS_H_

#include <string>

#include "tools/calib/calibrate.h"

namespace handeye {

struct CalibrateSettings {
  std::string method = "dq_two_step";
  bool refine = true;
  bool refine_robot = false;
  bool refine_intrinsics = false;
  // The user named refine_intrinsics (either way): then it decides alone;
  // else intrinsics calibrated from the same views are refined by default
  // (CalibrateOptions::refine_intrinsics_from_views).
  bool refine_intrinsics_given = false;
  std::string loss = "huber";
  double loss_scale_px = 1.0;
  double joint_sigma_deg = 0.0;
  double pose_sigma_deg = 0.0;
  double pose_sigma_mm = 0.0;
  std::string robot_noise = "auto";
  double pose_loss_scale_deg = 1.0;
  double pose_loss_scale_mm = 5.0;
  double qa_max_rms_px = 1.0;
  double qa_max_rotation_std_deg = 0.1;
  double qa_max_translation_std_mm = 1.0;
  double qa_min_sigma_ratio = 0.5;
  double qa_max_pose_rotation_deg = 0.5;
  double qa_max_pose_translation_mm = 5.0;
  double qa_max_robot_rotation_deg = 0.5;
  double qa_max_robot_translation_mm = 5.0;
  double qa_max_robot_joint_deg = 0.1;
  double qa_max_robot_deg = 1.0;
  double qa_max_robot_mm = 10.0;
  bool loo = true;
  // "NAME=VALUE[,...]": parameters held (tools/calib/calibrate_held.h).
  std::string fix;
};

// How a message names an option: the command line's
// "flag --loss: ..." / "flags --pose_sigma_deg and --pose_sigma_mm ...";
// the Python module's "option loss: ..." / "options pose_sigma_deg and
// pose_sigma_mm ...".
struct OptionStyle {
  std::string one = "flag ";
  std::string several = "flags ";
  std::string dash = "--";
};

// Sets options->method, refine, refine_options, qa and leave_one_out from
// `settings` (the other fields are left as they are). False with *error,
// one line naming the option in `style`, at the first unusable value.
bool CalibrateOptionsFromSettings(const CalibrateSettings& settings,
                                  const OptionStyle& style,
                                  CalibrateOptions* options,
                                  std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CALIBRATE_SETTINGS_H_
