// The closed forms' accuracy against the table of the spec (core/
// CLOSED_FORM.md section 7, n = 20): a seeded Monte-Carlo of the spec's
// setup whose mean errors per method must match the table to +-15 %. The
// table's own means are over 200 trials; so are ours, which puts the
// sampling error of each mean at ~3 % (the error norms have a coefficient
// of variation of ~0.45), well inside the window, while a method that lost
// a fifth of its accuracy would fall outside it.
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "tests/stat_windows.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::GaussianVector;
using testing::RandomRotation;
using testing::RandomRotationInBall;
using testing::Uniform;

constexpr double kDeg = M_PI / 180.0;

struct Problem {
  Rigid3d x, y;
  std::vector<Rigid3d> a, b;
};

// The spec's setup, in its unit (mm: DQ-st and Li mix rotation and
// translation rows in one system, so their accuracy depends on the length
// unit, and the table is for mm): X a random rotation, t ~ N(0, 80 mm); Y a
// random rotation, t ~ (700, 0, 0) + N(0, 150) mm; A_i rotations R0 Exp(w)
// with w uniform in a 40 degree ball, translations (500, 0, 400) + U(+-200)
// mm; B_i = Y^-1 A_i X; then every A_i and B_i perturbed by R Exp(d),
// d ~ N(0, (0.1 deg)^2 I), and t + N(0, (0.5 mm)^2 I). Lengths in mm.
Problem SpecProblem(int n) {
  Problem p;
  p.x =
      Rigid3d::FromRotationTranslation(RandomRotation(), GaussianVector(80.0));
  p.y = Rigid3d::FromRotationTranslation(
      RandomRotation(),
      Eigen::Vector3d(700.0, 0.0, 0.0) + GaussianVector(150.0));
  const Eigen::Matrix3d r0 = RandomRotation();
  auto noisy = [](const Rigid3d& t) {
    return Rigid3d::FromRotationTranslation(
        t.RotationMatrix() * ExpSO3(GaussianVector(0.1 * kDeg)),
        t.translation + GaussianVector(0.5));
  };
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d r = r0 * RandomRotationInBall(40.0 * kDeg);
    const Eigen::Vector3d t(500.0 + Uniform(-200.0, 200.0),
                            Uniform(-200.0, 200.0),
                            400.0 + Uniform(-200.0, 200.0));
    const Rigid3d a = Rigid3d::FromRotationTranslation(r, t);
    const Rigid3d b = p.y.Inverse() * a * p.x;
    p.a.push_back(noisy(a));
    p.b.push_back(noisy(b));
  }
  return p;
}

struct TableRow {
  const char* name;
  ClosedFormMethod method;
  ClosedFormOptions::DualShift shift;
  // Mean errors at n = 20: rotation of X and Y (deg), translation (mm).
  double er_x, er_y, et_x, et_y;
};

// The row's name in test names and messages (not its bytes).
void PrintTo(const TableRow& row, std::ostream* os) { *os << row.name; }

class ClosedFormAccuracyTest : public ::testing::TestWithParam<TableRow> {};

TEST_P(ClosedFormAccuracyTest, MeanErrorsMatchTheSpecTableAtTwentyPoses) {
  const TableRow& row = GetParam();
  ClosedFormOptions options;
  options.method = row.method;
  options.dual_shift = row.shift;
  const int trials = testing::LongTests() ? 2000 : 200;
  double er_x = 0.0, er_y = 0.0, et_x = 0.0, et_y = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    const Problem p = SpecProblem(20);
    Rigid3d x, y;
    ClosedFormSummary summary;
    ASSERT_TRUE(SolveAxyb(p.a, p.b, options, &x, &y, &summary))
        << trial << ": " << summary.message;
    er_x += RotationDistance(x.RotationMatrix(), p.x.RotationMatrix()) /
            kDeg / trials;
    er_y += RotationDistance(y.RotationMatrix(), p.y.RotationMatrix()) /
            kDeg / trials;
    et_x += (x.translation - p.x.translation).norm() / trials;
    et_y += (y.translation - p.y.translation).norm() / trials;
  }
  RecordProperty("eR_X_deg", std::to_string(er_x));
  RecordProperty("eR_Y_deg", std::to_string(er_y));
  RecordProperty("et_X_mm", std::to_string(et_x));
  RecordProperty("et_Y_mm", std::to_string(et_y));
  EXPECT_NEAR(er_x / row.er_x, 1.0, 0.15) << er_x << " deg";
  EXPECT_NEAR(er_y / row.er_y, 1.0, 0.15) << er_y << " deg";
  EXPECT_NEAR(et_x / row.et_x, 1.0, 0.15) << et_x << " mm";
  EXPECT_NEAR(et_y / row.et_y, 1.0, 0.15) << et_y << " mm";
}

constexpr auto kN2 = ClosedFormOptions::DualShift::kNSquared;
constexpr auto kS1 = ClosedFormOptions::DualShift::kSigma1Squared;

// core/CLOSED_FORM.md section 7, the n = 20 table.
INSTANTIATE_TEST_SUITE_P(
    SpecTable, ClosedFormAccuracyTest,
    ::testing::Values(
        TableRow{"DqTwoStepPaper", ClosedFormMethod::kDqTwoStep, kN2, 0.1230,
                 0.1234, 1.052, 1.443},
        TableRow{"QuatTwoStep", ClosedFormMethod::kQuatTwoStep, kS1, 0.1230,
                 0.1234, 0.705, 1.149},
        TableRow{"DqOneStep", ClosedFormMethod::kDqOneStep, kS1, 0.1400,
                 0.2127, 0.983, 2.085},
        TableRow{"Li", ClosedFormMethod::kLi, kS1, 0.1072, 0.1039, 0.765,
                 1.500},
        TableRow{"Shah", ClosedFormMethod::kShah, kS1, 0.1230, 0.1234, 0.705,
                 1.149}),
    [](const ::testing::TestParamInfo<TableRow>& info) {
      return std::string(info.param.name);
    });

}  // namespace
}  // namespace handeye
