// Samples that carry only camera_from_target (no corners): the robust loss
// and the rejection apply to them, each reports its residual in degrees and
// millimetres, and their noise is estimated as the pose_rotation /
// pose_translation components instead of fixed weights.
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"

namespace handeye {
namespace {

using testing::GaussianVector;
using testing::PerturbedStart;

constexpr double kDeg = M_PI / 180.0;
constexpr double kRotationNoise = 0.1 * kDeg;  // per axis
constexpr double kTranslationNoise = 1e-3;     // m per axis

// 40 pose-only samples: the scene's true camera_from_target with noise.
void MakePoseOnly(Dataset* dataset, SceneTruth* truth) {
  testing::MakeScene(Setup::kEyeInHand, 40, /*use_joints=*/false, dataset,
                     truth, /*seed=*/31);
  for (size_t i = 0; i < dataset->samples.size(); ++i) {
    Sample& s = dataset->samples[i];
    s.corners.clear();
    const Rigid3d& exact = truth->views[i].camera_from_target;
    s.camera_from_target = Rigid3d::FromRotationTranslation(
        exact.RotationMatrix() * ExpSO3(GaussianVector(kRotationNoise)),
        exact.translation + GaussianVector(kTranslationNoise));
  }
}

const NoiseComponent* FindComponent(const RefineSummary& summary,
                                    const std::string& name) {
  for (const NoiseComponent& c : summary.noise) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

TEST(PoseSamplesTest, GrossOutlierPairIsRejectedAndChangesNothing) {
  Dataset clean;
  SceneTruth truth;
  MakePoseOnly(&clean, &truth);
  ASSERT_EQ(clean.samples.size(), 40u);
  Dataset with_outlier = clean;
  const int bad = 7;
  const std::string bad_id = with_outlier.samples[bad].id;
  Rigid3d& pose = *with_outlier.samples[bad].camera_from_target;
  pose = Rigid3d::FromRotationTranslation(
      pose.RotationMatrix() *
          ExpSO3(Eigen::Vector3d(10.0, -6.0, 3.0).normalized() * 12 * kDeg),
      pose.translation + Eigen::Vector3d(0.09, 0.06, -0.05));
  Dataset without = clean;
  without.samples.erase(without.samples.begin() + bad);

  const RefineOptions options;
  const RefineInput start = PerturbedStart(truth, 0.5 * kDeg, 0.005);
  RefineResult a, b;
  RefineSummary sa, sb;
  ASSERT_TRUE(Refine(with_outlier, start, options, &a, &sa)) << sa.message;
  ASSERT_TRUE(Refine(without, start, options, &b, &sb)) << sb.message;

  ASSERT_EQ(sa.rejected_views.size(), 1u)
      << sa.rejected_views[0].sample_id << ": " << sa.rejected_views[0].reason;
  EXPECT_EQ(sa.rejected_views[0].sample_id, bad_id);
  EXPECT_NE(sa.rejected_views[0].reason.find("outlier pose pair"),
            std::string::npos)
      << sa.rejected_views[0].reason;
  EXPECT_TRUE(sb.rejected_views.empty());
  // The rejected pair's own residual, in degrees and millimetres.
  bool found = false;
  for (const SampleResidual& s : sa.samples) {
    EXPECT_TRUE(s.pose);
    EXPECT_EQ(s.rms_px, 0.0);
    if (s.sample_id != bad_id) continue;
    found = true;
    EXPECT_FALSE(s.used);
    EXPECT_GT(s.rot_deg, 8.0);
    EXPECT_GT(s.trans_mm, 80.0);
  }
  EXPECT_TRUE(found);

  // The same answer as without the pair: within 1% of its sigma.
  ASSERT_TRUE(a.covariance.ok()) << a.covariance.message;
  Eigen::Matrix<double, 12, 1> difference;
  difference << PoseTangentError(a.robot_side, b.robot_side),
      PoseTangentError(a.world_side, b.world_side);
  for (int i = 0; i < 12; ++i) {
    EXPECT_LT(std::abs(difference[i]),
              0.01 * std::sqrt(a.covariance.covariance(i, i)))
        << a.covariance.labels[i];
  }
}

TEST(PoseSamplesTest, PoseNoiseIsEstimatedInItsOwnUnits) {
  Dataset dataset;
  SceneTruth truth;
  MakePoseOnly(&dataset, &truth);
  RefineResult result;
  RefineSummary summary;
  ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                     RefineOptions(), &result, &summary))
      << summary.message;
  EXPECT_EQ(summary.noise_model, RobotNoise::kNone);
  EXPECT_EQ(FindComponent(summary, "pixel"), nullptr);
  const NoiseComponent* rotation = FindComponent(summary, "pose_rotation");
  const NoiseComponent* translation =
      FindComponent(summary, "pose_translation");
  ASSERT_NE(rotation, nullptr);
  ASSERT_NE(translation, nullptr);
  EXPECT_EQ(rotation->unit, "deg");
  EXPECT_EQ(translation->unit, "mm");
  EXPECT_TRUE(rotation->estimated);
  // 120 rotation and 120 translation residuals, 12 parameters: each sigma
  // to within 4 of its standard deviations (about 7%).
  EXPECT_NEAR(rotation->sigma, kRotationNoise / kDeg, 4.0 * rotation->std);
  EXPECT_NEAR(translation->sigma, kTranslationNoise * 1e3,
              4.0 * translation->std);
  EXPECT_GT(rotation->std, 0.0);
  for (const SampleResidual& s : summary.samples) {
    EXPECT_TRUE(s.pose);
    EXPECT_GT(s.rot_deg, 0.0);
    EXPECT_GT(s.trans_mm, 0.0);
  }
}

}  // namespace
}  // namespace handeye
