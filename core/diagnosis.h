// Which convention mistake explains a dataset: the closed-form A_i X = Y B_i
// solved under every interpretation a user can get wrong, ranked by how
// well the data fit.
//
// The interpretations (io/formats/FORMATS.md, `handeye diagnose`):
//   robot poses   as given | inverted (flange_from_base given as
//                 base_from_flange; only when the samples give poses, not
//                 joints);
//   camera poses  as given | inverted (target_from_camera given as
//                 camera_from_target; only for measured target poses, not
//                 for the camera's own PnP);
//   setup         as declared | the other one;
//   robot length  x1 | x1000 | x0.001 (what the robot's lengths must be
//                 multiplied by);
//   camera length x1 | x1000 | x0.001 (the camera's translations, or for
//                 images the target's size: PnP's translation scales with it);
//   angle unit    as given | the other one (deg read as rad), when the
//                 caller supplies the poses read that way.
//
// The fit of one interpretation: the quaternion two-step closed form
// (core/closed_form.h; its LS translation is the better conditioned) on the
// interpretation's A_i, B_i, then per pose the rotation residual
// angle((R_Y R_Bi)^T R_Ai R_X) and the translation residual
// |R_Ai t_X + t_Ai - R_Y t_Bi - t_Y|. The translation residual is judged
// relative to the data's own length scale L (the RMS spread of the A and B
// translations), so a uniformly rescaled interpretation fits exactly as well
// as the original: the data cannot tell it apart, only the plausibility of
// the lengths can. Each residual is then divided by its noise scale, the
// smallest over all interpretations (the best one's) but at least a nominal
// floor, and the score is the RMS of the two ratios. Interpretations whose
// ratios agree within 10 % are `equivalent` (inverting the robot poses and
// swapping the setup give identical A_i for every dataset). Within a group
// the order is: plausible lengths first (camera-target distances 5 mm to
// 20 m, the robot, the camera and the target within 20 m of the base, a
// flange that moves at least 1 mm when it turns), then fewer changes, then
// the shorter robot-side unknown (a camera or a target on the flange sits
// within a metre of it).
#ifndef HANDEYE_CORE_DIAGNOSIS_H_
#define HANDEYE_CORE_DIAGNOSIS_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/rigid3.h"

namespace handeye {

struct Interpretation {
  bool robot_inverted = false;
  bool camera_inverted = false;
  Setup setup = Setup::kEyeInHand;
  double robot_length_scale = 1.0;
  double camera_length_scale = 1.0;
  bool angles_other_unit = false;  // deg read as rad (or the reverse)

  // Number of differences from `as_given` (the declared setup).
  int Changes(Setup declared) const;
  bool operator==(const Interpretation& other) const;
};

// One reading of the poses: index i of both lists is sample i (SI units,
// as the dataset reader returns them).
struct PoseReading {
  std::vector<Rigid3d> base_from_flange;
  std::vector<Rigid3d> camera_from_target;
};

struct DiagnosisInput {
  Setup declared_setup = Setup::kEyeInHand;
  PoseReading as_read;
  // The poses read with the file's angle unit swapped; used only when
  // has_other_angle_reading.
  bool has_other_angle_reading = false;
  PoseReading other_angle_reading;
  bool robot_poses_given = true;     // false: joints (no inversion)
  bool camera_poses_measured = false;  // true: pose-only (inversion applies)
};

struct DiagnosisOptions {
  // Noise floors: the rotation residual (rad) and the translation residual
  // relative to the data's length scale below which a fit is "noise".
  double rotation_noise_floor = 0.05 * M_PI / 180.0;
  double relative_translation_floor = 2e-3;
  // `consistent`: both ratios at most this, the rotation RMS at most
  // max_rotation_rms and the relative translation RMS at most
  // max_relative_translation.
  double consistent_ratio = 3.0;
  double max_rotation_rms = 5.0 * M_PI / 180.0;
  double max_relative_translation = 0.1;
  // Plausible magnitudes (metres).
  double max_distance_m = 20.0;
  double min_camera_target_m = 0.005;
  double min_flange_travel_m = 1e-3;
  double max_robot_side_m = 2.0;
};

struct InterpretationFit {
  Interpretation interpretation;
  bool solved = false;
  double rotation_rms = 0.0;      // rad
  double translation_rms = 0.0;   // m (the interpretation's lengths)
  double relative_translation = 0.0;  // translation_rms / length scale
  double rotation_ratio = 0.0;    // rotation_rms / its noise scale
  double translation_ratio = 0.0;
  double score = 0.0;
  bool consistent = false;
  // Empty when the lengths are plausible, else why not.
  std::string implausible;
  Rigid3d robot_side, world_side;  // named (core/axyb_mapping.h)
  // Indices (into Diagnosis::ranked) of the fits the data cannot tell
  // apart from this one.
  std::vector<int> equivalent;
};

struct Diagnosis {
  std::vector<InterpretationFit> ranked;  // best first
  int as_given_index = -1;                // into ranked
  double rotation_noise = 0.0;            // the noise scales used
  double relative_translation_noise = 0.0;
  const InterpretationFit& Best() const { return ranked.front(); }
  bool AnyConsistent() const {
    return !ranked.empty() && ranked.front().consistent;
  }
};

// Every applicable interpretation, fitted and ranked. Needs at least 3
// samples (fewer: an empty `ranked`). The lists of `input` must have equal
// lengths.
Diagnosis DiagnoseInterpretations(const DiagnosisInput& input,
                                  const DiagnosisOptions& options);

// The poses of `reading` under `interpretation`'s pose directions and
// length scales (not the setup, not the angle reading).
PoseReading ApplyInterpretation(const Interpretation& interpretation,
                                const PoseReading& reading);

}  // namespace handeye

#endif  // HANDEYE_CORE_DIAGNOSIS_H_
