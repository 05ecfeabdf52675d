// Internal to the refinement: the camera-to-camera transforms of a rig
// appended to its covariance report (refine/rig_refinement.h).
#ifndef HANDEYE_REFINE_INTERNAL_RIG_DERIVED_H_
#define HANDEYE_REFINE_INTERNAL_RIG_DERIVED_H_

#include <vector>

#include "refine/rig_refinement.h"

namespace handeye {
namespace internal {

// Appends each derived transform's rows to the covariance report:
// Sigma_aug = L Sigma L^T with L = [I; J_1; ...], J the
// CameraFromCameraJacobian of the pair (the cameras' rows first in the
// report, 6 each, in dataset order).
void PropagateDerived(const std::vector<RigDerived>& derived,
                      const std::vector<Rigid3d>& cameras,
                      CovarianceReport* report);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_RIG_DERIVED_H_
