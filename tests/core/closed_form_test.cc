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


TEST(ClosedFormNames, RoundTrip) {
  for (const ClosedFormMethod m : AllClosedFormMethods()) {
    ClosedFormMethod parsed = ClosedFormMethod::kShah;
    ASSERT_TRUE(ParseClosedFormMethod(ClosedFormMethodName(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  ClosedFormMethod parsed;
  EXPECT_FALSE(ParseClosedFormMethod("tsai", &parsed));
  EXPECT_EQ(AllClosedFormMethods().size(), 5u);
  EXPECT_STREQ(ClosedFormMethodName(ClosedFormMethod::kDqTwoStep),
               "dq_two_step");
  EXPECT_STREQ(ClosedFormStatusName(ClosedFormStatus::kOk), "ok");
  EXPECT_STREQ(ClosedFormStatusName(ClosedFormStatus::kWeak), "weak");
  EXPECT_STREQ(ClosedFormStatusName(ClosedFormStatus::kDegenerate),
               "degenerate");
  EXPECT_STREQ(ClosedFormStatusName(ClosedFormStatus::kInconsistent),
               "inconsistent");
}

TEST(ClosedFormOptions, IsValidChecksThresholds) {
  std::string error;
  EXPECT_TRUE(ClosedFormOptions().IsValid(&error)) << error;

  ClosedFormOptions options;
  options.degenerate_rho = -1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("degenerate_rho"));

  options = ClosedFormOptions();
  options.exact_degenerate_gap = std::nan("");
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("exact_degenerate_gap"));

  options = ClosedFormOptions();
  options.inconsistent_rotation_rms = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("inconsistent_rotation_rms"));

  options = ClosedFormOptions();
  options.weak_gap = INFINITY;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("weak_gap"));

  options = ClosedFormOptions();
  options.expected_rotation_noise = -0.1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("expected_rotation_noise"));

  options = ClosedFormOptions();
  options.weak_rho = 5.0;  // below degenerate_rho = 10
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(options.IsValid(nullptr));
}

// --- Noise-free exactness --------------------------------------------------

TEST(ClosedForm, NoiseFreeRecoveryIsExactForEveryMethod) {
  const int sizes[] = {3, 4, 5, 8, 13, 30, 50};
  for (const double spread : {40.0 * kDeg, 0.0}) {
    for (const int n : sizes) {
      for (int repeat = 0; repeat < 3; ++repeat) {
        const Problem p = MakeProblem(n, spread);
        for (const ClosedFormOptions& options : AllOptions()) {
          SCOPED_TRACE(Describe(options) + ", n = " + std::to_string(n) +
                       (spread > 0 ? ", 40 deg ball" : ", uniform") +
                       ", repeat " + std::to_string(repeat));
          Rigid3d x, y;
          ClosedFormSummary summary;
          ASSERT_TRUE(SolveAxyb(p.a, p.b, options, &x, &y, &summary))
              << summary.message;
          EXPECT_TRUE(summary.Usable());
          EXPECT_EQ(summary.method, options.method);
          EXPECT_EQ(summary.num_poses, n);
          EXPECT_THAT(x, Rigid3Near(p.x, 1e-9, 1e-9));
          EXPECT_THAT(y, Rigid3Near(p.y, 1e-9, 1e-9));
          EXPECT_LT(summary.mean_rotation_residual, 1e-9);
          EXPECT_LT(summary.mean_translation_residual, 1e-9);
          EXPECT_LT(summary.rotation_noise_rms, 1e-6);
        }
      }
    }
  }
}

// core/CLOSED_FORM.md §6.1: without noise sv(C_r) = {n} u sv(sum R_Bi).
TEST(ClosedForm, SingularValuesAreNAndThoseOfTheSumOfRotations) {
  for (const double spread : {40.0 * kDeg, 0.0}) {
    const int n = 9;
    const Problem p = MakeProblem(n, spread);
    Rigid3d x, y;
    ClosedFormSummary summary;
    ASSERT_TRUE(SolveAxyb(p.a, p.b, ClosedFormOptions(), &x, &y, &summary));
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (const Rigid3d& b : p.b) sum += b.RotationMatrix();
    const Eigen::Vector3d sv =
        Eigen::JacobiSVD<Eigen::Matrix3d>(sum).singularValues();
    EXPECT_NEAR(summary.singular_values[0], n, 1e-12);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(summary.singular_values[k + 1], sv[k], 1e-12);
    }
    EXPECT_NEAR(summary.gap, (n - sv[0]) / n, 1e-12);
    EXPECT_GT(summary.rho, 1e6);
  }
}

// Inputs are re-orthonormalised: non-unit quaternions (e.g. from rounded
// matrices) describe the same rotations.
TEST(ClosedForm, NonUnitInputQuaternionsAreNormalised) {
  Problem p = MakeProblem(10, 40.0 * kDeg);
  AddNoise(0.1 * kDeg, 0.0005, &p);
  std::vector<Rigid3d> a = p.a, b = p.b;
  for (size_t i = 0; i < a.size(); ++i) {
    a[i].rotation.coeffs() *= 1.0 + 0.01 * static_cast<double>(i);
    b[i].rotation.coeffs() *= -0.97;
  }
  for (const ClosedFormOptions& options : AllOptions()) {
    SCOPED_TRACE(Describe(options));
    Rigid3d x0, y0, x1, y1;
    ClosedFormSummary s0, s1;
    ASSERT_TRUE(SolveAxyb(p.a, p.b, options, &x0, &y0, &s0));
    ASSERT_TRUE(SolveAxyb(a, b, options, &x1, &y1, &s1));
    EXPECT_THAT(x1, Rigid3Near(x0, 1e-12, 1e-12));
    EXPECT_THAT(y1, Rigid3Near(y0, 1e-12, 1e-12));
  }
}

// --- Reference vectors -----------------------------------------------------


// --- Invariances -----------------------------------------------------------

// Solves with the internal pipeline: prepare, align, solve.
void SolveInternal(internal::AxybInput input,
                   const ClosedFormOptions& options,
                   Rigid3d* x,
                   Rigid3d* y,
                   Eigen::Vector4d* singular_values) {
  internal::AlignSigns(input.dq_b, &input.dq_a);
  ClosedFormSummary summary;
  internal::ComputeClosedFormDiagnostics(
      internal::RealSum(input), input.NumPoses(), &summary);
  *singular_values = summary.singular_values;
  internal::SolveUnchecked(input, options, x, y);
}

TEST(SignAlignment, SolutionIsInvariantToQuaternionSignScrambles) {
  for (const double spread : {40.0 * kDeg, 0.0}) {
    Problem p = MakeProblem(15, spread);
    AddNoise(0.1 * kDeg, 0.0005, &p);
    internal::AxybInput input;
    std::string error;
    ASSERT_TRUE(internal::PrepareAxybInput(p.a, p.b, &input, &error)) << error;
    for (const ClosedFormOptions& options : AllOptions()) {
      SCOPED_TRACE(Describe(options));
      Rigid3d x0, y0;
      Eigen::Vector4d sv0;
      SolveInternal(input, options, &x0, &y0, &sv0);
      EXPECT_THAT(x0, Rigid3Near(p.x, 0.01, 0.01));
      for (int trial = 0; trial < 5; ++trial) {
        internal::AxybInput scrambled = input;
        for (int i = 0; i < scrambled.NumPoses(); ++i) {
          if (Uniform(0, 1) < 0.5) scrambled.dq_a[i] = -scrambled.dq_a[i];
          if (Uniform(0, 1) < 0.5) scrambled.dq_b[i] = -scrambled.dq_b[i];
        }
        Rigid3d x1, y1;
        Eigen::Vector4d sv1;
        SolveInternal(scrambled, options, &x1, &y1, &sv1);
        EXPECT_LT((sv1 - sv0).norm(), 1e-12);
        EXPECT_THAT(x1, Rigid3Near(x0, 1e-12, 1e-12));
        EXPECT_THAT(y1, Rigid3Near(y0, 1e-12, 1e-12));
      }
    }
  }
}

TEST(SignAlignment, AlignedPosesAgreeWithOneQuaternionPair) {
  // Noise-free: after alignment q_Ai q_X = q_Y q_Bi with one sign for all i.
  const Problem p = MakeProblem(20, 0.0);
  internal::AxybInput input;
  ASSERT_TRUE(internal::PrepareAxybInput(p.a, p.b, &input, nullptr));
  for (int i = 0; i < input.NumPoses(); ++i) {
    if (Uniform(0, 1) < 0.5) input.dq_a[i] = -input.dq_a[i];
  }
  const std::vector<int> signs = internal::AlignSigns(input.dq_b, &input.dq_a);
  ASSERT_EQ(signs.size(), 20u);
  const Eigen::Vector4d qx = QuaternionToWxyz(p.x.rotation);
  const Eigen::Vector4d qy = QuaternionToWxyz(p.y.rotation);
  const Eigen::Vector4d first =
      internal::PoseRealMatrix(input.dq_a[0], input.dq_b[0]) * qx;
  const double sign = first.dot(qy) > 0 ? 1.0 : -1.0;
  for (int i = 0; i < input.NumPoses(); ++i) {
    const Eigen::Vector4d mq =
        internal::PoseRealMatrix(input.dq_a[i], input.dq_b[i]) * qx;
    EXPECT_LT((mq - sign * qy).norm(), 1e-12) << "pose " << i;
  }
  Eigen::Vector4d sv =
      Eigen::JacobiSVD<Eigen::Matrix4d>(internal::RealSum(input))
          .singularValues();
  EXPECT_NEAR(sv[0], 20.0, 1e-12);
}

TEST(ClosedForm, SolutionIsInvariantToPoseOrder) {
  Problem p = MakeProblem(12, 40.0 * kDeg);
  AddNoise(0.1 * kDeg, 0.0005, &p);
  std::vector<int> order(p.a.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), Rng());
  std::reverse(order.begin(), order.begin() + 4);
  std::vector<Rigid3d> a, b;
  for (const int i : order) {
    a.push_back(p.a[i]);
    b.push_back(p.b[i]);
  }
  for (const ClosedFormOptions& options : AllOptions()) {
    SCOPED_TRACE(Describe(options));
    Rigid3d x0, y0, x1, y1;
    ClosedFormSummary s0, s1;
    ASSERT_TRUE(SolveAxyb(p.a, p.b, options, &x0, &y0, &s0));
    ASSERT_TRUE(SolveAxyb(a, b, options, &x1, &y1, &s1));
    EXPECT_THAT(x1, Rigid3Near(x0, 1e-11, 1e-11));
    EXPECT_THAT(y1, Rigid3Near(y0, 1e-11, 1e-11));
    EXPECT_LT((s1.singular_values - s0.singular_values).norm(), 1e-11);
    EXPECT_NEAR(
        s1.mean_translation_residual, s0.mean_translation_residual, 1e-12);
  }
}

TEST(ClosedForm, TwoStepMethodsAreInvariantToTheLengthUnit) {
  Problem p = MakeProblem(15, 40.0 * kDeg);
  AddNoise(0.1 * kDeg, 0.0005, &p);
  std::vector<Rigid3d> a_mm, b_mm;
  for (size_t i = 0; i < p.a.size(); ++i) {
    a_mm.push_back(Scaled(p.a[i], 1000.0));
    b_mm.push_back(Scaled(p.b[i], 1000.0));
  }
  for (const ClosedFormOptions& options :
       {Options(ClosedFormMethod::kDqTwoStep),
        Options(ClosedFormMethod::kDqTwoStep,
                ClosedFormOptions::DualShift::kNSquared),
        Options(ClosedFormMethod::kQuatTwoStep),
        Options(ClosedFormMethod::kShah)}) {
    SCOPED_TRACE(Describe(options));
    Rigid3d x_m, y_m, x_mm, y_mm;
    ClosedFormSummary s_m, s_mm;
    ASSERT_TRUE(SolveAxyb(p.a, p.b, options, &x_m, &y_m, &s_m));
    ASSERT_TRUE(SolveAxyb(a_mm, b_mm, options, &x_mm, &y_mm, &s_mm));
    EXPECT_LT(RotationDistance(x_m.RotationMatrix(), x_mm.RotationMatrix()),
              1e-12);
    EXPECT_LT(RotationDistance(y_m.RotationMatrix(), y_mm.RotationMatrix()),
              1e-12);
    EXPECT_LT((x_mm.translation / 1000.0 - x_m.translation).norm() /
                  x_m.translation.norm(),
              1e-9);
    EXPECT_LT((y_mm.translation / 1000.0 - y_m.translation).norm() /
                  y_m.translation.norm(),
              1e-9);
    EXPECT_NEAR(s_mm.mean_translation_residual / 1000.0,
                s_m.mean_translation_residual,
                1e-12);
    EXPECT_EQ(s_m.status, s_mm.status);
  }
}

// core/CLOSED_FORM.md §7: with exact rotations the dual part of DQ two-step is the
// Dornaika-Horaud translation least squares.
TEST(ClosedForm, DqTwoStepEqualsQuatTwoStepWithTranslationNoiseOnly) {
  for (const double spread : {40.0 * kDeg, 0.0}) {
    for (const int n : {4, 12, 30}) {
      Problem p = MakeProblem(n, spread);
      AddNoise(0.0, 0.001, &p);
      Rigid3d xq, yq;
      ClosedFormSummary sq;
      ASSERT_TRUE(SolveAxyb(
          p.a, p.b, Options(ClosedFormMethod::kQuatTwoStep), &xq, &yq, &sq));
      EXPECT_GT(sq.mean_translation_residual, 1e-4);
      for (const auto shift : {ClosedFormOptions::DualShift::kSigma1Squared,
                               ClosedFormOptions::DualShift::kNSquared}) {
        Rigid3d xd, yd;
        ClosedFormSummary sd;
        ASSERT_TRUE(SolveAxyb(p.a,
                              p.b,
                              Options(ClosedFormMethod::kDqTwoStep, shift),
                              &xd,
                              &yd,
                              &sd));
        EXPECT_LT(RotationDistance(xd.RotationMatrix(), xq.RotationMatrix()),
                  1e-12);
        EXPECT_LT(RelativeError(xd.translation, xq.translation), 1e-9);
        EXPECT_LT(RelativeError(yd.translation, yq.translation), 1e-9);
      }
    }
  }
}

TEST(ClosedForm, RotationOfDqTwoStepQuatTwoStepAndShahAgreeUnderNoise) {
  Problem p = MakeProblem(20, 40.0 * kDeg);
  AddNoise(0.1 * kDeg, 0.0005, &p);
  Rigid3d x[3], y[3];
  const ClosedFormMethod methods[] = {ClosedFormMethod::kDqTwoStep,
                                      ClosedFormMethod::kQuatTwoStep,
                                      ClosedFormMethod::kShah};
  for (int k = 0; k < 3; ++k) {
    ClosedFormSummary summary;
    ASSERT_TRUE(
        SolveAxyb(p.a, p.b, Options(methods[k]), &x[k], &y[k], &summary));
    EXPECT_EQ(summary.status, ClosedFormStatus::kOk) << summary.message;
    EXPECT_THAT(x[k], Rigid3Near(p.x, 0.5 * kDeg, 0.01));
    EXPECT_THAT(y[k], Rigid3Near(p.y, 0.5 * kDeg, 0.01));
    // phi_rms estimates the per-pose residual angle (0.1 deg per axis on A
    // and B: about 0.24 deg rms).
    EXPECT_GT(summary.rotation_noise_rms, 0.15 * kDeg);
    EXPECT_LT(summary.rotation_noise_rms, 0.35 * kDeg);
  }
  EXPECT_LT(RotationDistance(x[0].RotationMatrix(), x[1].RotationMatrix()),
            1e-12);
  EXPECT_LT(RotationDistance(y[0].RotationMatrix(), y[1].RotationMatrix()),
            1e-12);
  // Shah ~ Qua to far below the noise (core/CLOSED_FORM.md §4.5).
  EXPECT_LT(RotationDistance(x[2].RotationMatrix(), x[1].RotationMatrix()),
            1e-3 * kDeg);
}

// --- Refusals --------------------------------------------------------------

// A_i rotations about one flange axis w = R_X v, so the common axis of the
// relative B motions is v in the camera frame.
}  // namespace
}  // namespace handeye
