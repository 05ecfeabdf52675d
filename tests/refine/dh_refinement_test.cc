// Refining the robot's DH offsets on an arm that differs from its nominal
// model: the identifiable offsets are recovered within their reported
// uncertainty, and the calibrated chain predicts views it was not fitted on
// down to the pixel noise, where the nominal arm cannot.
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/kinematics.h"
#include "core/sim/synthetic_scene.h"
#include "core/target.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::PerturbedStart;

constexpr double kDeg = M_PI / 180.0;
constexpr double kPixelNoise = 0.3;
constexpr int kViews = 40;
constexpr int kTrainingViews = 30;

// Per-corner Euclidean RMS (px) of the observed corners of
// samples[first, last) against their projection through the chain X, Y and
// the forward kinematics of `robot` at the reported joints.
double ChainRms(const Dataset& dataset, int first, int last,
                const RobotModel& robot, const Rigid3d& robot_side,
                const Rigid3d& world_side) {
  const std::vector<Eigen::Vector3d> corners =
      CornersInTarget(*dataset.target);
  double sum = 0.0;
  int n = 0;
  for (int i = first; i < last; ++i) {
    const Sample& sample = dataset.samples[i];
    const Rigid3d base_from_flange = ForwardKinematics(robot, *sample.joints);
    const Rigid3d camera_from_target = SceneCameraFromTarget(
        dataset.setup, robot_side, world_side, base_from_flange);
    for (const CornerObservation& c : sample.corners) {
      Eigen::Vector2d uv;
      EXPECT_TRUE(Project(*dataset.camera, camera_from_target *
                                               corners[c.id], &uv));
      sum += (uv - c.uv).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

// The first `n` samples.
Dataset Head(const Dataset& dataset, int n) {
  Dataset head = dataset;
  head.samples.resize(n);
  return head;
}

class DhRefinementTest : public ::testing::TestWithParam<Setup> {};

TEST_P(DhRefinementTest, RecoversTheOffsetsAndPredictsHeldOutViews) {
  // The true arm: the paper's arm with every DH parameter off by
  // N(0, (0.5 mm)^2) or N(0, (0.1 deg)^2).
  SceneOptions scene;
  scene.setup = GetParam();
  scene.views = kViews;
  scene.pixel_noise = 0.0;  // added below, after the noise-free reference
  scene.use_joints = true;
  scene.dh_noise_length = 0.5e-3;
  scene.dh_noise_angle = 0.1 * kDeg;
  scene.seed = 21;
  Dataset clean;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &clean, &truth, &error)) << error;
  ASSERT_EQ(static_cast<int>(clean.samples.size()), kViews);
  const RefineInput start = PerturbedStart(truth, 0.5 * kDeg, 0.003);

  RefineOptions dh_options;
  dh_options.refine_robot = true;
  // The arm's error here is in its DH table, not in the joint readings.
  dh_options.robot_noise = RobotNoise::kNone;

  // The identifiable truth: on noise-free data the refinement reaches zero
  // residual with the parameters the data cannot separate held at nominal;
  // the free offsets then carry the fixed ones they trade against (e.g. two
  // parallel axes share one d), which is what a noisy fit can recover.
  RefineResult reference;
  RefineSummary reference_summary;
  ASSERT_TRUE(Refine(Head(clean, kTrainingViews), start, dh_options,
                     &reference, &reference_summary))
      << reference_summary.message;
  EXPECT_LT(reference_summary.final_rms_px, 1e-5);
  std::set<std::string> fixed;
  for (const FixedParameter& f : reference_summary.fixed) fixed.insert(f.name);
  EXPECT_EQ(fixed.size(), 7u);
  for (const char* name :
       {"robot.joint1.a", "robot.joint1.alpha", "robot.joint1.d",
        "robot.joint1.theta", "robot.joint3.d", "robot.joint6.d",
        "robot.joint6.theta"}) {
    EXPECT_TRUE(fixed.count(name)) << name;
  }
  // Joint 2's d carries joint 3's (parallel axes: translations along them
  // add up); every other free offset is the true one (up to the
  // second-order coupling of the fixed ones, ~1e-6 rad here).
  constexpr int kD2 = 4 * 1 + 2, kD3 = 4 * 2 + 2;
  ASSERT_EQ(reference.dh_offsets.size(), truth.dh_offsets.size());
  EXPECT_NEAR(reference.dh_offsets[kD2],
              truth.dh_offsets[kD2] + truth.dh_offsets[kD3], 1e-6);
  for (int i = 4; i < 20; ++i) {
    if (i == kD2 || i == kD3) continue;
    const double tolerance = i % 2 == 1 ? 1e-3 * kDeg : 5e-6;
    EXPECT_NEAR(reference.dh_offsets[i], truth.dh_offsets[i], tolerance) << i;
  }

  // Offsets of the free DH parameters against the identifiable truth, in
  // units of their reported standard deviation (over several pixel-noise
  // draws, so that the spread of z is measured rather than guessed), and
  // against the perturbation scale of their kind (0.5 mm, 0.1 deg).
  std::map<std::string, int> offset_index;
  for (int j = 0; j < 6; ++j) {
    const char* const kinds[4] = {"a", "alpha", "d", "theta"};
    for (int k = 0; k < 4; ++k) {
      offset_index["robot.joint" + std::to_string(j + 1) + "." + kinds[k]] =
          4 * j + k;
    }
  }
  const int draws = testing::UnderSanitizer() ? 4 : 20;
  int offsets = 0, within_3_sigma = 0, within_4_sigma = 0;
  double sum_z2 = 0.0, sum_err2 = 0.0, sum_truth2 = 0.0;
  // The z of correlated offsets are correlated: the joint test is the NEES
  // e^T P^-1 e of the DH block, chi-square with one degree per offset.
  double nees = 0.0;
  // The whitened errors L^-1 e (P = L L^T) are independent N(0, 1) when P
  // is the scatter: how many lie within 1 is binomial.
  int whitened = 0, whitened_within_1 = 0;
  Dataset noisy;
  RefineResult dh;
  RefineSummary dh_summary;
  for (int draw = 0; draw < draws; ++draw) {
    noisy = clean;
    AddPixelNoise(kPixelNoise, &noisy);
    ASSERT_TRUE(Refine(Head(noisy, kTrainingViews), start, dh_options, &dh,
                       &dh_summary))
        << dh_summary.message;
    ASSERT_TRUE(dh.covariance.ok()) << dh.covariance.message;
    ASSERT_TRUE(dh.robot.has_value());
    // The same parameters are fixed with and without noise.
    ASSERT_EQ(dh_summary.fixed.size(), reference_summary.fixed.size());
    for (size_t i = 0; i < dh_summary.fixed.size(); ++i) {
      EXPECT_EQ(dh_summary.fixed[i].name, reference_summary.fixed[i].name);
    }
    int free_offsets = 0;
    std::vector<int> rows;
    std::vector<double> errors;
    for (size_t k = 0; k < dh.covariance.parameters.size(); ++k) {
      const ParameterUncertainty& p = dh.covariance.parameters[k];
      const auto it = offset_index.find(p.name);
      if (it == offset_index.end()) continue;
      const int i = it->second;
      const bool angle = i % 2 == 1;
      const double to_human = angle ? 180.0 / M_PI : 1e3;
      const double scale = angle ? 0.1 : 0.5;
      const double err =
          (dh.dh_offsets[i] - reference.dh_offsets[i]) * to_human;
      ASSERT_GT(p.std, 0.0) << p.name;
      const double z = err / p.std;
      rows.push_back(static_cast<int>(k));
      errors.push_back(dh.dh_offsets[i] - reference.dh_offsets[i]);
      ++free_offsets;
      within_3_sigma += std::abs(z) < 3.0;
      within_4_sigma += std::abs(z) < 4.0;
      sum_z2 += z * z;
      sum_err2 += (err / scale) * (err / scale);
      const double truth_offset = truth.dh_offsets[i] * to_human / scale;
      sum_truth2 += truth_offset * truth_offset;
    }
    // Every parameter but joint 1's four, joint 6's d and theta and one d
    // of the parallel axes 2 and 3 is identifiable.
    EXPECT_EQ(free_offsets, 17);
    offsets += free_offsets;
    const int n = static_cast<int>(rows.size());
    Eigen::MatrixXd p_dh(n, n);
    Eigen::VectorXd e(n);
    for (int a = 0; a < n; ++a) {
      e[a] = errors[a];
      for (int b = 0; b < n; ++b) {
        p_dh(a, b) = dh.covariance.covariance(rows[a], rows[b]);
      }
    }
    nees += e.dot(p_dh.ldlt().solve(e)) / (draws * n);
    const Eigen::LLT<Eigen::MatrixXd> llt(p_dh);
    ASSERT_EQ(llt.info(), Eigen::Success);
    const Eigen::VectorXd w = llt.matrixL().solve(e);
    for (int a = 0; a < n; ++a) whitened_within_1 += std::abs(w[a]) < 1.0;
    whitened += n;
  }
  ASSERT_GT(offsets, 0);
  const double rms_z = std::sqrt(sum_z2 / offsets);
  const double rms_err = std::sqrt(sum_err2 / offsets);
  const double rms_truth = std::sqrt(sum_truth2 / offsets);
  RecordProperty("rms_z", std::to_string(rms_z));
  RecordProperty("within_3_sigma", std::to_string(within_3_sigma) + " of " +
                                       std::to_string(offsets));
  RecordProperty("within_4_sigma", std::to_string(within_4_sigma) + " of " +
                                       std::to_string(offsets));
  RecordProperty("rms_error_over_perturbation", std::to_string(rms_err));
  RecordProperty("rms_offset_over_perturbation", std::to_string(rms_truth));
  // The reported covariance is the scatter, and the offsets are
  // recovered to a fraction of the perturbation they undo.
  RecordProperty("nees_per_offset", std::to_string(nees));
  // Windows at testing::kFalseAlarmRate for the draws run
  // (tests/stat_windows.h): the NEES per offset in chi2(N n) / (N n), the
  // whitened coverage of 1 sigma in the binomial (N n, 0.6827) window.
  // (The per-offset z are correlated, so their counts get no window.)
  const testing::Window chi2 = testing::MeanChiSquareWindow(whitened, 1);
  const testing::Window nees_window = {chi2.lo / whitened, chi2.hi / whitened};
  EXPECT_TRUE(nees_window.Contains(nees))
      << nees << " outside " << nees_window;
  const testing::Window coverage = testing::BinomialCountWindow(
      whitened, 2.0 * testing::NormalCdf(1.0) - 1.0);
  EXPECT_TRUE(coverage.Contains(whitened_within_1))
      << whitened_within_1 << " of " << whitened << " outside " << coverage;
  EXPECT_GT(rms_z, 0.6);
  EXPECT_LT(rms_z, 1.5);
  EXPECT_LT(rms_err, 0.2);
  EXPECT_GT(rms_truth, 0.5);
  const Dataset training = Head(noisy, kTrainingViews);

  // X and Y only, on the nominal arm.
  RefineResult nominal;
  RefineSummary nominal_summary;
  RefineOptions nominal_options;
  nominal_options.robot_noise = RobotNoise::kNone;
  ASSERT_TRUE(Refine(training, start, nominal_options, &nominal,
                     &nominal_summary))
      << nominal_summary.message;

  const double held_out_nominal =
      ChainRms(noisy, kTrainingViews, kViews, *clean.robot,
               nominal.robot_side, nominal.world_side);
  const double held_out_dh = ChainRms(noisy, kTrainingViews, kViews,
                                      *dh.robot, dh.robot_side, dh.world_side);
  const double held_out_truth =
      ChainRms(noisy, kTrainingViews, kViews, truth.robot, truth.robot_side,
               truth.world_side);
  // The nominal arm leaves the DH error in the prediction; the refined arm
  // predicts held-out views as well as the true chain does (whose RMS is
  // the pixel noise, sqrt(2) x 0.3 px per corner).
  EXPECT_GT(held_out_nominal, 3.0 * held_out_dh);
  EXPECT_LT(held_out_dh, 1.1 * held_out_truth);
  EXPECT_NEAR(held_out_truth, std::sqrt(2.0) * kPixelNoise, 0.03);
  // On the training views the nominal arm cannot fit the DH error (X and Y
  // do not absorb it), while the refined arm fits as well as the true
  // chain does. (The DH model nests the nominal one, so "the RMS goes down"
  // alone could not fail.)
  const double training_truth =
      ChainRms(training, 0, kTrainingViews, truth.robot, truth.robot_side,
               truth.world_side);
  EXPECT_GT(nominal_summary.final_rms_px, 1.5 * training_truth);
  EXPECT_LT(dh_summary.final_rms_px, 1.01 * training_truth);
  RecordProperty("training_rms_truth_px", std::to_string(training_truth));
  RecordProperty("held_out_rms_nominal_px", std::to_string(held_out_nominal));
  RecordProperty("held_out_rms_dh_px", std::to_string(held_out_dh));
  RecordProperty("held_out_rms_truth_px", std::to_string(held_out_truth));
  RecordProperty("training_rms_nominal_px",
                 std::to_string(nominal_summary.final_rms_px));
  RecordProperty("training_rms_dh_px",
                 std::to_string(dh_summary.final_rms_px));
}

INSTANTIATE_TEST_SUITE_P(Setups, DhRefinementTest,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand));

}  // namespace
}  // namespace handeye
