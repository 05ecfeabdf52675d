// Times the refinement on simulated eye-in-hand scenes (the paper's arm,
// 9 x 6 chessboard, 0.3 px): X and Y only, with DH offsets, with
// intrinsics; with and without the covariance; 10 to 200 views. The default
// options (robot_noise auto) on exact joints test for a robot component and
// keep the pixel-only model (xy); xy_none skips the test; xy_noise has
// 0.02 deg of unannounced encoder noise, so auto estimates the joint
// component with the pixel one (the noise-model cost). xy_kannala_brandt
// is xy through a 190 deg Kannala-Brandt lens (core/sim/scene_camera.h), the
// wide-angle models' cost against the pinhole's.
//
//   build/bin/refine_benchmark
#include <cmath>
#include <string>

#include <benchmark/benchmark.h>

#include "core/kinematics.h"

#include "core/sim/scene_camera.h"
#include "core/sim/synthetic_scene.h"
#include "refine/refinement.h"

namespace handeye {
namespace {

struct Scene {
  Dataset dataset;
  SceneTruth truth;
};

Scene MakeScene(int views, double joint_noise = 0.0,
                CameraModelType model = CameraModelType::kPinhole) {
  SceneOptions options;
  options.views = views;
  options.pixel_noise = 0.3;
  options.joint_noise = joint_noise;
  options.seed = 11;
  Scene scene;
  std::string error;
  if (IsWideAngle(model)) {
    if (!SceneCameraForFov(model, 190.0, 1600, 1200, &options.camera,
                           &error)) {
      return scene;
    }
    options.min_distance = 0.25;
    options.max_distance = 0.6;
  }
  if (!SynthesizeScene(options, &scene.dataset, &scene.truth, &error)) {
    scene.dataset.samples.clear();
  }
  return scene;
}

// A start a few millimetres and tenths of a degree off, as the closed form
// gives on such data.
RefineInput Start(const SceneTruth& truth) {
  const Rigid3d nudge(Eigen::Quaterniond(Eigen::AngleAxisd(
                          0.004, Eigen::Vector3d(1, 2, 3).normalized())),
                      Eigen::Vector3d(0.002, -0.001, 0.0015));
  return {truth.robot_side * nudge, truth.world_side * nudge};
}

enum class Variant {
  kXy,
  kXyNone,
  kXyNoise,
  kXyDh,
  kXyIntrinsics,
  kXyKannalaBrandt
};

void BM_Refine(benchmark::State& state, Variant variant, bool covariance) {
  const Scene scene =
      MakeScene(static_cast<int>(state.range(0)),
                variant == Variant::kXyNoise ? 0.02 * M_PI / 180.0 : 0.0,
                variant == Variant::kXyKannalaBrandt
                    ? CameraModelType::kKannalaBrandt
                    : CameraModelType::kPinhole);
  if (scene.dataset.samples.empty()) {
    state.SkipWithError("no scene");
    return;
  }
  RefineOptions options;
  options.compute_covariance = covariance;
  options.refine_robot = variant == Variant::kXyDh;
  options.refine_intrinsics = variant == Variant::kXyIntrinsics;
  if (variant == Variant::kXyNone) options.robot_noise = RobotNoise::kNone;
  const RefineInput input = Start(scene.truth);
  RefineResult result;
  RefineSummary summary;
  for (auto _ : state) {
    if (!Refine(scene.dataset, input, options, &result, &summary)) {
      state.SkipWithError(summary.message.c_str());
      return;
    }
    benchmark::DoNotOptimize(result.robot_side);
  }
  state.counters["iterations"] = summary.iterations;
  state.counters["rms_px"] = summary.final_rms_px;
}

BENCHMARK_CAPTURE(BM_Refine, xy, Variant::kXy, false)
    ->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Refine, xy_kannala_brandt, Variant::kXyKannalaBrandt,
                  false)
    ->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Refine, xy_none, Variant::kXyNone, false)
    ->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Refine, xy_noise, Variant::kXyNoise, false)
    ->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Refine, xy_with_covariance, Variant::kXy, true)
    ->Arg(20)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Refine, xy_dh, Variant::kXyDh, false)
    ->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Refine, xy_intrinsics, Variant::kXyIntrinsics, false)
    ->Arg(20)->Unit(benchmark::kMillisecond);

// refine_robot on a six-joint arm (the paper's) against a seven-joint one
// (the Franka Panda), both with DH perturbed by 0.5 mm / 0.05 deg, 0.3 px,
// at 30 views (`robot_dh/paper/30` vs `robot_dh/panda/30`).
void BM_RefineRobot(benchmark::State& state, const std::string& robot) {
  SceneOptions scene_options;
  scene_options.views = static_cast<int>(state.range(0));
  scene_options.pixel_noise = 0.3;
  scene_options.dh_noise_length = 0.5e-3;
  scene_options.dh_noise_angle = 0.05 * M_PI / 180.0;
  scene_options.seed = 11;
  BuiltinRobot(robot, &scene_options.robot);
  Scene scene;
  std::string error;
  if (!SynthesizeScene(scene_options, &scene.dataset, &scene.truth, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  RefineOptions options;
  options.refine_robot = true;
  const RefineInput input = Start(scene.truth);
  RefineResult result;
  RefineSummary summary;
  for (auto _ : state) {
    if (!Refine(scene.dataset, input, options, &result, &summary)) {
      state.SkipWithError(summary.message.c_str());
      return;
    }
    benchmark::DoNotOptimize(result.robot_side);
  }
  state.counters["iterations"] = summary.iterations;
  state.counters["rms_px"] = summary.final_rms_px;
}

BENCHMARK_CAPTURE(BM_RefineRobot, paper, std::string("paper"))
    ->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RefineRobot, panda, std::string("panda"))
    ->Arg(30)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace handeye

BENCHMARK_MAIN();
