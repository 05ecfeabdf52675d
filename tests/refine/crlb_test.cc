// The Cramer-Rao bound against the covariance Refine reports at the truth
// (the same model evaluated by an independent path), its monotonicity in
// the nuisance parameters, and its refusals.
#include "refine/crlb.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/kinematics.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::MakeScene;

constexpr double kDeg = M_PI / 180.0;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

// |a - b| entrywise, relative to the geometric mean of the diagonals.
double RelativeDifference(const Matrix12d& a, const Eigen::MatrixXd& b) {
  double worst = 0.0;
  for (int i = 0; i < 12; ++i) {
    for (int k = 0; k < 12; ++k) {
      const double scale = std::sqrt(a(i, i) * a(k, k));
      worst = std::max(worst, std::abs(a(i, k) - b(i, k)) / scale);
    }
  }
  return worst;
}

// The smallest eigenvalue of a - b relative to the largest of b.
double MinRelativeEigenvalue(const Matrix12d& a, const Matrix12d& b) {
  // Normalise by b's diagonal so that radians and metres weigh alike.
  const Eigen::Matrix<double, 12, 1> s =
      b.diagonal().cwiseSqrt().cwiseInverse();
  const Matrix12d d = s.asDiagonal() * (a - b) * s.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Matrix12d>(d).eigenvalues()[0];
}

Eigen::MatrixXd RefineCovarianceAtTruth(const Dataset& dataset,
                                        const SceneTruth& truth,
                                        RefineOptions options,
                                        double pixel_sigma,
                                        RefineSummary* summary) {
  options.known_pixel_sigma = pixel_sigma;
  RefineResult result;
  EXPECT_TRUE(Refine(
      dataset, {truth.robot_side, truth.world_side}, options, &result, summary))
      << summary->message;
  EXPECT_TRUE(result.covariance.ok()) << result.covariance.message;
  return result.covariance.covariance.topLeftCorner(12, 12);
}

class PixelOnlyTest : public ::testing::TestWithParam<bool> {};

// Pose-only robot reports (FixedCameraCornerCost) and joint readings
// (the kinematic chain) both give Refine's covariance at the truth.
TEST_P(PixelOnlyTest, IsTheCovarianceOfTheRefinementAtTheTruth) {
  const bool use_joints = GetParam();
  for (handeye::Setup setup :
       {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    Dataset dataset;
    SceneTruth truth;
    MakeScene(setup, 12, use_joints, &dataset, &truth);
    if (HasFatalFailure()) return;
    CrlbOptions options;
    options.pixel_sigma = 0.3;
    Matrix12d bound;
    std::string error;
    ASSERT_TRUE(CramerRaoBound(dataset, truth, options, &bound, &error))
        << error;
    RefineSummary summary;
    const Eigen::MatrixXd reported =
        RefineCovarianceAtTruth(dataset, truth, RefineOptions(), 0.3, &summary);
    EXPECT_LT(RelativeDifference(bound, reported), 1e-6) << SetupName(setup);
    // The bound scales with the pixel variance.
    options.pixel_sigma = 0.6;
    Matrix12d doubled;
    ASSERT_TRUE(CramerRaoBound(dataset, truth, options, &doubled, &error));
    EXPECT_LT(RelativeDifference(bound, doubled / 4.0), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(RobotReports,
                         PixelOnlyTest,
                         ::testing::Values(false, true));

TEST(CrlbTest, JointNoiseOnlyAddsUncertainty) {
  Dataset dataset;
  SceneTruth truth;
  MakeScene(Setup::kEyeInHand, 15, true, &dataset, &truth);
  if (HasFatalFailure()) return;
  CrlbOptions options;
  options.pixel_sigma = 0.3;
  Matrix12d pixel_only, tiny, noisy, noisier;
  std::string error;
  ASSERT_TRUE(CramerRaoBound(dataset, truth, options, &pixel_only, &error));
  options.joint_sigma_rad = 1e-7 * kDeg;
  ASSERT_TRUE(CramerRaoBound(dataset, truth, options, &tiny, &error));
  options.joint_sigma_rad = 0.01 * kDeg;
  ASSERT_TRUE(CramerRaoBound(dataset, truth, options, &noisy, &error));
  options.joint_sigma_rad = 0.05 * kDeg;
  ASSERT_TRUE(CramerRaoBound(dataset, truth, options, &noisier, &error));
  // A negligible prior width is the exact-joint bound.
  EXPECT_LT(RelativeDifference(pixel_only, tiny), 1e-6);
  // More noise: a larger bound in the positive semi-definite order, and
  // strictly larger in trace.
  EXPECT_GT(MinRelativeEigenvalue(noisy, pixel_only), -1e-9);
  EXPECT_GT(MinRelativeEigenvalue(noisier, noisy), -1e-9);
  EXPECT_GT(noisy.trace(), 1.05 * pixel_only.trace());
  EXPECT_GT(noisier.trace(), 1.5 * noisy.trace());
}

// With the DH offsets the refinement keeps free, the bound is Refine's
// covariance of X and Y with refine_robot at the truth; freeing every
// offset is refused as rank deficient.
TEST(CrlbTest, FreeDhOffsetsMatchTheDhRefinement) {
  Dataset dataset;
  SceneTruth truth;
  MakeScene(Setup::kEyeInHand, 20, true, &dataset, &truth, 11);
  if (HasFatalFailure()) return;
  RefineOptions refine;
  refine.refine_robot = true;
  RefineSummary summary;
  const Eigen::MatrixXd reported =
      RefineCovarianceAtTruth(dataset, truth, refine, 0.3, &summary);
  ASSERT_FALSE(summary.fixed.empty());
  const char* const kinds[kDhParametersPerJoint] = {"a", "alpha", "d", "theta"};
  const int n = kDhParametersPerJoint * truth.robot.NumJoints();
  CrlbOptions options;
  options.pixel_sigma = 0.3;
  options.dh_free.assign(n, true);
  for (const FixedParameter& f : summary.fixed) {
    for (int i = 0; i < n; ++i) {
      if (f.name == "robot.joint" +
                        std::to_string(i / kDhParametersPerJoint + 1) + "." +
                        kinds[i % kDhParametersPerJoint]) {
        options.dh_free[i] = false;
      }
    }
  }
  Matrix12d with_dh, known_arm;
  std::string error;
  ASSERT_TRUE(CramerRaoBound(dataset, truth, options, &with_dh, &error))
      << error;
  EXPECT_LT(RelativeDifference(with_dh, reported), 1e-4);
  CrlbOptions known;
  known.pixel_sigma = 0.3;
  ASSERT_TRUE(CramerRaoBound(dataset, truth, known, &known_arm, &error));
  EXPECT_GT(MinRelativeEigenvalue(with_dh, known_arm), -1e-9);
  EXPECT_GT(with_dh.trace(), known_arm.trace());

  options.dh_free.assign(n, true);
  EXPECT_FALSE(CramerRaoBound(dataset, truth, options, &with_dh, &error));
  EXPECT_THAT(error, HasSubstr("rank deficient"));
}

TEST(CrlbTest, RefusesInvalidOptionsAndMissingJoints) {
  Dataset dataset;
  SceneTruth truth;
  MakeScene(Setup::kEyeInHand, 6, false, &dataset, &truth);
  if (HasFatalFailure()) return;
  Matrix12d bound;
  std::string error;
  CrlbOptions options;
  options.pixel_sigma = 0.0;
  EXPECT_FALSE(CramerRaoBound(dataset, truth, options, &bound, &error));
  EXPECT_THAT(error, HasSubstr("pixel_sigma"));
  options.pixel_sigma = 0.3;
  options.dh_free = {true, false};
  EXPECT_FALSE(CramerRaoBound(dataset, truth, options, &bound, &error));
  EXPECT_THAT(error, HasSubstr("dh_free"));
  options.dh_free.clear();
  options.joint_sigma_rad = 0.01 * kDeg;  // pose-only samples
  EXPECT_FALSE(CramerRaoBound(dataset, truth, options, &bound, &error));
  EXPECT_THAT(error, HasSubstr("joint readings"));
  options.joint_sigma_rad = 0.0;
  Dataset renamed = dataset;
  renamed.samples[2].id = "nowhere";
  EXPECT_FALSE(CramerRaoBound(renamed, truth, options, &bound, &error));
  EXPECT_THAT(error, HasSubstr("nowhere"));
}

}  // namespace
}  // namespace handeye
