// The rig refinement's noise model (refine/rig_refinement.h): robot-pose
// errors, one per sample and shared by every camera of the sample, drawn
// here with known sigmas; robot_noise pose estimates those sigmas and the
// pixel sigma, and its covariance covers the error of the answer, where
// taking the poses as exact understates it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/sim/synthetic_rig.h"
#include "refine/pose_manifold.h"
#include "refine/rig_refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

constexpr double kPixelSigma = 0.3;
constexpr double kRotationSigmaDeg = 0.1;
constexpr double kTranslationSigmaMm = 0.5;

struct Scene {
  Dataset dataset;
  std::vector<Rigid3d> cameras;
  Rigid3d shared;
};

// A wrist stereo pair whose recorded robot poses carry the pose errors.
Scene NoisyRobotScene(uint64_t seed) {
  RigSceneOptions o;
  o.pixel_noise = kPixelSigma;
  o.num_views = 18;
  o.geometry_seed = seed;
  o.noise_seed = seed + 1;
  Scene s;
  s.dataset = MakeRigScene(o);
  for (const auto& [id, pose] : s.dataset.ground_truth->cameras) {
    s.cameras.push_back(pose);
  }
  s.shared = s.dataset.ground_truth->world_side;
  for (Sample& sample : s.dataset.samples) {
    const Rigid3d truth = *sample.base_from_flange;
    sample.base_from_flange = Rigid3d::FromRotationTranslation(
        truth.RotationMatrix() *
            ExpSO3(testing::GaussianVector(kRotationSigmaDeg * kDegToRad)),
        truth.translation +
            testing::GaussianVector(kTranslationSigmaMm * 1e-3));
  }
  return s;
}

RigRefineInput Start(const Scene& s) {
  RigRefineInput start;
  for (const Rigid3d& c : s.cameras) {
    start.cameras.push_back(testing::Perturb(c, 0.01, 0.005));
  }
  start.shared = testing::Perturb(s.shared, 0.01, 0.005);
  return start;
}

// e^T C^-1 e of the stacked unknowns [camera 0, camera 1, shared].
double Nees(const RigRefineResult& r, const Scene& s) {
  Eigen::VectorXd e(18);
  e << PoseTangentError(r.cameras[0], s.cameras[0]),
      PoseTangentError(r.cameras[1], s.cameras[1]),
      PoseTangentError(r.shared, s.shared);
  const Eigen::MatrixXd c = r.covariance.covariance.topLeftCorner(18, 18);
  return e.dot(c.ldlt().solve(e));
}

TEST(RigNoiseTest, PoseModelEstimatesTheRobotErrorSharedByTheCameras) {
  const Scene s = NoisyRobotScene(31);
  RefineOptions options;
  options.robot_noise = RobotNoise::kPose;
  RigRefineResult result;
  RigRefineSummary summary;
  ASSERT_TRUE(RefineRig(s.dataset, Start(s), options, &result, &summary))
      << summary.message;
  EXPECT_EQ(summary.noise_model, RobotNoise::kPose);
  ASSERT_EQ(summary.noise.size(), 3u);
  const double truth[3] = {kPixelSigma, kRotationSigmaDeg,
                           kTranslationSigmaMm};
  for (int g = 0; g < 3; ++g) {
    const NoiseComponent& c = summary.noise[g];
    EXPECT_TRUE(c.estimated) << c.name;
    // 18 samples: each robot component rests on 54 rows (redundancy ~35),
    // sigma-hat scatters by ~1/sqrt(2 r) (about 12%); the window is ~3.7
    // of those. The pixel component rests on thousands of rows.
    EXPECT_NEAR(c.sigma / truth[g], 1.0, g == 0 ? 0.1 : 0.45) << c.name;
    EXPECT_GT(c.redundancy, 0.0) << c.name;
  }
  // The covariance covers the error: NEES of 18 unknowns below the
  // chi-square 99.9% quantile (42.3).
  EXPECT_LT(Nees(result, s), 42.3);
}

// The same data with the poses taken as exact: the pixel-only covariance
// is too small for the error the robot's pose errors cause (NEES far above
// the chi-square bound), which the pose model fixes (above).
TEST(RigNoiseTest, TakingNoisyPosesAsExactUnderstatesTheCovariance) {
  const Scene s = NoisyRobotScene(31);
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  RigRefineResult result;
  RigRefineSummary summary;
  ASSERT_TRUE(RefineRig(s.dataset, Start(s), options, &result, &summary))
      << summary.message;
  EXPECT_EQ(summary.noise_model, RobotNoise::kNone);
  EXPECT_GT(Nees(result, s), 42.3);
}

}  // namespace
}  // namespace handeye
