#include "core/closed_form.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/SVD>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/internal/closed_form_internal.h"
#include "core/rotation.h"
#include "tests/test_util.h"
#include "tests/core/closed_form_test_util.h"

namespace handeye {
namespace {

using testing::Gaussian;
using testing::GaussianVector;
using ::testing::HasSubstr;
using testing::RandomRotation;
using testing::RandomRotationInBall;
using testing::Rigid3Near;
using testing::Rng;
using ::testing::StartsWith;
using testing::Uniform;

constexpr double kDeg = M_PI / 180.0;
using testing::AddNoise;
using testing::AllOptions;
using testing::Describe;
using testing::MakeProblem;
using testing::Options;
using testing::Perturb;
using testing::Problem;
using testing::RelativeError;
using testing::Scaled;

Eigen::Matrix4d ReadMatrix4(const YAML::Node& node) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = node[r][c].as<double>();
  }
  return m;
}

std::vector<Rigid3d> ReadPoses(const YAML::Node& node) {
  std::vector<Rigid3d> poses;
  for (size_t i = 0; i < node.size(); ++i) {
    poses.push_back(Rigid3d::FromMatrix(ReadMatrix4(node[i])));
  }
  return poses;
}

// Rotation entries to 1e-9 absolute, translation to 1e-9 relative.
void ExpectMatchesReference(const Rigid3d& actual,
                            const YAML::Node& expected,
                            double tolerance) {
  const Eigen::Matrix4d m = ReadMatrix4(expected);
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = m.topRightCorner<3, 1>();
  EXPECT_LT((actual.RotationMatrix() - r).cwiseAbs().maxCoeff(), tolerance)
      << "rotation\n"
      << actual.RotationMatrix() << "\nexpected\n"
      << r;
  EXPECT_LT(RelativeError(actual.translation, t), tolerance)
      << "translation " << actual.translation.transpose() << " expected "
      << t.transpose();
}

struct ReferenceMethod {
  const char* key;
  ClosedFormOptions options;
};

// The json's rows mapped to our options: DQ-2s is the paper's mu = n^2,
// DQ-2s-lam the recommended mu = sigma_1^2 (lambda = sigma_1).
std::vector<ReferenceMethod> ReferenceMethods() {
  return {{"DQ-2s",
           Options(ClosedFormMethod::kDqTwoStep,
                   ClosedFormOptions::DualShift::kNSquared)},
          {"DQ-2s-lam",
           Options(ClosedFormMethod::kDqTwoStep,
                   ClosedFormOptions::DualShift::kSigma1Squared)},
          {"Qua-2s", Options(ClosedFormMethod::kQuatTwoStep)},
          {"DQ-st", Options(ClosedFormMethod::kDqOneStep)},
          {"Li-Kron", Options(ClosedFormMethod::kLi)},
          {"Shah", Options(ClosedFormMethod::kShah)}};
}

YAML::Node LoadReferenceCase(const std::string& name) {
  const YAML::Node root = YAML::LoadFile(std::string(HANDEYE_TEST_DATA_DIR) +
                                         "/closed_form_vectors.json");
  for (const YAML::Node& c : root["cases"]) {
    if (c["name"].as<std::string>() == name) return c;
  }
  ADD_FAILURE() << "no case " << name;
  return YAML::Node();
}

class ReferenceVectors : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceVectors, EveryMethodReproducesTheReference) {
  const YAML::Node c = LoadReferenceCase(GetParam());
  ASSERT_TRUE(c.IsDefined());
  const std::vector<Rigid3d> a = ReadPoses(c["A"]);
  const std::vector<Rigid3d> b = ReadPoses(c["B"]);
  ASSERT_EQ(a.size(), b.size());
  for (const ReferenceMethod& m : ReferenceMethods()) {
    SCOPED_TRACE(m.key);
    Rigid3d x, y;
    ClosedFormSummary summary;
    ASSERT_TRUE(SolveAxyb(a, b, m.options, &x, &y, &summary))
        << summary.message;
    EXPECT_EQ(summary.status, ClosedFormStatus::kOk) << summary.message;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(summary.singular_values[k],
                  c["sv_Cr"][k].as<double>(),
                  1e-9 * a.size());
    }
    ExpectMatchesReference(x, c["expected"][m.key]["X"], 1e-9);
    ExpectMatchesReference(y, c["expected"][m.key]["Y"], 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(ClosedForm,
                         ReferenceVectors,
                         ::testing::Values("noise_free_n5", "noisy_n12"));

// One rotation axis with the flange moving across it: solved except the
// translation along the axis (core/closed_form_one_axis.cc; the truly
// degenerate case, the flange in one place, is closed_form_refusal_test's).
TEST(ClosedForm, ReferenceParallelAxesCaseIsUnderdetermined) {
  const YAML::Node c = LoadReferenceCase("parallel_axes_n6");
  ASSERT_TRUE(c.IsDefined());
  const std::vector<Rigid3d> a = ReadPoses(c["A"]);
  const std::vector<Rigid3d> b = ReadPoses(c["B"]);
  for (const ReferenceMethod& m : ReferenceMethods()) {
    SCOPED_TRACE(m.key);
    Rigid3d x, y;
    ClosedFormSummary summary;
    EXPECT_TRUE(SolveAxyb(a, b, m.options, &x, &y, &summary));
    EXPECT_EQ(summary.status, ClosedFormStatus::kUnderdetermined);
    EXPECT_THAT(summary.message,
                HasSubstr("underdetermined: all relative rotations are about "
                          "one axis"));
    EXPECT_NEAR(summary.undetermined_translation.norm(), 1.0, 1e-9);
    EXPECT_NEAR(summary.undetermined_axis.norm(), 1.0, 1e-12);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(summary.singular_values[k],
                  c["sv_Cr"][k].as<double>(),
                  1e-9 * a.size());
    }
  }
}

// Solved anyway (internal API): the one-step methods still determine the
// rotation of parallel-axes data (core/CLOSED_FORM.md §6.1), and Li's minimum-norm
// least squares picks the reference's member of the translation family.
TEST(ClosedForm, ReferenceParallelAxesOneStepRotationsSolvedAnyway) {
  const YAML::Node c = LoadReferenceCase("parallel_axes_n6");
  ASSERT_TRUE(c.IsDefined());
  internal::AxybInput input;
  ASSERT_TRUE(internal::PrepareAxybInput(
      ReadPoses(c["A"]), ReadPoses(c["B"]), &input, nullptr));
  internal::AlignSigns(input.dq_b, &input.dq_a);
  for (const char* key : {"DQ-st", "Li-Kron"}) {
    SCOPED_TRACE(key);
    Rigid3d x, y;
    if (std::string(key) == "Li-Kron") {
      internal::SolveLi(input, &x, &y);
      ExpectMatchesReference(x, c["expected"][key]["X"], 1e-9);
      ExpectMatchesReference(y, c["expected"][key]["Y"], 1e-9);
    } else {
      internal::SolveDqOneStep(input, &x, &y);
    }
    for (const char* unknown : {"X", "Y"}) {
      const Eigen::Matrix3d expected =
          ReadMatrix4(c["expected"][key][unknown]).topLeftCorner<3, 3>();
      const Rigid3d& actual = std::string(unknown) == "X" ? x : y;
      EXPECT_LT((actual.RotationMatrix() - expected).cwiseAbs().maxCoeff(),
                1e-9);
    }
  }
}
}  // namespace
}  // namespace handeye
