// verify.yaml (`handeye verify`, formats.md "Third round"): new views
// tested against a stored result.
#ifndef HANDEYE_IO_FORMATS_VERIFY_IO_H_
#define HANDEYE_IO_FORMATS_VERIFY_IO_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/formats/working_point_io.h"

namespace handeye {

inline constexpr char kVerifyFormat[] = "handeye-verify/1";

// One unknown's displacement, new minus stored, in the covariance tangent
// ([rx ry rz] right-perturbation rotation vector, [tx ty tz] in the parent
// frame). The stds are along the displacement's own direction.
struct VerifyDisplacement {
  std::string name;  // flange_from_camera, ...
  Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> std = Eigen::Matrix<double, 6, 1>::Zero();
  double rotation_deg = 0.0, rotation_std_deg = 0.0;
  double translation_mm = 0.0, translation_std_mm = 0.0;
  double chi2 = 0.0;  // 6 degrees of freedom
  double p_value = 1.0;
};

struct VerifyViewRow {
  std::string id;
  std::string status = "used";  // used | rejected | set_aside
  std::string reason;
  bool pose = false;            // pose-only: rot_deg / trans_mm
  double rms_px = 0.0;          // at the stored answer
  double rot_deg = 0.0, trans_mm = 0.0;
  int corners = 0;
  double chi2 = 0.0;
  int dof = 0;
  double p_value = 1.0;
};

struct VerifyFile {
  std::string result_path, result_sha256;
  std::string dataset_path, dataset_sha256;
  bool moved = false;
  double threshold = 1e-3;  // moved when p_value < threshold
  double p_value = 1.0;     // the displacement test (chi2, dof)
  double chi2 = 0.0;
  int dof = 0;
  // The views' residuals at the stored answer with its uncertainty
  // propagated: the sum of the per-view chi2 and its p-value.
  double residual_chi2 = 0.0;
  int residual_dof = 0;
  double residual_p_value = 1.0;
  int views_used = 0;
  double sigma_px = 0.0;      // the stored noise model's pixel sigma
  std::string noise_model;    // none | pose | joints
  VerifyDisplacement moved_transform;  // the unknown with the larger chi2
  std::vector<VerifyDisplacement> displacements;  // both unknowns
  std::vector<VerifyViewRow> views;
  std::vector<WorkingPoint> points;
  std::vector<std::string> notes;
};

std::string VerifyToYaml(const VerifyFile& file);
// Atomic (io/formats/atomic_file.h).
bool WriteVerify(const VerifyFile& file, const std::string& path,
                 std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_VERIFY_IO_H_
