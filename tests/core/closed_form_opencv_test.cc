// Li and Shah against OpenCV's calibrateRobotWorldHandEye: the same
// algorithms on the same noisy A_i X = Y B_i data must give the same X and
// Y to rounding. OpenCV solves world2cam_i base2world = gripper2cam
// base2gripper_i; given A_i as world2cam and B_i as base2gripper it solves
// our equation term for term (X = base2world, Y = gripper2cam), as the
// bench adapter of bench_opencv.h does (tests/tools/bench pins it). (Given
// the inverted equation, with the frames' own meaning, it would solve
// another least-squares problem, whose answer differs at the noise level.)
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::GaussianVector;
using testing::RandomRigid;

// n noisy pairs: A_i random, B_i = Y^-1 A_i X, then B_i perturbed by
// `rotation_noise` rad and `translation_noise` m (Gaussian per axis).
void MakeNoisyPairs(int n, double rotation_noise, double translation_noise,
                    std::vector<Rigid3d>* a, std::vector<Rigid3d>* b,
                    Rigid3d* x, Rigid3d* y) {
  *x = RandomRigid(0.1);
  *y = RandomRigid(0.5);
  for (int i = 0; i < n; ++i) {
    const Rigid3d ai = RandomRigid(0.4);
    const Rigid3d exact = y->Inverse() * ai * *x;
    const Rigid3d noise = Rigid3d::FromRotationTranslation(
        ExpSO3(GaussianVector(rotation_noise)),
        GaussianVector(translation_noise));
    a->push_back(ai);
    b->push_back(noise * exact);
  }
}

double RotationGap(const Rigid3d& p, const Rigid3d& q) {
  return RotationDistance(p.RotationMatrix(), q.RotationMatrix());
}
double TranslationGap(const Rigid3d& p, const Rigid3d& q) {
  return (p.translation - q.translation).norm();
}

void Push(const Rigid3d& pose, std::vector<cv::Mat>* r,
          std::vector<cv::Mat>* t) {
  const Eigen::Matrix3d m = pose.RotationMatrix();
  cv::Mat rm(3, 3, CV_64F), tm(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rm.at<double>(i, j) = m(i, j);
    tm.at<double>(i, 0) = pose.translation[i];
  }
  r->push_back(rm);
  t->push_back(tm);
}

Rigid3d FromCv(const cv::Mat& r, const cv::Mat& t) {
  Eigen::Matrix3d m;
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = r.at<double>(i, j);
    v[i] = t.at<double>(i, 0);
  }
  return Rigid3d::FromRotationTranslation(m, v);
}

// A_i X = Y B_i solved by cv::calibrateRobotWorldHandEye term for term.
void SolveWithOpenCv(const std::vector<Rigid3d>& a,
                     const std::vector<Rigid3d>& b,
                     cv::RobotWorldHandEyeCalibrationMethod method,
                     Rigid3d* x, Rigid3d* y) {
  std::vector<cv::Mat> r_a, t_a, r_b, t_b;
  for (size_t i = 0; i < a.size(); ++i) {
    Push(a[i], &r_a, &t_a);
    Push(b[i], &r_b, &t_b);
  }
  cv::Mat r_x, t_x, r_y, t_y;
  cv::calibrateRobotWorldHandEye(r_a, t_a, r_b, t_b, r_x, t_x, r_y, t_y,
                                 method);
  *x = FromCv(r_x, t_x);
  *y = FromCv(r_y, t_y);
}

struct Pairing {
  ClosedFormMethod ours;
  cv::RobotWorldHandEyeCalibrationMethod opencv;
  const char* name;
};

class OpenCvAgreementTest : public ::testing::TestWithParam<Pairing> {};

TEST_P(OpenCvAgreementTest, SameAnswerOnNoisyData) {
  for (int scene = 0; scene < 5; ++scene) {
    SCOPED_TRACE("scene " + std::to_string(scene));
    std::vector<Rigid3d> a, b;
    Rigid3d x_true, y_true;
    // 0.5 deg and 2 mm per pose: far from the noise-free case, where any
    // two consistent solvers agree.
    MakeNoisyPairs(20, 0.5 * M_PI / 180.0, 0.002, &a, &b, &x_true, &y_true);

    ClosedFormOptions options;
    options.method = GetParam().ours;
    Rigid3d x, y;
    ClosedFormSummary summary;
    ASSERT_TRUE(SolveAxyb(a, b, options, &x, &y, &summary))
        << summary.message;

    Rigid3d x_cv, y_cv;
    SolveWithOpenCv(a, b, GetParam().opencv, &x_cv, &y_cv);

    // The noise moves both answers well away from the truth ...
    EXPECT_GT(RotationGap(x, x_true), 1e-5);
    // ... and they move together.
    EXPECT_LT(RotationGap(x, x_cv), 1e-9);
    EXPECT_LT(RotationGap(y, y_cv), 1e-9);
    EXPECT_LT(TranslationGap(x, x_cv), 1e-9);
    EXPECT_LT(TranslationGap(y, y_cv), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Methods, OpenCvAgreementTest,
    ::testing::Values(Pairing{ClosedFormMethod::kLi,
                              cv::CALIB_ROBOT_WORLD_HAND_EYE_LI, "li"},
                      Pairing{ClosedFormMethod::kShah,
                              cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH, "shah"}),
    [](const ::testing::TestParamInfo<Pairing>& info) {
      return std::string(info.param.name);
    });

}  // namespace
}  // namespace handeye
