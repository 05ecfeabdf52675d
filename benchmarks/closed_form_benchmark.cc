// Times every closed form and OpenCV's solvers on the same A_i X = Y B_i
// data (core/CLOSED_FORM.md §7 problems: 40° rotation ball, 0.1° / 0.5 mm noise
// on every pose), n = 10, 20, 100, 1000.
//
//   build/bin/closed_form_benchmark --benchmark_min_time=0.2
#include <string>
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "core/closed_form.h"
#include "core/sim/synthetic_axyb.h"
#include "tools/bench/bench_opencv.h"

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

// OpenCV's solvers through the adapter `handeye bench` uses
// (tools/bench/bench_opencv.h): the same conversion and pose conventions,
// so the timings compare the same work.
void BM_OpenCv(benchmark::State& state, OpenCvMethod method) {
  const AxybProblem problem = Problem(static_cast<int>(state.range(0)));
  const OpenCvAxybInput input = ToOpenCv(problem.a, problem.b);
  Rigid3d x, y;
  std::string error;
  for (auto _ : state) {
    const bool ok = SolveAxybOpenCv(input, method, &x, &y, &error);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(x);
  }
  if (!error.empty()) state.SkipWithError(error.c_str());
}

#define HANDEYE_SIZES \
  ->Arg(10)->Arg(20)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond)

BENCHMARK_CAPTURE(BM_ClosedForm, dq_two_step, ClosedFormMethod::kDqTwoStep)
HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_ClosedForm, quat_two_step, ClosedFormMethod::kQuatTwoStep)
HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_ClosedForm, dq_one_step, ClosedFormMethod::kDqOneStep)
HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_ClosedForm, li, ClosedFormMethod::kLi) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_ClosedForm, shah, ClosedFormMethod::kShah) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_OpenCv, opencv_shah, OpenCvMethod::kShah) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_OpenCv, opencv_li, OpenCvMethod::kLi) HANDEYE_SIZES;
BENCHMARK_CAPTURE(BM_OpenCv, opencv_park, OpenCvMethod::kPark) HANDEYE_SIZES;

}  // namespace
}  // namespace handeye

BENCHMARK_MAIN();
