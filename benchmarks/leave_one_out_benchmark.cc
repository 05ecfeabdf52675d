// Times the leave-one-view-out of `handeye calibrate` on a simulated scene
// of 500 views (the paper's arm, 9 x 6 chessboard, 0.3 px) and its parts:
//   * the whole calibration (closed forms, refinement, covariance, report)
//     with and without leave-one-out: the figure that matters, their ratio;
//   * the refinement with and without the one-step estimates of every fold
//     (refine/refinement.h, LeaveOneOutStep);
//   * the fold loop (tools/calib/leave_one_out.h) with the one-step
//     estimates alone, and with every closed form solved on each fold as
//     the report does (RunLeaveOneOut).
//
//   build/bin/leave_one_out_benchmark
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/sim/synthetic_scene.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/leave_one_out.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/report_builder.h"

namespace handeye {
namespace {

constexpr int kViews = 500;

struct Fixture {
  Dataset dataset;
  std::vector<ViewRecord> records;
  Dataset used;
  RefineInput seed;
  RefineOptions options;  // leave_one_out_steps on
  RefineResult refined;
  std::vector<std::string> held_out;
  bool ok = false;
};

const Fixture& SharedFixture() {
  static const Fixture fixture = [] {
    Fixture f;
    SceneOptions scene;
    scene.views = kViews;
    scene.seed = 5;
    std::string error;
    if (!SynthesizeScene(scene, &f.dataset, nullptr, &error)) return f;
    ComputeViewPoses(f.dataset, &f.records);
    const std::vector<ClosedFormRun> runs = RunClosedForms(
        f.dataset.setup, f.records, ClosedFormMethod::kDqTwoStep);
    if (!runs.front().ok) return f;
    f.used = UsedSamples(f.dataset, f.records);
    f.seed = RefineInput{runs.front().robot_side, runs.front().world_side};
    f.options.leave_one_out_steps = true;
    RefineSummary summary;
    if (!Refine(f.used, f.seed, f.options, &f.refined, &summary)) return f;
    for (const SampleResidual& s : summary.samples) {
      if (s.used) f.held_out.push_back(s.sample_id);
    }
    f.ok = f.refined.leave_one_out.size() == f.held_out.size();
    return f;
  }();
  return fixture;
}

void BM_Calibrate500(benchmark::State& state) {
  const Fixture& f = SharedFixture();
  if (!f.ok) {
    state.SkipWithError("scene");
    return;
  }
  CalibrateOptions options;
  options.leave_one_out = state.range(0) != 0;
  for (auto _ : state) {
    CalibrateOutput out;
    std::string error;
    if (!Calibrate(options, f.dataset, &out, &error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::DoNotOptimize(out.refine_result.robot_side);
  }
}
BENCHMARK(BM_Calibrate500)
    ->ArgName("loo")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

void BM_Refine500(benchmark::State& state) {
  const Fixture& f = SharedFixture();
  if (!f.ok) {
    state.SkipWithError("scene");
    return;
  }
  RefineOptions options = f.options;
  options.leave_one_out_steps = state.range(0) != 0;
  for (auto _ : state) {
    RefineResult result;
    RefineSummary summary;
    if (!Refine(f.used, f.seed, options, &result, &summary)) {
      state.SkipWithError(summary.message.c_str());
      return;
    }
    benchmark::DoNotOptimize(result.leave_one_out.data());
  }
}
BENCHMARK(BM_Refine500)
    ->ArgName("steps")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// The fold loop with each fold's refined answer its one-step estimate and
// no other estimator: the bookkeeping and the held-out view's scoring.
void BM_FoldLoopOneStepOnly500(benchmark::State& state) {
  const Fixture& f = SharedFixture();
  if (!f.ok) {
    state.SkipWithError("scene");
    return;
  }
  size_t next = 0;
  const FoldSolver solve = [&](const Dataset&,
                               const std::vector<ViewRecord>&) {
    const LeaveOneOutStep& step = f.refined.leave_one_out[next];
    next = (next + 1) % f.refined.leave_one_out.size();
    FoldEstimate e;
    e.method = "refined";
    e.ok = true;
    e.estimate = EstimateOf(step.robot_side, step.world_side);
    return std::vector<FoldEstimate>{e};
  };
  for (auto _ : state) {
    next = 0;
    const LeaveOneOutFigures figures =
        LeaveOneViewOut(f.dataset, f.records, f.held_out, solve);
    benchmark::DoNotOptimize(figures.folds.data());
  }
}
BENCHMARK(BM_FoldLoopOneStepOnly500)->Unit(benchmark::kMillisecond);

// The report's leave-one-out: every closed form on each fold, the
// refined folds from the one-step estimates (refits where marked).
void BM_RunLeaveOneOut500(benchmark::State& state) {
  const Fixture& f = SharedFixture();
  if (!f.ok) {
    state.SkipWithError("scene");
    return;
  }
  for (auto _ : state) {
    const LeaveOneOutResult result = RunLeaveOneOut(
        f.dataset, f.records, f.held_out, ClosedFormMethod::kDqTwoStep,
        &f.options, {}, &f.refined.leave_one_out);
    benchmark::DoNotOptimize(result.rows.data());
  }
}
BENCHMARK(BM_RunLeaveOneOut500)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace handeye

BENCHMARK_MAIN();
