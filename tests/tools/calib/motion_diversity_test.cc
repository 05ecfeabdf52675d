// Motion diversity (tools/calib/motion_diversity.h) on hand-made poses
// whose relative rotations are known.
#include "tools/calib/motion_diversity.h"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rotation.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;


// Views whose camera_from_target (and base_from_flange) are the given
// rotations; one extra view is set aside and must not count.
std::vector<ViewRecord> Views(const std::vector<Eigen::Vector3d>& rotvecs) {
  std::vector<ViewRecord> records;
  for (size_t i = 0; i < rotvecs.size(); ++i) {
    ViewRecord r;
    r.id = "v" + std::to_string(i);
    r.used = true;
    const Eigen::Matrix3d rotation = ExpSO3(rotvecs[i]);
    r.camera_from_target = Rigid3d::FromRotationTranslation(
        rotation, Eigen::Vector3d(0, 0, 0.5));
    r.base_from_flange = Rigid3d::FromRotationTranslation(
        rotation.transpose(), Eigen::Vector3d(0.3, 0, 0.4));
    records.push_back(r);
  }
  ViewRecord aside;
  aside.id = "aside";
  aside.camera_from_target = Rigid3d::FromRotationTranslation(
      ExpSO3(Eigen::Vector3d(0, 0, 1.0)), Eigen::Vector3d(0, 0, 0.5));
  records.push_back(aside);
  return records;
}

TEST(MotionDiversity, NoRotationAboutTheOpticalAxisIsNamed) {
  const double a = 25.0 * kDegToRad;
  const auto records = Views({Eigen::Vector3d::Zero(), Eigen::Vector3d(a, 0, 0),
                              Eigen::Vector3d(0, a, 0)});
  const MotionDiversity m = ComputeMotionDiversity(
      Setup::kEyeInHand, records, ClosedFormSummary());
  ASSERT_EQ(m.rotations.size(), 2u);
  EXPECT_EQ(m.rotations[0].from_id, "v0");
  EXPECT_EQ(m.rotations[1].to_id, "v2");
  EXPECT_NEAR(m.rotations[0].angle_deg, 25.0, 1e-9);
  // The weakest direction is close to z and takes a few percent at most
  // (only the composition of the x and y turns has a z part).
  EXPECT_GT(std::abs(m.weakest_axis_camera.z()), 0.9);
  EXPECT_LT(m.weakest_axis_share, 0.05);
  EXPECT_THAT(m.advice, HasSubstr("optical axis"));
  EXPECT_THAT(m.advice, Not(HasSubstr("differ by at most")));
}

TEST(MotionDiversity, EvenSpreadGivesNoAdvice) {
  const double a = 40.0 * kDegToRad;
  const auto records = Views({Eigen::Vector3d::Zero(), Eigen::Vector3d(a, 0, 0),
                              Eigen::Vector3d(0, a, 0),
                              Eigen::Vector3d(0, 0, a)});
  const MotionDiversity m = ComputeMotionDiversity(
      Setup::kEyeInHand, records, ClosedFormSummary());
  // Cyclic symmetry x -> y -> z: the weakest direction is (1, 1, 1)/sqrt(3)
  // with about a ninth of the energy, well above the 5% of the advice.
  EXPECT_GT(m.weakest_axis_share, 0.08);
  EXPECT_LE(m.weakest_axis_share, 1.0 / 3.0 + 1e-12);
  EXPECT_EQ(m.advice, "");
}

TEST(MotionDiversity, SmallRotationsAreFlagged) {
  const double a = 5.0 * kDegToRad;
  const auto records = Views({Eigen::Vector3d::Zero(), Eigen::Vector3d(a, 0, 0),
                              Eigen::Vector3d(0, a, 0),
                              Eigen::Vector3d(0, 0, a)});
  const MotionDiversity m = ComputeMotionDiversity(
      Setup::kEyeInHand, records, ClosedFormSummary());
  EXPECT_THAT(m.advice, HasSubstr("differ by at most"));
}

}  // namespace
}  // namespace handeye
