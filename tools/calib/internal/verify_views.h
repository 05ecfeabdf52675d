// Internal to tools/calib/verify.cc: each new view's residuals at the
// stored answer with the stored uncertainty and robot component propagated
// (the per-view chi2 and the residual test of tools/calib/verify.h).
#ifndef HANDEYE_TOOLS_CALIB_INTERNAL_VERIFY_VIEWS_H_
#define HANDEYE_TOOLS_CALIB_INTERNAL_VERIFY_VIEWS_H_

#include <string>

#include <Eigen/Core>

#include "core/dataset.h"
#include "tools/calib/stored_calibration.h"

namespace handeye {
namespace internal {

struct ViewTest {
  bool pose = false;   // a pose-only sample
  int corners = 0;
  double rms_px = 0.0;  // at the stored answer
  double rot_deg = 0.0, trans_mm = 0.0;
  double chi2 = 0.0;
  int dof = 0;
  // The view's share of the residual test over every view (Woodbury, with
  // D = I + J_robot S J_robot^T): r^T D^-1 r, J^T D^-1 r, J^T D^-1 J.
  double s = 0.0;
  Vector12d a = Vector12d::Zero();
  Matrix12d m = Matrix12d::Zero();
};

// The test of `sample` of `dataset` (the stored camera and robot in it).
// False with *reason when it cannot be formed (a corner behind the camera,
// no robot pose, a pose-only sample without the stored pose sigmas).
bool TestView(const StoredCalibration& stored, const Dataset& dataset,
              const Sample& sample, ViewTest* test, std::string* reason);

// The residual test over every view from their shares: the chi2 of all
// residuals at the stored answer with the stored covariance P shared,
// s - a^T (P^-1 + M)^-1 a.
double ResidualChi2(const Matrix12d& covariance, double s, const Vector12d& a,
                    const Matrix12d& m);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_INTERNAL_VERIFY_VIEWS_H_
