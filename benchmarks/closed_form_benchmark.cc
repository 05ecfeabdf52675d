// Times every closed form and OpenCV's solvers on the same A_i X = Y B_i
// data (core/CLOSED_FORM.md §7 problems: 40° rotation ball, 0.1° / 0.5 mm noise
// on every pose), n = 10, 20, 100, 1000.
//
//   build/bin/closed_form_benchmark --benchmark_min_time=0.2
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/closed_form.h"
#include "core/sim/synthetic_axyb.h"

namespace handeye {
namespace {

AxybProblem Problem(int n) {
  AxybProblemOptions options;
  options.poses = n;
  options.rotation_noise = 0.1 * M_PI / 180.0;
  options.translation_noise = 0.0005;
  options.seed = 7;
  return MakeAxybProblem(options);
}

void BM_ClosedForm(benchmark::State& state, ClosedFormMethod method) {
  const AxybProblem problem = Problem(static_cast<int>(state.range(0)));
  ClosedFormOptions options;
  options.method = method;
  Rigid3d x, y;
  ClosedFormSummary summary;
  for (auto _ : state) {
    const bool ok = SolveAxyb(problem.a, problem.b, options, &x, &y, &summary);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(x);
  }
  if (!summary.Usable()) state.SkipWithError(summary.message.c_str());
}

struct CvPoses {
  std::vector<cv::Mat> r_a, t_a, r_b, t_b;          // A_i and B_i
  std::vector<cv::Mat> r_b_inv, t_b_inv;            // B_i^-1 (AX = XB form)
};

CvPoses ToCv(const AxybProblem& problem) {
  CvPoses out;
  auto push = [](const Rigid3d& pose, std::vector<cv::Mat>* r,
                 std::vector<cv::Mat>* t) {
    cv::Mat rm, tm;
    cv::eigen2cv(Eigen::Matrix3d(pose.RotationMatrix()), rm);
    cv::eigen2cv(Eigen::Vector3d(pose.translation), tm);
    r->push_back(rm);
    t->push_back(tm);
  };
  for (size_t i = 0; i < problem.a.size(); ++i) {
    push(problem.a[i], &out.r_a, &out.t_a);
    push(problem.b[i], &out.r_b, &out.t_b);
    push(problem.b[i].Inverse(), &out.r_b_inv, &out.t_b_inv);
  }
  return out;
}

// OpenCV writes A X = Y B as cRw wRb = cRg gRb: A -> world2cam,
// B -> base2gripper, X -> base2world, Y -> gripper2cam.
void BM_OpenCvRobotWorld(benchmark::State& state,
                         cv::RobotWorldHandEyeCalibrationMethod method) {
  const CvPoses poses = ToCv(Problem(static_cast<int>(state.range(0))));
  cv::Mat r_x, t_x, r_y, t_y;
  for (auto _ : state) {
    cv::calibrateRobotWorldHandEye(poses.r_a, poses.t_a, poses.r_b, poses.t_b,
                                   r_x, t_x, r_y, t_y, method);
    benchmark::DoNotOptimize(r_x.data);
  }
}

// AX = XB (hand-eye only): gripper2base = A_i, target2cam = B_i^-1.
void BM_OpenCvHandEye(benchmark::State& state, cv::HandEyeCalibrationMethod method) {
  const CvPoses poses = ToCv(Problem(static_cast<int>(state.range(0))));
  cv::Mat r_x, t_x;
  for (auto _ : state) {
    cv::calibrateHandEye(poses.r_a, poses.t_a, poses.r_b_inv, poses.t_b_inv,
                         r_x, t_x, method);
    benchmark::DoNotOptimize(r_x.data);
  }
}

#define HANDEYE_SIZES ->Arg(10)->Arg(20)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond)

BENCHMARK_CAPTURE(BM_ClosedForm, dq_two_step, ClosedFormMethod::kDqTwoStep) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_ClosedForm, quat_two_step, ClosedFormMethod::kQuatTwoStep) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_ClosedForm, dq_one_step, ClosedFormMethod::kDqOneStep) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_ClosedForm, li, ClosedFormMethod::kLi) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_ClosedForm, shah, ClosedFormMethod::kShah) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_OpenCvRobotWorld, opencv_shah, cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_OpenCvRobotWorld, opencv_li, cv::CALIB_ROBOT_WORLD_HAND_EYE_LI) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_OpenCvHandEye, opencv_park, cv::CALIB_HAND_EYE_PARK) HANDEYE_SIZES;

}  // namespace
}  // namespace handeye

BENCHMARK_MAIN();
