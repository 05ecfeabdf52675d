// The diagnosis in the file's terms (tools/calib/diagnose.h): which key to
// change, or which import flag.
#include <cstdio>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "tools/calib/diagnose.h"

namespace handeye {
namespace {

std::string Factor(double scale) {
  return scale == 0.001 ? "0.001" : scale == 1000.0 ? "1000" : "1";
}

// "in mm (x0.001)" / "in m where the file says mm (x1000)".
std::string LengthUnitWords(double scale) {
  return scale == 0.001 ? "in millimetres: multiply them by 0.001"
                        : "in metres where millimetres were read: multiply "
                          "them by 1000";
}

std::string Join(const std::vector<std::string>& parts,
                 const char* separator) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) {
    out += (i == 0 ? "" : separator) + parts[i];
  }
  return out;
}

}  // namespace

std::string ChangesSentence(const Interpretation& in, Setup declared,
                            bool images, bool joints) {
  std::vector<std::string> parts;
  if (in.robot_inverted) {
    parts.push_back(
        "the robot poses are flange_from_base: give base_from_flange "
        "(invert every sample's base_from_flange, or re-import with "
        "--robot_pose=flange_from_base; --hand=base2gripper for "
        "opencv_pairs)");
  }
  if (in.camera_inverted) {
    parts.push_back(
        "the camera poses are target_from_camera: give camera_from_target "
        "(invert every sample's camera_from_target, or re-import with "
        "--camera_pose=target_from_camera; --camera=cam2target for "
        "opencv_pairs)");
  }
  if (in.setup != declared) {
    parts.push_back(std::string("the setup is ") + SetupName(in.setup) +
                    ", not " + SetupName(declared) + ": set 'setup: " +
                    SetupName(in.setup) + "'");
  }
  const double rs = in.robot_length_scale, cs = in.camera_length_scale;
  if (rs != 1.0 && rs == cs) {
    parts.push_back(
        std::string("every length of the file is ") + LengthUnitWords(rs) +
        (rs == 0.001 ? " (set 'units: {length: mm}', or re-import with "
                       "--metres_per_unit=0.001)"
                     : " (remove 'units: {length: mm}', or re-import with "
                       "--metres_per_unit=1)"));
  } else {
    if (rs != 1.0) {
      parts.push_back(
          std::string(joints ? "the robot model's lengths (DH a and d, "
                               "base and flange offsets) are "
                             : "the robot's lengths (the base_from_flange "
                               "translations) are ") +
          LengthUnitWords(rs) +
          (joints ? "" : " (or re-import with --metres_per_unit=" +
                             Factor(rs) + " for the robot poses)"));
    }
    if (cs != 1.0) {
      parts.push_back(
          std::string(images ? "the target's size (target.square, "
                               "target.marker or its points) is "
                             : "the camera's lengths (the camera_from_target "
                               "translations) are ") +
          LengthUnitWords(cs));
    }
  }
  if (in.angles_other_unit) {
    parts.push_back(
        "the angles (rotation vectors, joints) are in the other unit: swap "
        "'units.angle' (deg <-> rad; degrees read as radians)");
  }
  return Join(parts, "; and ");
}

std::string FixSentence(const Diagnosis& d, Setup declared, bool images,
                        bool joints) {
  if (d.ranked.empty()) return "not enough views to diagnose (need 3)";
  const InterpretationFit& best = d.Best();
  char residual[160];
  std::snprintf(residual, sizeof(residual), "%.3g deg / %.3g mm",
                best.rotation_rms * kRadToDeg, best.translation_rms * 1e3);
  if (!best.consistent) {
    const std::string changes =
        ChangesSentence(best.interpretation, declared, images, joints);
    return "no interpretation fits: the best (" +
           (changes.empty() ? std::string("as given") : changes) +
           ") leaves " + residual +
           "; the likely causes are robot and camera poses paired in the "
           "wrong order, outlier views or a wrong robot model";
  }
  // An equivalent interpretation with other pose directions or setup and
  // no more changes (a uniform rescale alone is not an alternative the
  // user would act on).
  std::string alternative;
  for (int k : best.equivalent) {
    const Interpretation& e = d.ranked[k].interpretation;
    if (!d.ranked[k].implausible.empty()) continue;
    // Only as simple an explanation as the best (not the best's changes
    // with an inverted pair on top).
    if (e.Changes(declared) > best.interpretation.Changes(declared)) continue;
    if (e.robot_inverted == best.interpretation.robot_inverted &&
        e.camera_inverted == best.interpretation.camera_inverted &&
        e.setup == best.interpretation.setup) {
      continue;
    }
    alternative = ChangesSentence(e, declared, images, joints);
    if (alternative.empty()) alternative = "the file as given";
    break;
  }
  const std::string changes =
      ChangesSentence(best.interpretation, declared, images, joints);
  if (changes.empty()) {
    return std::string("none: the data fit the file as given (") + residual +
           ")";
  }
  return changes + " (then " + residual + ")" +
         (alternative.empty()
              ? ""
              : "; or, equally well by the data alone: " + alternative);
}

}  // namespace handeye
