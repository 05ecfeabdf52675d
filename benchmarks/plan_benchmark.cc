// Times planning (tools/calib/plan.h) on simulated scenes (the paper's arm,
// 9 x 6 chessboard, 0.3 px): 6 views collected, 60 candidate joint
// configurations, K = 5 views to pick (prediction of every candidate's
// corners, its information, the greedy choice and the exchanges), both
// setups; and the report's three suggestions sampled near the views.
//
//   build/bin/plan_benchmark
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/sim/synthetic_scene.h"
#include "tools/calib/plan.h"

namespace handeye {
namespace {

struct Fixture {
  PlanProblem problem;
  std::vector<Sample> candidates;
  bool ok = false;
};

Fixture MakeFixture(Setup setup) {
  Fixture f;
  SceneOptions options;
  options.setup = setup;
  options.pixel_noise = 0.3;
  options.views = 6;
  options.seed = 3;
  Dataset base, pool;
  SceneTruth truth;
  std::string error;
  if (!SynthesizeScene(options, &base, &truth, &error)) return f;
  options.views = 60;
  options.seed = 4;
  if (!SynthesizeScene(options, &pool, nullptr, &error)) return f;
  if (!MakePlanProblem(base, truth.robot_side, truth.world_side, 0.3,
                       &f.problem, &error)) {
    return f;
  }
  for (const Sample& s : pool.samples) {
    Sample c;
    c.id = "c" + s.id;
    c.joints = s.joints;
    f.candidates.push_back(c);
  }
  f.ok = true;
  return f;
}

void BM_Plan60Candidates5Views(benchmark::State& state) {
  const Fixture f = MakeFixture(state.range(0) == 0 ? Setup::kEyeInHand
                                                    : Setup::kEyeToHand);
  if (!f.ok) {
    state.SkipWithError("scene");
    return;
  }
  PlanOptions options;
  options.count = 5;
  for (auto _ : state) {
    PlanResult plan;
    std::string error;
    if (!PlanNextViews(f.problem, f.candidates, options, &plan, &error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::DoNotOptimize(plan.selected.data());
  }
}
BENCHMARK(BM_Plan60Candidates5Views)
    ->ArgName("eye_to_hand")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

void BM_SuggestNextViews(benchmark::State& state) {
  const Fixture f = MakeFixture(Setup::kEyeInHand);
  if (!f.ok) {
    state.SkipWithError("scene");
    return;
  }
  PlanOptions options;
  options.count = 3;
  for (auto _ : state) {
    PlanResult plan;
    std::string error;
    if (!SuggestNextViews(f.problem, options, 1, &plan, &error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::DoNotOptimize(plan.selected.data());
  }
}
BENCHMARK(BM_SuggestNextViews)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace handeye

BENCHMARK_MAIN();
