// calibrate --prior (refine/unknowns_prior.h through Calibrate()): the
// stored answer and covariance of set 1 as the prior of a fit of set 2
// agree with calibrating sets 1 and 2 together, to 0.2 of a standard
// deviation in every component, and their standard deviations to 5%.
// Scenes: HANDEYE_LONG_TESTS=1 runs 10 pairs of each size, the default
// suite 2.
#include <cmath>

#include <gtest/gtest.h>

#include "refine/unknowns_prior.h"
#include "tests/stat_windows.h"
#include "tests/tools/calib/verify_test_util.h"
#include "tools/calib/stored_calibration.h"

namespace handeye {
namespace {

using testing::CalibrateScene;
using testing::MakeVerifyScene;
using testing::VerifyScene;

Eigen::VectorXd Stds(const CalibrationResult& r) {
  StoredCalibration s;
  std::string error;
  EXPECT_TRUE(StoredCalibrationOf(r, &s, &error)) << error;
  return s.covariance.diagonal().cwiseSqrt();
}

void ExpectPriorMatchesJoint(int views_first, int views_second,
                             uint64_t seed, double* worst_shift,
                             double* worst_std) {
  const VerifyScene first = MakeVerifyScene(views_first, seed);
  const VerifyScene second = MakeVerifyScene(views_second, seed + 1);
  Dataset both = first.dataset;
  for (Sample s : second.dataset.samples) {
    s.id = "b" + s.id;
    both.samples.push_back(s);
  }
  const CalibrationResult stored = CalibrateScene(first.dataset);
  RefineOptions with_prior;
  std::string error;
  ASSERT_TRUE(UsePriorOf(stored, &with_prior, &error)) << error;
  ASSERT_TRUE(with_prior.prior.has_value());
  const CalibrationResult updated = CalibrateScene(second.dataset, &with_prior);
  const CalibrationResult joint = CalibrateScene(both);
  ASSERT_TRUE(updated.refined.has_value() && joint.refined.has_value());

  const Vector12d d = UnknownsDisplacement(
      joint.RobotSide(), joint.WorldSide(), updated.RobotSide(),
      updated.WorldSide());
  const Eigen::VectorXd s_joint = Stds(joint), s_updated = Stds(updated);
  for (int k = 0; k < 12; ++k) {
    const double shift = std::abs(d[k]) / s_joint[k];
    const double ratio = s_updated[k] / s_joint[k];
    EXPECT_LT(shift, 0.2) << "component " << k << " seed " << seed;
    EXPECT_NEAR(ratio, 1.0, 0.05) << "component " << k << " seed " << seed;
    *worst_shift = std::max(*worst_shift, shift);
    *worst_std = std::max(*worst_std, std::abs(ratio - 1.0));
  }
  // The prior weighs: without it, set 2 alone has larger stds.
  const CalibrationResult alone = CalibrateScene(second.dataset);
  EXPECT_GT(Stds(alone).norm(), 1.2 * s_updated.norm());
}

TEST(PriorTest, UpdateAgreesWithCalibratingBothSets) {
  const int scenes = testing::LongTests() ? 10 : 2;
  double worst_shift = 0.0, worst_std = 0.0;
  for (int i = 0; i < scenes; ++i) {
    ExpectPriorMatchesJoint(15, 15, 300 + 2 * i, &worst_shift, &worst_std);
    ExpectPriorMatchesJoint(15, 5, 400 + 2 * i, &worst_shift, &worst_std);
  }
  RecordProperty("worst_shift_in_std_x1000",
                 static_cast<int>(1000 * worst_shift));
  RecordProperty("worst_std_ratio_minus_1_x1000",
                 static_cast<int>(1000 * worst_std));
}

TEST(PriorTest, RefusesAResultWithoutCovariance) {
  const VerifyScene first = MakeVerifyScene(15, 5);
  CalibrationResult stored = CalibrateScene(first.dataset);
  stored.uncertainty.reset();
  RefineOptions options;
  std::string error;
  EXPECT_FALSE(UsePriorOf(stored, &options, &error));
  EXPECT_NE(error.find("covariance"), std::string::npos) << error;
  EXPECT_FALSE(options.prior.has_value());
}

}  // namespace
}  // namespace handeye
