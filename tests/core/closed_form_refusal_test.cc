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

Problem MakeParallelAxesProblem(int n, const Eigen::Vector3d& v) {
  Problem p = MakeProblem(n, 40.0 * kDeg);
  const Eigen::Matrix3d r0 = RandomRotation();
  const Eigen::Vector3d w = p.x.RotationMatrix() * v;
  for (int i = 0; i < n; ++i) {
    // A_i = R0 Rot(w, theta_i): relative flange motions all about w, the
    // flange in one place (with translations across the axis the data
    // determine all but one translation: closed_form_one_axis_test.cc).
    p.a[i].rotation = Eigen::Quaterniond(
        Eigen::Matrix3d(r0 * ExpSO3(w * Uniform(-1.5, 1.5))));
    p.a[i].translation = p.a[0].translation;
    p.b[i] = p.y.Inverse() * p.a[i] * p.x;
  }
  return p;
}

TEST(ClosedFormRefusal, ParallelAxesAreDegenerateWithTheAxisNamed) {
  const Eigen::Vector3d v(0.0, 0.0, 1.0);
  for (const double noise : {0.0, 0.05 * kDeg}) {
    Problem p = MakeParallelAxesProblem(8, v);
    AddNoise(noise, noise > 0 ? 0.0005 : 0.0, &p);
    for (const ClosedFormOptions& options : AllOptions()) {
      SCOPED_TRACE(Describe(options) + ", noise " + std::to_string(noise));
      Rigid3d x, y;
      ClosedFormSummary summary;
      EXPECT_FALSE(SolveAxyb(p.a, p.b, options, &x, &y, &summary));
      EXPECT_EQ(summary.status, ClosedFormStatus::kDegenerate);
      EXPECT_FALSE(summary.Usable());
      EXPECT_THAT(summary.message,
                  HasSubstr("rotation about and translation along axis "
                            "[0.00, 0.00, 1.00] undetermined; add rotations "
                            "about an axis perpendicular to it"));
      EXPECT_LT((summary.undetermined_axis - v).norm(), 0.01);
    }
  }
}

TEST(ClosedFormRefusal, ParallelAxesNameAnObliqueAxis) {
  const Eigen::Vector3d v = Eigen::Vector3d(1.0, -2.0, 2.0) / 3.0;
  const Problem p = MakeParallelAxesProblem(6, v);
  Rigid3d x, y;
  ClosedFormSummary summary;
  EXPECT_FALSE(SolveAxyb(p.a, p.b, ClosedFormOptions(), &x, &y, &summary));
  EXPECT_EQ(summary.status, ClosedFormStatus::kDegenerate);
  // Sign normalised: the largest component (here the first of two equal
  // magnitudes, or the third) is positive; either way +-v.
  EXPECT_LT(std::min((summary.undetermined_axis - v).norm(),
                     (summary.undetermined_axis + v).norm()),
            1e-9);
  EXPECT_THAT(summary.message, HasSubstr("0.33"));
  EXPECT_THAT(summary.message, HasSubstr("0.67"));
}

TEST(ClosedFormRefusal, PureTranslationIsDegenerate) {
  for (const double noise : {0.0, 0.05 * kDeg}) {
    Problem p = MakeProblem(10, 40.0 * kDeg);
    const Eigen::Quaterniond r0(RandomRotation());
    for (size_t i = 0; i < p.a.size(); ++i) {
      p.a[i].rotation = r0;
      p.b[i] = p.y.Inverse() * p.a[i] * p.x;
    }
    AddNoise(noise, noise > 0 ? 0.0005 : 0.0, &p);
    for (const ClosedFormOptions& options : AllOptions()) {
      SCOPED_TRACE(Describe(options) + ", noise " + std::to_string(noise));
      Rigid3d x, y;
      ClosedFormSummary summary;
      EXPECT_FALSE(SolveAxyb(p.a, p.b, options, &x, &y, &summary));
      EXPECT_EQ(summary.status, ClosedFormStatus::kDegenerate);
      EXPECT_THAT(summary.message,
                  HasSubstr("the rotation is undetermined: all poses have the "
                            "same orientation; add rotations about two "
                            "different axes"));
      EXPECT_EQ(summary.undetermined_axis, Eigen::Vector3d::Zero());
    }
  }
}

TEST(ClosedFormRefusal, FewerThanThreePoses) {
  const Problem p = MakeProblem(2, 40.0 * kDeg);
  for (const ClosedFormOptions& options : AllOptions()) {
    SCOPED_TRACE(Describe(options));
    Rigid3d x, y;
    ClosedFormSummary summary;
    EXPECT_FALSE(SolveAxyb(p.a, p.b, options, &x, &y, &summary));
    EXPECT_EQ(summary.status, ClosedFormStatus::kDegenerate);
    EXPECT_EQ(summary.num_poses, 2);
    EXPECT_THAT(summary.message, HasSubstr("only 2 pose"));
    EXPECT_THAT(summary.message,
                HasSubstr("at least 3 poses with non-parallel rotation axes"));
    EXPECT_FALSE(SolveAxyb({}, {}, options, &x, &y, &summary));
    EXPECT_THAT(summary.message, HasSubstr("only 0 pose"));
  }
}

TEST(ClosedFormRefusal, InvertedPosesAreInconsistent) {
  for (const bool invert_b : {true, false}) {
    for (const double spread : {40.0 * kDeg, 0.0}) {
      Problem p = MakeProblem(12, spread);
      AddNoise(0.05 * kDeg, 0.0002, &p);
      for (size_t i = 0; i < p.a.size(); ++i) {
        if (invert_b) {
          p.b[i] = p.b[i].Inverse();
        } else {
          p.a[i] = p.a[i].Inverse();
        }
      }
      for (const ClosedFormOptions& options : AllOptions()) {
        SCOPED_TRACE(Describe(options) + (invert_b ? ", B" : ", A") +
                     " inverted, spread " + std::to_string(spread));
        Rigid3d x, y;
        ClosedFormSummary summary;
        EXPECT_FALSE(SolveAxyb(p.a, p.b, options, &x, &y, &summary));
        EXPECT_EQ(summary.status, ClosedFormStatus::kInconsistent);
        EXPECT_THAT(summary.message,
                    StartsWith("inconsistent: the rotation residual"));
        EXPECT_THAT(summary.message, HasSubstr("phi_rms = "));
        EXPECT_THAT(summary.message, HasSubstr("order"));
        EXPECT_THAT(summary.message, HasSubstr("outlier"));
        EXPECT_GT(summary.rotation_noise_rms, 2.0 * kDeg);
      }
    }
  }
}

TEST(ClosedFormRefusal, ExpectedNoiseRaisesTheConsistencyLimit) {
  Problem p = MakeProblem(15, 40.0 * kDeg);
  AddNoise(2.5 * kDeg, 0.0005, &p);  // phi_rms ~ 6 deg
  Rigid3d x, y;
  ClosedFormSummary summary;
  ClosedFormOptions options;
  EXPECT_FALSE(SolveAxyb(p.a, p.b, options, &x, &y, &summary));
  EXPECT_EQ(summary.status, ClosedFormStatus::kInconsistent);
  options.expected_rotation_noise = 2.5 * kDeg;
  EXPECT_TRUE(SolveAxyb(p.a, p.b, options, &x, &y, &summary))
      << summary.message;
  EXPECT_TRUE(summary.Usable());
}

// Lengths in another unit on one side: the rotations agree, the
// translations do not. Every method refuses it as inconsistent; the same
// problem with consistent lengths and noise passes (no false alarm), and
// the test can be switched off.
TEST(ClosedFormRefusal, LengthsInAnotherUnitAreInconsistent) {
  for (const double scale : {1000.0, 0.001}) {
    for (int trial = 0; trial < 10; ++trial) {
      Problem p = MakeProblem(12, 40.0 * kDeg);
      AddNoise(0.05 * kDeg, 0.0005, &p);
      const Problem clean = p;
      for (Rigid3d& a : p.a) a.translation *= scale;
      for (const ClosedFormOptions& options : AllOptions()) {
        SCOPED_TRACE(Describe(options) + " x" + std::to_string(scale));
        Rigid3d x, y;
        ClosedFormSummary summary;
        EXPECT_TRUE(SolveAxyb(clean.a, clean.b, options, &x, &y, &summary))
            << summary.message;
        EXPECT_FALSE(SolveAxyb(p.a, p.b, options, &x, &y, &summary));
        EXPECT_EQ(summary.status, ClosedFormStatus::kInconsistent);
        EXPECT_THAT(summary.message,
                    StartsWith("inconsistent: the translation residual"));
        EXPECT_LT(summary.rotation_noise_rms, 1.0 * kDeg);
        ClosedFormOptions off = options;
        off.check_translation = false;
        EXPECT_TRUE(SolveAxyb(p.a, p.b, off, &x, &y, &summary));
      }
    }
  }
}

TEST(ClosedFormRefusal, NonFiniteInputIsRejected) {
  Problem p = MakeProblem(5, 40.0 * kDeg);
  p.b[3].translation.x() = std::nan("");
  Rigid3d x, y;
  ClosedFormSummary summary;
  EXPECT_FALSE(SolveAxyb(p.a, p.b, ClosedFormOptions(), &x, &y, &summary));
  EXPECT_FALSE(summary.Usable());
  EXPECT_THAT(summary.message, HasSubstr("pose 3"));
}

TEST(ClosedForm, WeakExcitationSolvesWithAWarning) {
  Problem p = MakeProblem(15, 3.0 * kDeg);
  AddNoise(0.1 * kDeg, 0.0005, &p);
  for (const ClosedFormOptions& options : AllOptions()) {
    SCOPED_TRACE(Describe(options));
    Rigid3d x, y;
    ClosedFormSummary summary;
    ASSERT_TRUE(SolveAxyb(p.a, p.b, options, &x, &y, &summary))
        << summary.message;
    EXPECT_EQ(summary.status, ClosedFormStatus::kWeak);
    EXPECT_TRUE(summary.Usable());
    EXPECT_THAT(summary.message, StartsWith("weak:"));
    EXPECT_THAT(summary.message, HasSubstr("wider range of orientations"));
    EXPECT_LT(summary.gap, 5e-3);
    EXPECT_GT(summary.predicted_rotation_error, 0.3 * kDeg);
  }
}

TEST(ClosedForm, WellExcitedNoisyDataAreOk) {
  Problem p = MakeProblem(20, 40.0 * kDeg);
  AddNoise(0.1 * kDeg, 0.0005, &p);
  for (const ClosedFormOptions& options : AllOptions()) {
    SCOPED_TRACE(Describe(options));
    Rigid3d x, y;
    ClosedFormSummary summary;
    ASSERT_TRUE(SolveAxyb(p.a, p.b, options, &x, &y, &summary));
    EXPECT_EQ(summary.status, ClosedFormStatus::kOk) << summary.message;
    EXPECT_TRUE(summary.message.empty());
    EXPECT_THAT(x, Rigid3Near(p.x, 1.0 * kDeg, 0.01));
    EXPECT_THAT(y, Rigid3Near(p.y, 1.0 * kDeg, 0.02));
    EXPECT_GT(summary.mean_rotation_residual, 0.05 * kDeg);
    EXPECT_LT(summary.mean_rotation_residual, 0.5 * kDeg);
    EXPECT_GT(summary.mean_translation_residual, 1e-4);
    EXPECT_LT(summary.mean_translation_residual, 0.01);
  }
}

}  // namespace
}  // namespace handeye
