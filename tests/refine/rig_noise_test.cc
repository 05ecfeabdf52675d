// The rig refinement's noise model (refine/rig_refinement.h): robot-pose
// errors, one per sample and shared by every camera of the sample, drawn
// here with known sigmas; robot_noise pose estimates those sigmas and the
// pixel sigma, and its covariance covers the error of the answer, where
// taking the poses as exact understates it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/pose_error.h"
#include "core/rig.h"
#include "core/rotation.h"
#include "core/kinematics.h"
#include "core/sim/inverse_kinematics.h"
#include "core/sim/synthetic_rig.h"
#include "core/sim/synthetic_scene.h"
#include "refine/rig_refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"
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

// A wrist stereo pair of `views` robot poses whose recorded poses carry
// errors of these sigmas per axis (none at zero), the pixel noise drawn
// from `noise_seed`.
Scene NoisyRobotScene(uint64_t seed, double rotation_deg = kRotationSigmaDeg,
                      double translation_mm = kTranslationSigmaMm,
                      int views = 18, uint64_t noise_seed = 0) {
  RigSceneOptions o;
  o.pixel_noise = kPixelSigma;
  o.num_views = views;
  o.geometry_seed = seed;
  o.noise_seed = noise_seed != 0 ? noise_seed : seed + 1;
  Scene s;
  s.dataset = MakeRigScene(o);
  for (const auto& [id, pose] : s.dataset.ground_truth->cameras) {
    s.cameras.push_back(pose);
  }
  s.shared = s.dataset.ground_truth->world_side;
  if (rotation_deg == 0.0 && translation_mm == 0.0) return s;
  for (Sample& sample : s.dataset.samples) {
    const Rigid3d truth = *sample.base_from_flange;
    sample.base_from_flange = Rigid3d::FromRotationTranslation(
        truth.RotationMatrix() *
            ExpSO3(testing::GaussianVector(rotation_deg * kDegToRad)),
        truth.translation + testing::GaussianVector(translation_mm * 1e-3));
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

// One rig refinement of `s` from Start(s) under robot_noise `noise`.
struct RigRun {
  bool ok = false;
  RigRefineResult result;
  RigRefineSummary summary;
};
RigRun Refined(const Scene& s, RobotNoise noise) {
  RigRun run;
  RefineOptions options;
  options.robot_noise = noise;
  run.ok = RefineRig(s.dataset, Start(s), options, &run.result, &run.summary);
  return run;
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
  const RigRun run = Refined(s, RobotNoise::kPose);
  ASSERT_TRUE(run.ok) << run.summary.message;
  const RigRefineResult& result = run.result;
  const RigRefineSummary& summary = run.summary;
  EXPECT_EQ(summary.noise_model, RobotNoise::kPose);
  ASSERT_EQ(summary.noise.size(), 3u);
  const double truth[3] = {kPixelSigma, kRotationSigmaDeg,
                           kTranslationSigmaMm};
  for (int g = 0; g < 3; ++g) {
    const NoiseComponent& c = summary.noise[g];
    EXPECT_TRUE(c.estimated) << c.name;
    // 18 samples: each robot component rests on 54 rows (redundancy r
    // ~35), sigma-hat scatters by ~1/sqrt(2 r) (about 12%); the window is
    // the two-sided point of that normal at the false-alarm rate shared by
    // the two robot components (about +-0.4: a sigma 2x off fails). The
    // pixel component rests on thousands of rows.
    const double z =
        testing::NormalQuantile(1.0 - 0.25 * testing::kFalseAlarmRate);
    EXPECT_NEAR(c.sigma / truth[g], 1.0,
                g == 0 ? 0.1 : z / std::sqrt(2.0 * c.redundancy))
        << c.name;
    EXPECT_GT(c.redundancy, 0.0) << c.name;
  }
  // The covariance covers the error: the NEES of 18 unknowns, one draw of
  // chi2(18), in its two-sided window (a covariance 4x too large fails).
  const testing::Window window = {
      testing::ChiSquareQuantile(0.5 * testing::kFalseAlarmRate, 18),
      testing::ChiSquareQuantile(1.0 - 0.5 * testing::kFalseAlarmRate, 18)};
  EXPECT_TRUE(window.Contains(Nees(result, s)))
      << Nees(result, s) << " not in " << window;
}

// The same data with the poses taken as exact: the pixel-only covariance
// is too small for the error the robot's pose errors cause (NEES far above
// the chi-square bound), which the pose model fixes (above).
TEST(RigNoiseTest, TakingNoisyPosesAsExactUnderstatesTheCovariance) {
  const Scene s = NoisyRobotScene(31);
  const RigRun run = Refined(s, RobotNoise::kNone);
  ASSERT_TRUE(run.ok) << run.summary.message;
  const RigRefineResult& result = run.result;
  const RigRefineSummary& summary = run.summary;
  EXPECT_EQ(summary.noise_model, RobotNoise::kNone);
  EXPECT_GT(Nees(result, s), 42.3);
}


// robot_noise auto on exact robot data, counted over the runs: the score
// statistic's sum, the runs that fitted the candidate (S above the screen's
// threshold) and those that kept it.
struct NullCounts {
  int runs = 0;
  double score_sum = 0.0;
  int fitted = 0;
  int kept = 0;
  int positive = 0;  // runs with S > 0
};
void AddAutoRun(const Scene& s, RobotNoise candidate, NullCounts* counts) {
  const RigRun run = Refined(s, RobotNoise::kAuto);
  ASSERT_TRUE(run.ok) << run.summary.message;
  const RigRefineSummary& summary = run.summary;
  EXPECT_THAT(summary.noise_reason,
              ::testing::HasSubstr(RobotNoiseName(candidate)))
      << summary.noise_reason;
  ++counts->runs;
  counts->score_sum += summary.robot_noise_score;
  counts->positive += summary.robot_noise_score > 0.0 ? 1 : 0;
  counts->fitted += summary.robot_noise_score > kRobotNoiseScoreThreshold;
  counts->kept += summary.noise_model == candidate ? 1 : 0;
}
// The mean score within its two-sided window at the test's level (`mean`,
// `variance` of S under the null), at most the count of fitted runs that
// `p_fitted` allows, and at most the likelihood-ratio test's false alarms.
void ExpectNullWindows(const NullCounts& c, double mean, double variance,
                       double p_fitted) {
  ASSERT_GT(c.runs, 0);
  const double z =
      testing::NormalQuantile(1.0 - 0.5 * testing::kFalseAlarmRate);
  EXPECT_NEAR(c.score_sum / c.runs, mean, z * std::sqrt(variance / c.runs));
  // That window reaches below 0 for few runs; what it cannot see, a score
  // stuck at 0 or always positive: S > 0 when some z_k > 0, in half the runs
  // for one component (mean 0.5), between half and three quarters for two
  // however correlated.
  const bool two = mean > 0.75;
  EXPECT_GE(c.positive, testing::BinomialCountWindow(c.runs, 0.5).lo);
  EXPECT_LE(c.positive,
            testing::BinomialCountWindow(c.runs, two ? 0.75 : 0.5).hi);
  EXPECT_LE(c.fitted, testing::BinomialCountWindow(c.runs, p_fitted).hi);
  EXPECT_LE(c.kept, testing::BinomialCountWindow(c.runs, 1e-3).hi);
}

// robot_noise auto on a rig without robot error (exact recorded poses,
// 0.3 px): the score statistic of the pose component at zero, formed with
// each sample's views sharing one correction, follows its null
// distribution, S = sum_k max(z_k, 0)^2 over the rotation and translation
// components with z_k ~ N(0, 1). The two z_k are correlated here (a small
// rotation of the flange moves the images much as a translation does), so
// only what holds for any correlation is used: E S = 1, var S <= 5 (the
// fully correlated case; 5/2 when independent), and P(S > 4) <= 2 P(z >
// sqrt 2) = 15.7% (the pose model is fitted in at most that share of the
// runs). The pose model is kept only as a false alarm of the
// likelihood-ratio test (1e-3 per run).
TEST(RigNoiseTest, AutoTakesExactRobotPosesAsExact) {
  const int trials = testing::UnderSanitizer() ? 4
                     : testing::LongTests()    ? 100
                                               : 16;
  NullCounts counts;
  for (int t = 0; t < trials; ++t) {
    AddAutoRun(NoisyRobotScene(41, 0.0, 0.0, 15, 1000 + t), RobotNoise::kPose,
               &counts);
  }
  ExpectNullWindows(counts, 1.0, 5.0, 0.157);
}

// robot_noise auto on a rig whose recorded poses carry 0.05 deg / 0.5 mm
// per axis (15 poses, 0.3 px): the score passes it on, the likelihood-ratio
// test keeps the pose model, and its covariance covers the error of the
// 18 unknowns (mean NEES in the chi-square window of the trials run).
TEST(RigNoiseTest, AutoDetectsTheRobotPoseError) {
  const int trials = testing::UnderSanitizer() ? 2
                     : testing::LongTests()    ? 40
                                               : 6;
  double nees = 0.0;
  for (int t = 0; t < trials; ++t) {
    const Scene s = NoisyRobotScene(43, 0.05, 0.5, 15, 2000 + t);
    const RigRun run = Refined(s, RobotNoise::kAuto);
    ASSERT_TRUE(run.ok) << run.summary.message;
    const RigRefineResult& result = run.result;
    const RigRefineSummary& summary = run.summary;
    ASSERT_EQ(summary.noise_model, RobotNoise::kPose) << summary.noise_reason;
    EXPECT_THAT(summary.noise_reason,
                ::testing::HasSubstr("robot noise detected"));
    EXPECT_GT(summary.robot_noise_score, kRobotNoiseScoreThreshold);
    EXPECT_GT(summary.robot_noise_lr, kRobotNoiseLrThreshold);
    nees += Nees(result, s);
  }
  const testing::Window window = testing::MeanChiSquareWindow(18, trials);
  EXPECT_TRUE(window.Contains(nees / trials))
      << "mean NEES " << nees / trials << " not in " << window;
}


// The wrist stereo pair of NoisyRobotScene (exact poses) on the paper
// robot: the cell moved so that the first robot pose is the robot's home,
// every pose recorded as its joints (inverse kinematics from the home),
// with N(0, joint_deg^2) reading errors on every joint. False when a pose
// is out of the robot's reach.
bool JointScene(uint64_t seed, double joint_deg, uint64_t noise_seed,
                Scene* s) {
  *s = NoisyRobotScene(seed, 0.0, 0.0, 15, noise_seed);
  const RobotModel robot = PaperRobot();
  const std::vector<double> home = DefaultHomeJoints(Setup::kEyeInHand, robot);
  const Rigid3d cell = ForwardKinematics(robot, home) *
                       s->dataset.samples.front().base_from_flange->Inverse();
  s->shared = cell * s->shared;
  s->dataset.robot = robot;
  for (Sample& sample : s->dataset.samples) {
    std::vector<double> q;
    if (!SolveInverseKinematics(robot, cell * *sample.base_from_flange, home,
                                &q)) {
      return false;
    }
    for (double& v : q) v += testing::Gaussian(joint_deg * kDegToRad);
    sample.joints = q;
    sample.base_from_flange.reset();
  }
  return true;
}

// Joint reading errors of 0.02 deg per joint (one per sample, shared by
// both cameras): robot_noise joints estimates that sigma and the pixel
// sigma, and its covariance covers the error of the 18 unknowns (mean NEES
// in the chi-square window of the trials run); robot_noise auto picks the
// joint model (every sample has the joints) on the likelihood-ratio test.
TEST(RigNoiseTest, JointModelEstimatesTheJointErrorSharedByTheCameras) {
  constexpr double kJointDeg = 0.02;
  const int trials = testing::UnderSanitizer() ? 1
                     : testing::LongTests()    ? 30
                                               : 3;
  double nees = 0.0;
  for (int t = 0; t < trials; ++t) {
    Scene s;
    ASSERT_TRUE(JointScene(47, kJointDeg, 3000 + t, &s));
    const RigRun run = Refined(s, RobotNoise::kJoints);
    ASSERT_TRUE(run.ok) << run.summary.message;
    const RigRefineResult& result = run.result;
    const RigRefineSummary& summary = run.summary;
    ASSERT_EQ(summary.noise_model, RobotNoise::kJoints);
    ASSERT_EQ(summary.noise.size(), 2u);
    // 15 samples x 6 joints: 90 prior rows, redundancy ~70; sigma-hat
    // scatters by ~1/sqrt(2 r) (8.5%); the window is ~4 of those.
    EXPECT_NEAR(summary.noise[1].sigma / kJointDeg, 1.0, 0.35)
        << summary.noise[1].name;
    EXPECT_NEAR(summary.noise[0].sigma / kPixelSigma, 1.0, 0.1);
    nees += Nees(result, s);
    if (t > 0) continue;
    const RigRun automatic = Refined(s, RobotNoise::kAuto);
    ASSERT_TRUE(automatic.ok) << automatic.summary.message;
    const RigRefineSummary& auto_summary = automatic.summary;
    EXPECT_EQ(auto_summary.noise_model, RobotNoise::kJoints)
        << auto_summary.noise_reason;
    EXPECT_THAT(auto_summary.noise_reason,
                ::testing::HasSubstr("L_none / L_joints"));
  }
  const testing::Window window = testing::MeanChiSquareWindow(18, trials);
  EXPECT_TRUE(window.Contains(nees / trials))
      << "mean NEES " << nees / trials << " not in " << window;
}


// Exact joint readings: auto's candidate is the joint model, whose score
// statistic (one component, S = max(z, 0)^2) has mean 1/2 and variance
// 5/4 under the null; the joint model is kept only as a false alarm of the
// likelihood-ratio test (1e-3 per run).
TEST(RigNoiseTest, AutoTakesExactJointReadingsAsExact) {
  const int trials = testing::UnderSanitizer() ? 3
                     : testing::LongTests()    ? 100
                                               : 12;
  NullCounts counts;
  for (int t = 0; t < trials; ++t) {
    Scene s;
    ASSERT_TRUE(JointScene(47, 0.0, 4000 + t, &s));
    AddAutoRun(s, RobotNoise::kJoints, &counts);
  }
  // P(S > 4) = P(z > 2) = 2.3% for the one component.
  ExpectNullWindows(counts, 0.5, 1.25, 0.023);
}

// The largest rotation (deg) and translation (mm) error of the three
// unknowns of the stereo pair against the scene's truth.
void LargestError(const RigRefineResult& r, const Scene& s, double* deg,
                  double* mm) {
  *deg = *mm = 0.0;
  const Rigid3d estimates[3] = {r.cameras[0], r.cameras[1], r.shared};
  const Rigid3d truths[3] = {s.cameras[0], s.cameras[1], s.shared};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix<double, 6, 1> e =
        PoseTangentError(estimates[k], truths[k]);
    *deg = std::max(*deg, e.head<3>().norm() * kRadToDeg);
    *mm = std::max(*mm, e.tail<3>().norm() * 1e3);
  }
}

// One recorded robot pose 2 deg off (the cameras saw the true one): both
// cameras' views of that sample are rejected, by "<sample>/<camera>", and
// no other; the answer is that of the clean data.
TEST(RigNoiseTest, AWrongRobotPoseIsRejectedWithItsSample) {
  Scene s = NoisyRobotScene(31, 0.0, 0.0);
  Sample& bad = s.dataset.samples[5];
  bad.base_from_flange = Rigid3d::FromRotationTranslation(
      bad.base_from_flange->RotationMatrix() *
          ExpSO3(Eigen::Vector3d(2.0, 0.0, 0.0) * kDegToRad),
      bad.base_from_flange->translation);
  const RigRun run = Refined(s, RobotNoise::kNone);
  ASSERT_TRUE(run.ok) << run.summary.message;
  std::vector<std::string> rejected;
  for (const RejectedView& v : run.summary.rejected_views) {
    rejected.push_back(v.sample_id);
  }
  std::vector<std::string> expected;
  for (const CameraView& v : bad.views) {
    expected.push_back(bad.id + "/" + v.camera);
  }
  EXPECT_THAT(rejected, ::testing::UnorderedElementsAreArray(expected));
  // 0.3 px on ~17 views of two cameras: the unknowns are good to a few
  // hundredths of a degree and a few tenths of a millimetre; the bad pose
  // kept would move them by about a degree.
  double deg = 0.0, mm = 0.0;
  LargestError(run.result, s, &deg, &mm);
  EXPECT_LT(deg, 0.05);
  EXPECT_LT(mm, 0.5);
}

// The rig's robot model off from the robot that moved it (joints 2-4:
// 0.3 deg in theta, 1 mm in a): with the recorded joints taken through the
// nominal model the answer is biased; --refine_robot refines the offsets
// with the unknowns (the identifiability check holding what the data
// cannot separate) and recovers the truth.
TEST(RigNoiseTest, RefineRobotRemovesTheBiasOfAWrongRobotModel) {
  Scene s;
  ASSERT_TRUE(JointScene(47, 0.0, 5000, &s));
  for (int j = 1; j <= 3; ++j) {
    s.dataset.robot->joints[j].theta += 0.3 * kDegToRad;
    s.dataset.robot->joints[j].a += 1e-3;
  }
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  RigRun nominal;
  nominal.ok = RefineRig(s.dataset, Start(s), options, &nominal.result,
                         &nominal.summary);
  ASSERT_TRUE(nominal.ok) << nominal.summary.message;
  options.refine_robot = true;
  RigRun refined;
  refined.ok = RefineRig(s.dataset, Start(s), options, &refined.result,
                         &refined.summary);
  ASSERT_TRUE(refined.ok) << refined.summary.message;
  ASSERT_TRUE(refined.result.robot.has_value());
  // The identifiability check ran: a 6-joint chain seen through two
  // unknown poses always has offsets the data cannot separate from them.
  EXPECT_FALSE(refined.summary.fixed.empty());
  // Measured: nominal 4.3 deg / 17 mm off, refined 0.06 deg / 0.2 mm (the
  // offsets the data cannot separate stay at the wrong nominal values and
  // move the unknowns by that much).
  double nominal_deg = 0.0, nominal_mm = 0.0, deg = 0.0, mm = 0.0;
  LargestError(nominal.result, s, &nominal_deg, &nominal_mm);
  LargestError(refined.result, s, &deg, &mm);
  EXPECT_GT(nominal_mm, 5.0);
  EXPECT_LT(mm, 0.2 * nominal_mm) << "nominal " << nominal_mm << " mm";
  EXPECT_LT(deg, 0.2 * nominal_deg) << "nominal " << nominal_deg << " deg";
  // The refined model's corners fit to the pixel noise; the nominal's not.
  EXPECT_NEAR(refined.summary.sigma_px / kPixelSigma, 1.0, 0.1);
  EXPECT_GT(nominal.summary.sigma_px, 2.0 * kPixelSigma);
}

}  // namespace
}  // namespace handeye
