// Internal to the refinement: the covariance report of a matrix computed
// elsewhere than ComputeCovariance (refine/covariance.h), e.g. the
// sandwich of refine/internal/sandwich_covariance.h. Defined in
// refine/covariance.cc beside ComputeCovariance, whose report it shares.
#ifndef HANDEYE_REFINE_INTERNAL_COVARIANCE_REPORT_H_
#define HANDEYE_REFINE_INTERNAL_COVARIANCE_REPORT_H_

#include <vector>

#include <Eigen/Core>
#include <ceres/problem.h>

#include "refine/covariance.h"

namespace handeye {

// `covariance` is over the free coordinates of `blocks` in `problem`, in
// the order ComputeCovariance labels them (SI, tangent space); it is
// scaled by options.variance_scale.
bool ReportCovariance(ceres::Problem* problem,
                      const std::vector<LabeledBlock>& blocks,
                      const CovarianceOptions& options,
                      const Eigen::MatrixXd& covariance,
                      CovarianceReport* report);

}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_COVARIANCE_REPORT_H_
