// The bench's OpenCV adapter (tools/bench/bench_opencv.h): which equation
// it hands to OpenCV. On exact A_i X = Y B_i data every one of the seven
// methods must return the truth (a frame given inverted or swapped would
// not); on noisy data Li and Shah must return what core/closed_form.h's Li
// and Shah return, which tests/core/closed_form_opencv_test.cc pins to
// OpenCV fed term for term: the same algorithm on the same least-squares
// problem. (Fed the inverted equation B_i^-1 Y^-1 = X^-1 A_i^-1, OpenCV
// solves another least-squares problem and its answer moves at the noise
// level: ~1e-3 rad on these data.)
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "tests/test_util.h"
#include "tools/bench/bench_opencv.h"

namespace handeye {
namespace {

using testing::GaussianVector;
using testing::RandomRigid;
using testing::Rigid3Near;

// n pairs A_i, B_i = Y^-1 A_i X, B_i then perturbed by `rotation_noise` rad
// and `translation_noise` m per axis (0: exact). The A_i rotate within
// 0.8 rad of one orientation, as a robot's poses over a board do: OpenCV's
// Tsai, Horaud and Daniilidis are not exact on relative motions near
// 180 deg (uniformly random rotations), which is no matter of the adapter.
void MakePairs(int n, double rotation_noise, double translation_noise,
               std::vector<Rigid3d>* a, std::vector<Rigid3d>* b, Rigid3d* x,
               Rigid3d* y) {
  *x = RandomRigid(0.1);
  *y = RandomRigid(0.5);
  const Eigen::Matrix3d centre = testing::RandomRotation();
  for (int i = 0; i < n; ++i) {
    const Rigid3d ai = Rigid3d::FromRotationTranslation(
        centre * testing::RandomRotationInBall(0.8), GaussianVector(0.4));
    const Rigid3d noise = Rigid3d::FromRotationTranslation(
        ExpSO3(GaussianVector(rotation_noise)),
        GaussianVector(translation_noise));
    a->push_back(ai);
    b->push_back(noise * (y->Inverse() * ai * *x));
  }
}

TEST(BenchOpenCv, EveryMethodReturnsTheTruthOnExactData) {
  for (int scene = 0; scene < 3; ++scene) {
    SCOPED_TRACE("scene " + std::to_string(scene));
    std::vector<Rigid3d> a, b;
    Rigid3d x_true, y_true;
    MakePairs(12, 0.0, 0.0, &a, &b, &x_true, &y_true);
    const OpenCvAxybInput input = ToOpenCv(a, b);
    for (const OpenCvMethod method : AllOpenCvMethods()) {
      SCOPED_TRACE(OpenCvMethodName(method));
      Rigid3d x, y;
      std::string error;
      ASSERT_TRUE(SolveAxybOpenCv(input, method, &x, &y, &error)) << error;
      EXPECT_THAT(x, Rigid3Near(x_true, 1e-9, 1e-9));
      EXPECT_THAT(y, Rigid3Near(y_true, 1e-9, 1e-9));
    }
  }
}

TEST(BenchOpenCv, LiAndShahMatchTheSameAlgorithmOnNoisyData) {
  const struct {
    OpenCvMethod opencv;
    ClosedFormMethod ours;
  } pairs[] = {{OpenCvMethod::kLi, ClosedFormMethod::kLi},
               {OpenCvMethod::kShah, ClosedFormMethod::kShah}};
  for (int scene = 0; scene < 3; ++scene) {
    SCOPED_TRACE("scene " + std::to_string(scene));
    std::vector<Rigid3d> a, b;
    Rigid3d x_true, y_true;
    // 0.5 deg and 2 mm per pose.
    MakePairs(20, 0.5 * M_PI / 180.0, 0.002, &a, &b, &x_true, &y_true);
    const OpenCvAxybInput input = ToOpenCv(a, b);
    for (const auto& pair : pairs) {
      SCOPED_TRACE(OpenCvMethodName(pair.opencv));
      Rigid3d x, y;
      std::string error;
      ASSERT_TRUE(SolveAxybOpenCv(input, pair.opencv, &x, &y, &error))
          << error;
      ClosedFormOptions options;
      options.method = pair.ours;
      Rigid3d x_ours, y_ours;
      ClosedFormSummary summary;
      ASSERT_TRUE(SolveAxyb(a, b, options, &x_ours, &y_ours, &summary))
          << summary.message;
      // The noise moves the answer away from the truth ...
      EXPECT_GT(RotationDistance(x.RotationMatrix(), x_true.RotationMatrix()),
                1e-5);
      // ... and both solvers move together.
      EXPECT_THAT(x, Rigid3Near(x_ours, 1e-9, 1e-9));
      EXPECT_THAT(y, Rigid3Near(y_ours, 1e-9, 1e-9));
    }
  }
}

}  // namespace
}  // namespace handeye
