// Parameters held at a value: given by the user (`--fix`), or chosen by the
// refinement for a direction the data do not determine (the translation
// along the axis of a SCARA's rotations).
#ifndef HANDEYE_REFINE_FIXED_PARAMETERS_H_
#define HANDEYE_REFINE_FIXED_PARAMETERS_H_

#include <string>
#include <vector>

#include "refine/parameter_labels.h"

namespace handeye {

// A parameter to hold, named as in the covariance labels
// ("flange_from_camera.tz", "camera.fx", "robot.joint2.d"), its value in
// the unit the console prints (mm, deg, px; the label's unit).
struct HeldValue {
  std::string name;
  double human_value = 0.0;
};

// A parameter held during a refinement: its value in SI and in its unit,
// and who chose it (kFixSourceUser / kFixSourceClosedForm).
struct HeldRecord {
  std::string name;
  double value = 0.0;  // SI
  double human_value = 0.0;
  std::string unit;
  std::string source;
};

// The source written for a value held by the user, and for one chosen by
// the refinement.
inline constexpr const char* kFixSourceUser = "--fix";
inline constexpr const char* kFixSourceClosedForm =
    "none given: set to the closed form's value";

// A direction of the pose parameters the data do not determine.
struct UnobservableDirection {
  // "flange_from_camera.tz - base_from_target.tz": the combination along
  // which the data are blind (weights in SI, the largest 1).
  std::string direction;
  std::vector<std::string> parameters;  // with a weight of at least 0.1
  std::vector<double> weights;          // same order
  std::string fixed;                    // the parameter held
  double value = 0.0;                   // its value, SI
  double human_value = 0.0;             // and in its unit
  std::string unit;
  std::string source;                   // kFixSourceUser / ...ClosedForm
};

// A user's value checked against the data: the rise of the whitened
// residual (chi-square, `dof` degrees of freedom) when the held values are
// freed, against its 99.9 % quantile.
struct HeldValueCheck {
  std::vector<std::string> names;
  double chi2 = 0.0;
  int dof = 0;
  double threshold = 0.0;
  bool consistent = true;
};

// Finds `name` among the coordinates of `blocks`: false when absent.
bool FindLabel(const std::vector<LabeledBlock>& blocks,
               const std::string& name, int* block, int* coordinate);
// Every coordinate name of `blocks`, comma-separated, for a refusal.
std::string AllLabelNames(const std::vector<LabeledBlock>& blocks);
// "a + b", "a - 0.50 b": a direction's text from its parameters and
// weights (largest |weight| first in the input order, scaled to 1).
std::string DirectionText(const std::vector<std::string>& parameters,
                          const std::vector<double>& weights);

}  // namespace handeye

#endif  // HANDEYE_REFINE_FIXED_PARAMETERS_H_
