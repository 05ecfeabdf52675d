#include "tools/bench/bench_speed.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>

#include <opencv2/core.hpp>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "core/sim/synthetic_axyb.h"
#include "core/sim/synthetic_scene.h"
#include "core/statistics.h"
#include "io/vision/detect.h"
#include "io/vision/render.h"
#include "refine/refinement.h"
#include "tools/bench/bench_opencv.h"
#include "tools/calib/diagnose.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/progress.h"

namespace handeye {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Runs `run` (which returns its own duration in microseconds, or a negative
// number on failure) up to options.repeats times within the time budget.
bool Measure(const SpeedOptions& options, const std::string& name,
             const std::string& size_key, int size,
             const std::function<double()>& run, std::vector<SpeedRow>* rows,
             ProgressLine* line, std::string* error) {
  std::vector<double> us;
  double total = 0.0;
  for (int k = 0; k < options.repeats; ++k) {
    const double t = run();
    if (!(t >= 0.0)) {
      *error = name + " (" + size_key + " = " + std::to_string(size) +
               "): failed";
      return false;
    }
    us.push_back(t);
    total += t * 1e-6;
    if (k == 0 && total > options.max_seconds) break;
    if (k >= 2 && total > options.max_seconds) break;
  }
  SpeedRow row;
  row.name = name;
  row.size_key = size_key;
  row.size = size;
  row.repeats = static_cast<int>(us.size());
  row.median_us = Median(us);
  row.min_us = *std::min_element(us.begin(), us.end());
  row.max_us = *std::max_element(us.begin(), us.end());
  row.speedup_vs_opencv_shah = kNaN;
  rows->push_back(row);
  line->Update(static_cast<int>(rows->size()));
  return true;
}

template <typename F>
double Microseconds(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  const bool ok = f();
  const double us = std::chrono::duration<double, std::micro>(
                        std::chrono::steady_clock::now() - start)
                        .count();
  return ok ? us : -1.0;
}

bool SolverSpeed(const SpeedOptions& options, std::vector<SpeedRow>* rows,
                 ProgressLine* line, std::string* error) {
  for (int n : options.sizes) {
    AxybProblemOptions problem_options;
    problem_options.poses = n;
    problem_options.rotation_noise = 0.1 * M_PI / 180.0;
    problem_options.translation_noise = 0.0005;
    problem_options.seed = options.seed;
    const AxybProblem problem = MakeAxybProblem(problem_options);
    const size_t first = rows->size();
    for (ClosedFormMethod method : AllClosedFormMethods()) {
      ClosedFormOptions cf;
      cf.method = method;
      Rigid3d x, y;
      ClosedFormSummary summary;
      if (!Measure(options,
                   std::string("closed_form/") + ClosedFormMethodName(method),
                   "n", n,
                   [&]() {
                     return Microseconds([&]() {
                       return SolveAxyb(problem.a, problem.b, cf, &x, &y,
                                        &summary);
                     });
                   },
                   rows, line, error)) {
        return false;
      }
    }
    const OpenCvAxybInput input = ToOpenCv(problem.a, problem.b);
    double shah = kNaN;
    for (OpenCvMethod method : AllOpenCvMethods()) {
      Rigid3d x, y;
      std::string message;
      if (!Measure(options, std::string("opencv/") + OpenCvMethodName(method),
                   "n", n,
                   [&]() {
                     return Microseconds([&]() {
                       return SolveAxybOpenCv(input, method, &x, &y, &message);
                     });
                   },
                   rows, line, error)) {
        return false;
      }
      if (method == OpenCvMethod::kShah) shah = rows->back().median_us;
    }
    for (size_t i = first; i < rows->size(); ++i) {
      (*rows)[i].speedup_vs_opencv_shah = shah / (*rows)[i].median_us;
    }
  }
  return true;
}

// A simulated eye-in-hand scene (0.3 px; `joint_noise` rad of unannounced
// encoder noise) and the dq_two_step start on it.
bool SceneAndStart(int views, uint64_t seed, Dataset* dataset,
                   RefineInput* start, std::string* error,
                   double joint_noise = 0.0) {
  SceneOptions scene;
  scene.views = views;
  scene.pixel_noise = 0.3;
  scene.joint_noise = joint_noise;
  scene.seed = seed;
  if (!SynthesizeScene(scene, dataset, nullptr, error)) return false;
  std::vector<ViewRecord> records;
  ComputeViewPoses(*dataset, &records);
  const std::vector<ClosedFormRun> runs =
      RunClosedForms(dataset->setup, records, ClosedFormMethod::kDqTwoStep);
  if (!runs.front().ok) {
    *error = "closed form on the speed scene: " + runs.front().summary.message;
    return false;
  }
  *dataset = UsedSamples(*dataset, records);
  *start = {runs.front().robot_side, runs.front().world_side};
  return true;
}

// The refinement rows of one view count, the covariance row after them.
struct RefineVariant {
  const char* name;
  bool robot, intrinsics, noise;
};
constexpr RefineVariant kRefineVariants[] = {
    {"refine/xy", false, false, false},
    {"refine/xy_noise", false, false, true},
    {"refine/xy_dh", true, false, false},
    {"refine/xy_intrinsics", false, true, false}};
constexpr int kRefineRows = std::size(kRefineVariants) + 1;

bool RefineSpeed(const SpeedOptions& options, std::vector<SpeedRow>* rows,
                 ProgressLine* line, std::string* error) {
  for (int views : options.refine_views) {
    Dataset dataset, noisy;
    RefineInput start, noisy_start;
    // refine/xy_noise: 0.02 deg of unannounced encoder noise, so that the
    // default (robot_noise auto) estimates the joint component too.
    if (!SceneAndStart(views, options.seed, &dataset, &start, error) ||
        !SceneAndStart(views, options.seed, &noisy, &noisy_start, error,
                       0.02 * kDegToRad)) {
      return false;
    }
    auto refine = [&](bool robot, bool intrinsics, bool covariance,
                      bool noise = false) {
      RefineOptions o;
      o.refine_robot = robot;
      o.refine_intrinsics = intrinsics;
      o.compute_covariance = covariance;
      return Microseconds([&]() {
        RefineResult result;
        RefineSummary summary;
        return noise ? Refine(noisy, noisy_start, o, &result, &summary)
                     : Refine(dataset, start, o, &result, &summary);
      });
    };
    for (const RefineVariant& v : kRefineVariants) {
      if (!Measure(options, v.name, "views", views,
                   [&]() {
                     return refine(v.robot, v.intrinsics, false, v.noise);
                   },
                   rows, line, error)) {
        return false;
      }
    }
    // The covariance's share: X/Y with it minus X/Y without, paired.
    if (!Measure(options, "covariance", "views", views,
                 [&]() {
                   const double with = refine(false, false, true);
                   const double without = refine(false, false, false);
                   if (with < 0.0 || without < 0.0) return -1.0;
                   return std::max(0.0, with - without);
                 },
                 rows, line, error)) {
      return false;
    }
  }
  return true;
}

bool DetectionSpeed(const SpeedOptions& options, std::vector<SpeedRow>* rows,
                    ProgressLine* line, std::string* error) {
  const CameraModel camera = DefaultSceneCamera(false);
  const TargetSpec target = DefaultSceneTarget();
  // The board centre 0.6 m straight ahead, tilted 25 deg, rolled 10 deg.
  const Eigen::Vector3d centre(0.5 * (target.cols - 1) * target.square,
                               0.5 * (target.rows - 1) * target.square, 0.0);
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0.0, 0.0, 0.17)) *
                            ExpSO3(Eigen::Vector3d(0.44, 0.0, 0.0));
  const Rigid3d camera_from_target = Rigid3d::FromRotationTranslation(
      r, Eigen::Vector3d(0.0, 0.0, 0.6) - r * centre);
  RenderOptions render;
  render.blur_sigma_px = 0.7;
  render.noise_sigma = 2.0;
  render.light_gradient = 0.2;
  render.vignette = 0.2;
  render.seed = options.seed;
  cv::Mat image;
  if (!RenderTarget(camera, target, camera_from_target, render, &image,
                    error)) {
    return false;
  }
  const DetectOptions detect;
  std::vector<CornerObservation> corners;
  std::string message;
  if (!DetectTarget(image, target, detect, &corners, &message)) {
    *error = "detection benchmark: the rendered board was not found: " +
             message;
    return false;
  }
  return Measure(options, "detect/image", "", 0,
                 [&]() {
                   return Microseconds([&]() {
                     return DetectTarget(image, target, detect, &corners,
                                         &message);
                   });
                 },
                 rows, line, error);
}

// simulate + PnP + every closed form + refinement + covariance.
bool PipelineSpeed(const SpeedOptions& options, std::vector<SpeedRow>* rows,
                   ProgressLine* line, std::string* error) {
  return Measure(
      options, "calibrate/total", "views", options.pipeline_views,
      [&]() {
        return Microseconds([&]() {
          SceneOptions scene;
          scene.views = options.pipeline_views;
          scene.seed = options.seed;
          Dataset dataset;
          std::string message;
          if (!SynthesizeScene(scene, &dataset, nullptr, &message)) {
            return false;
          }
          std::vector<ViewRecord> records;
          ComputeViewPoses(dataset, &records);
          UnifyTargetLabels(&dataset, &records);
          const std::vector<ClosedFormRun> runs = RunClosedForms(
              dataset.setup, records, ClosedFormMethod::kDqTwoStep);
          if (!runs.front().ok) return false;
          RefineResult result;
          RefineSummary summary;
          return Refine(UsedSamples(dataset, records),
                        {runs.front().robot_side, runs.front().world_side},
                        RefineOptions(), &result, &summary) &&
                 result.covariance.ok();
        });
      },
      rows, line, error);
}

// PnP on every view, then the closed form under every interpretation of
// the conventions (tools/calib/diagnose.h), on one simulated scene.
bool DiagnoseSpeed(const SpeedOptions& options, std::vector<SpeedRow>* rows,
                   ProgressLine* line, std::string* error) {
  SceneOptions scene;
  scene.views = options.diagnose_views;
  scene.use_joints = false;
  scene.seed = options.seed;
  Dataset dataset;
  if (!SynthesizeScene(scene, &dataset, nullptr, error)) return false;
  return Measure(
      options, "diagnose/total", "views", options.diagnose_views,
      [&]() {
        return Microseconds([&]() {
          std::vector<ViewRecord> records;
          ComputeViewPoses(dataset, &records);
          const DatasetDiagnosis d =
              DiagnoseViews(DiagnoseOptions(), dataset, records);
          return !d.file.diagnosis.ranked.empty();
        });
      },
      rows, line, error);
}

}  // namespace

bool SpeedOptions::IsValid(std::string* error) const {
  if (repeats < 1) {
    *error = "repeats must be at least 1";
    return false;
  }
  for (int n : sizes) {
    if (n < 3) {
      *error = "sizes must be at least 3";
      return false;
    }
  }
  for (int v : refine_views) {
    if (v < 3) {
      *error = "refinement view counts must be at least 3";
      return false;
    }
  }
  if (pipeline_views < 3 || diagnose_views < 3 || !(max_seconds > 0.0)) {
    *error = "pipeline and diagnose views must be at least 3 and "
             "max_seconds positive";
    return false;
  }
  return true;
}

bool RunSpeed(const SpeedOptions& options, std::vector<SpeedRow>* rows,
              std::string* error) {
  if (!options.IsValid(error)) return false;
  rows->clear();
  const int cases =
      static_cast<int>(options.sizes.size() * (AllClosedFormMethods().size() +
                                               AllOpenCvMethods().size()) +
                       options.refine_views.size() * kRefineRows) +
      (options.detection ? 1 : 0) + (options.pipeline ? 2 : 0);
  ProgressLine line("speed", "cases", cases, options.progress.enabled,
                    options.progress.after_seconds, options.progress.out);
  if (!SolverSpeed(options, rows, &line, error)) return false;
  if (!RefineSpeed(options, rows, &line, error)) return false;
  if (options.detection && !DetectionSpeed(options, rows, &line, error)) {
    return false;
  }
  if (options.pipeline && (!PipelineSpeed(options, rows, &line, error) ||
                           !DiagnoseSpeed(options, rows, &line, error))) {
    return false;
  }
  return true;
}

}  // namespace handeye
