// handeye verify (tools/calib/verify.h) on simulated data: the false-alarm
// rate of the displacement test against its threshold when nothing moved,
// a 0.1 mm move of the camera found and its size estimated, the verdict at
// the p-value boundary (the default threshold), the per-view test, and the
// refusals. Trials: HANDEYE_LONG_TESTS=1 runs 1000 no-move pairs and 200
// moves; the default suite 40 and 20.
#include "tools/calib/verify.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/rotation.h"
#include "refine/unknowns_prior.h"
#include "tests/stat_windows.h"
#include "tests/tools/calib/verify_test_util.h"

namespace handeye {
namespace {

using testing::BinomialCountWindow;
using testing::CalibrateScene;
using testing::LongTests;
using testing::MakeVerifyScene;
using testing::MeanChiSquareWindow;
using testing::MoveCamera;
using testing::VerifyScene;

constexpr int kViews = 15;

VerifyOutput RunVerify(const CalibrationResult& stored, const Dataset& d,
                       double threshold = kVerifyDefaultThreshold) {
  VerifyOptions options;
  options.threshold = threshold;
  VerifyOutput out;
  std::string error;
  EXPECT_TRUE(Verify(options, stored, d, &out, &error)) << error;
  return out;
}

// flange_from_camera moved by `mm` along the flange's x axis.
Rigid3d Shifted(const Rigid3d& x, double mm) {
  Rigid3d moved = x;
  moved.translation += Eigen::Vector3d(mm * 1e-3, 0, 0);
  return moved;
}

// No move: the displacement chi2 has mean 12 (its covariance right), and
// the verdict "moved" comes at the rate of the threshold (0.05 here, whose
// count a few dozen pairs can tell; the long run counts 1e-2 and 1e-3 too).
TEST(VerifyTest, FalseAlarmRateMatchesTheThreshold) {
  const int pairs = LongTests() ? 1000 : 40;
  double chi2_sum = 0.0;
  int below_05 = 0, below_01 = 0, below_001 = 0;
  for (int i = 0; i < pairs; ++i) {
    const VerifyScene first = MakeVerifyScene(kViews, 1000 + 2 * i);
    const VerifyScene second = MakeVerifyScene(kViews, 1001 + 2 * i);
    const CalibrationResult stored = CalibrateScene(first.dataset);
    const VerifyOutput out = RunVerify(stored, second.dataset, 0.05);
    chi2_sum += out.file.chi2;
    below_05 += out.file.moved;
    below_01 += out.file.p_value < 1e-2;
    below_001 += out.file.p_value < 1e-3;
    EXPECT_EQ(out.file.moved, out.file.p_value < 0.05);
  }
  const auto mean = MeanChiSquareWindow(12, pairs);
  EXPECT_TRUE(mean.Contains(chi2_sum / pairs)) << chi2_sum / pairs << " "
                                               << mean;
  const auto w05 = BinomialCountWindow(pairs, 0.05);
  EXPECT_TRUE(w05.Contains(below_05)) << below_05 << " of " << pairs << " "
                                      << w05;
  const auto w01 = BinomialCountWindow(pairs, 0.01);
  EXPECT_TRUE(w01.Contains(below_01)) << below_01 << " " << w01;
  const auto w001 = BinomialCountWindow(pairs, 0.001);
  EXPECT_TRUE(w001.Contains(below_001)) << below_001 << " " << w001;
  RecordProperty("pairs", pairs);
  RecordProperty("false_alarms_at_0.05", below_05);
  RecordProperty("false_alarms_at_0.01", below_01);
  RecordProperty("false_alarms_at_0.001", below_001);
  RecordProperty("mean_chi2_x1000", static_cast<int>(1000 * chi2_sum / pairs));
}

// A 0.1 mm move of the camera on the flange (the target stays): found at
// the default threshold in >= 95% of the pairs, and the estimated
// displacement within its covariance of the true one (the NEES of the 12
// components with mean 12; each pair's below its 1e-3 / pairs quantile).
TEST(VerifyTest, FindsATenthOfAMillimetreMove) {
  const int pairs = LongTests() ? 200 : 20;
  int found = 0, named = 0;
  double nees_sum = 0.0;
  for (int i = 0; i < pairs; ++i) {
    const VerifyScene first = MakeVerifyScene(kViews, 5000 + 2 * i);
    VerifyScene second = MakeVerifyScene(kViews, 5001 + 2 * i);
    const Rigid3d before = second.truth.robot_side;
    MoveCamera(Shifted(before, 0.1), 0.3, 77 + i, &second);
    const CalibrationResult stored = CalibrateScene(first.dataset);
    const VerifyOutput out = RunVerify(stored, second.dataset);
    found += out.file.moved;
    named += out.file.moved_transform.name == "flange_from_camera";
    const Vector12d truth = UnknownsDisplacement(
        first.truth.robot_side, first.truth.world_side,
        second.truth.robot_side, second.truth.world_side);
    const Vector12d e = out.displacement - truth;
    const double nees = e.dot(out.displacement_covariance.ldlt().solve(e));
    nees_sum += nees;
    EXPECT_LT(nees, testing::ChiSquareQuantile(1.0 - 1e-3 / pairs, 12))
        << "pair " << i;
  }
  EXPECT_GE(found, std::ceil(0.95 * pairs)) << found << " of " << pairs;
  EXPECT_GE(named, std::ceil(0.95 * pairs)) << named << " of " << pairs;
  const auto mean = MeanChiSquareWindow(12, pairs);
  EXPECT_TRUE(mean.Contains(nees_sum / pairs)) << nees_sum / pairs << " "
                                               << mean;
  RecordProperty("moves_found", found);
  RecordProperty("pairs", pairs);
}

// The verdict at the default threshold 1e-3: a move scaled so that p is
// 1.4e-3 is "consistent", one with p = 0.7e-3 "moved". Either verdict
// changes when the default threshold doubles or halves.
TEST(VerifyTest, DefaultThresholdAtItsBoundary) {
  const VerifyScene first = MakeVerifyScene(kViews, 42);
  const CalibrationResult stored = CalibrateScene(first.dataset);
  auto p_at = [&](double mm) {
    VerifyScene second = MakeVerifyScene(kViews, 43);
    MoveCamera(Shifted(second.truth.robot_side, mm), 0.3, 9, &second);
    return RunVerify(stored, second.dataset).file;
  };
  // p falls with the move (same noise draws): bisect for each target.
  auto find = [&](double target) {
    double lo = 0.0, hi = 0.3;
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      (p_at(mid).p_value > target ? lo : hi) = mid;
    }
    return p_at(0.5 * (lo + hi));
  };
  const VerifyFile above = find(1.4e-3);
  EXPECT_NEAR(above.p_value, 1.4e-3, 0.2e-3);
  EXPECT_FALSE(above.moved) << above.p_value;
  const VerifyFile below = find(0.7e-3);
  EXPECT_NEAR(below.p_value, 0.7e-3, 0.1e-3);
  EXPECT_TRUE(below.moved) << below.p_value;
  EXPECT_DOUBLE_EQ(above.threshold, 1e-3);
}

// A view whose corners are all shifted by 1 px fails its own test; the
// others do not.
TEST(VerifyTest, PerViewTestFlagsTheBadView) {
  const VerifyScene first = MakeVerifyScene(kViews, 7);
  VerifyScene second = MakeVerifyScene(kViews, 8);
  for (CornerObservation& c : second.dataset.samples[3].corners) {
    c.uv += Eigen::Vector2d(1.0, 0.0);
  }
  const CalibrationResult stored = CalibrateScene(first.dataset);
  const VerifyOutput out = RunVerify(stored, second.dataset);
  int bad = 0;
  for (const VerifyViewRow& v : out.file.views) {
    if (v.id == second.dataset.samples[3].id) {
      EXPECT_LT(v.p_value, 1e-10) << v.id;
    } else if (v.p_value < 1e-3 / kViews) {
      ++bad;
    }
    if (v.id != second.dataset.samples[3].id) {
      EXPECT_EQ(v.dof, 2 * v.corners);
    }
  }
  EXPECT_EQ(bad, 0);
}

TEST(VerifyTest, RefusesAResultItCannotUse) {
  const VerifyScene first = MakeVerifyScene(kViews, 3);
  const VerifyScene second = MakeVerifyScene(kViews, 4);
  const CalibrationResult stored = CalibrateScene(first.dataset);
  VerifyOutput out;
  std::string error;

  CalibrationResult no_covariance = stored;
  no_covariance.uncertainty.reset();
  EXPECT_FALSE(Verify({}, no_covariance, second.dataset, &out, &error));
  EXPECT_EQ(out.status, CalibrateStatus::kBadInput);
  EXPECT_NE(error.find("no covariance"), std::string::npos) << error;

  CalibrationResult other_setup = stored;
  other_setup.setup = Setup::kEyeToHand;
  EXPECT_FALSE(Verify({}, other_setup, second.dataset, &out, &error));
  EXPECT_EQ(out.status, CalibrateStatus::kBadInput);
  EXPECT_NE(error.find("setup"), std::string::npos) << error;

  Dataset other_camera = second.dataset;
  other_camera.camera->fx *= 1.01;
  EXPECT_FALSE(Verify({}, stored, other_camera, &out, &error));
  EXPECT_EQ(out.status, CalibrateStatus::kBadInput);
  EXPECT_NE(error.find("camera"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;

  Dataset two = second.dataset;
  two.samples.resize(2);
  EXPECT_FALSE(Verify({}, stored, two, &out, &error));
  EXPECT_EQ(out.status, CalibrateStatus::kUndetermined);
}

}  // namespace
}  // namespace handeye
