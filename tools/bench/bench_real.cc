#include "tools/bench/bench_real.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <system_error>

#include "core/axyb_mapping.h"
#include "core/closed_form.h"
#include "io/formats/dataset_io.h"
#include "io/import/importers.h"
#include "refine/refinement.h"
#include "tools/bench/bench_opencv.h"
#include "tools/bench/bench_trial.h"
#include "tools/calib/leave_one_out.h"
#include "tools/calib/noise_model_loo.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/progress.h"

namespace handeye {

namespace {

namespace fs = std::filesystem;

struct Found {
  std::string kind;
  std::string path;
};

std::vector<Found> FindDatasets(const std::string& dir, std::string* error) {
  std::vector<Found> found;
  std::error_code ec;
  fs::recursive_directory_iterator it(dir, ec), end;
  if (ec) {
    *error = dir + ": cannot list: " + ec.message();
    return found;
  }
  std::vector<std::string> visp_dirs;
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    if (it.depth() > 3) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file()) continue;
    const std::string name = it->path().filename().string();
    const std::string parent = it->path().parent_path().string();
    if (name == "dataset.yaml") {
      found.push_back({"dataset", it->path().string()});
    } else if (name == "cal_data.yaml") {
      found.push_back({"industrial_calibration", it->path().string()});
    } else if ((name.find("pose_rPe_") != std::string::npos ||
                name.find("pose_fPe_") != std::string::npos) &&
               std::find(visp_dirs.begin(), visp_dirs.end(), parent) ==
                   visp_dirs.end()) {
      visp_dirs.push_back(parent);
      found.push_back({"visp", parent});
    }
  }
  std::sort(found.begin(), found.end(),
            [](const Found& a, const Found& b) { return a.path < b.path; });
  return found;
}

// The estimators of tools/bench/bench_trial.h but refined_dh (no ground truth
// to compare the robot model with).
constexpr int kNumClosedForms = kBenchNumClosedForms;
constexpr int kNumOpenCv = kBenchNumOpenCv;
constexpr int kRefined = kBenchRefined;
constexpr int kNumEstimators = kBenchRefined + 1;

struct Estimate {
  Rigid3d robot_side;
  Rigid3d world_side;
};

// OpenCV's solvers (AllOpenCvMethods order) on the views `records` marks
// used; cv_camera_from_target holds OpenCV's PnP per sample (empty where it
// failed: then no OpenCV answer at all).
std::vector<std::optional<Estimate>> SolveOpenCv(
    Setup setup, const std::vector<ViewRecord>& records,
    const std::vector<std::optional<Rigid3d>>& cv_camera_from_target) {
  std::vector<std::optional<Estimate>> out(kNumOpenCv);
  std::vector<Rigid3d> a, b;
  for (size_t i = 0; i < records.size(); ++i) {
    if (!records[i].used) continue;
    if (!cv_camera_from_target[i].has_value()) return out;
    a.push_back(AxybA(setup, records[i].base_from_flange));
    b.push_back(AxybB(*cv_camera_from_target[i]));
  }
  const OpenCvAxybInput input = ToOpenCv(a, b);
  for (int k = 0; k < kNumOpenCv; ++k) {
    Rigid3d x, y;
    std::string error;
    if (!SolveAxybOpenCv(input, AllOpenCvMethods()[k], &x, &y, &error)) {
      continue;
    }
    Estimate e;
    AxybToNamed(setup, x, y, &e.robot_side, &e.world_side);
    out[k] = e;
  }
  return out;
}

// The refinement's options here and in the folds (RunLeaveOneOut keeps the
// loss and turns the covariance off too).
RefineOptions BenchRefineOptions() {
  RefineOptions options;
  options.compute_covariance = false;
  options.leave_one_out_steps = true;
  return options;
}

// Every estimator on all used views (`used`: those samples); the refined
// result (with its one-step leave-one-out estimates) in *refined when it
// answered.
std::vector<std::optional<Estimate>> SolveAll(
    Setup setup, const Dataset& used, const std::vector<ViewRecord>& records,
    const std::vector<std::optional<Rigid3d>>& cv_camera_from_target,
    std::optional<RefineResult>* refined) {
  std::vector<std::optional<Estimate>> out(kNumEstimators);
  const std::vector<ClosedFormRun> runs =
      RunClosedForms(setup, records, ClosedFormMethod::kDqTwoStep);
  const std::vector<ClosedFormMethod> methods = AllClosedFormMethods();
  for (const ClosedFormRun& run : runs) {
    if (!run.ok) continue;
    const int index = static_cast<int>(
        std::find(methods.begin(), methods.end(), run.method) - methods.begin());
    out[index] = Estimate{run.robot_side, run.world_side};
  }
  const auto cv = SolveOpenCv(setup, records, cv_camera_from_target);
  std::copy(cv.begin(), cv.end(), out.begin() + kNumClosedForms);
  if (out[0].has_value()) {
    RefineResult result;
    RefineSummary summary;
    if (Refine(used, {out[0]->robot_side, out[0]->world_side},
               BenchRefineOptions(), &result, &summary)) {
      out[kRefined] = Estimate{result.robot_side, result.world_side};
      *refined = std::move(result);
    }
  }
  return out;
}

// The method name of estimator `e` in RunLeaveOneOut's figures.
std::string FoldMethodName(int e) {
  return e < kNumClosedForms
             ? ClosedFormMethodName(AllClosedFormMethods()[e])
             : BenchEstimatorName(e);
}

// The noise models side by side (tools/calib/noise_model_loo.h).
void AddNoiseModelRows(const Dataset& dataset,
                       const std::vector<ViewRecord>& records,
                       const std::vector<std::string>& held_out,
                       const std::string& label, size_t views,
                       std::vector<RealRow>* rows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RefineOptions base;
  base.leave_one_out_steps = false;
  for (const NoiseModelLoo& m :
       CompareNoiseModels(dataset, records, held_out, base)) {
    RealRow row;
    row.dataset = label;
    row.name = "noise_model/" + m.model;
    row.setup = SetupName(dataset.setup);
    row.views = static_cast<int>(views);
    row.folds = m.folds;
    row.loo_rms_px = m.loo_rms_px >= 0.0 ? m.loo_rms_px : nan;
    row.fit_rms_px = m.fit_rms_px >= 0.0 ? m.fit_rms_px : nan;
    row.std_over_jackknife =
        m.std_over_jackknife > 0.0 ? m.std_over_jackknife : nan;
    row.min_std_over_jackknife =
        m.min_std_over_jackknife > 0.0 ? m.min_std_over_jackknife : nan;
    row.chosen = m.chosen;
    rows->push_back(row);
  }
}

void RunOne(const Found& found, const std::string& label,
            std::vector<RealRow>* rows, std::vector<std::string>* notes) {
  Dataset dataset;
  std::vector<std::string> import_notes;
  std::string error;
  const bool imported = found.kind == "dataset";
  if (imported ? !ReadDataset(found.path, &dataset, &import_notes, &error)
               : !ImportDataset(found.kind, found.path, &dataset,
                                &import_notes, &error)) {
    notes->push_back(label + ": skipped: import failed: " + error);
    return;
  }
  std::vector<ViewRecord> records;
  if (!DetectCorners(imported ? found.path : "", &dataset, &records, false,
                     &error)) {
    notes->push_back(label + ": skipped: " + error);
    return;
  }
  ComputeViewPoses(dataset, &records);
  UnifyTargetLabels(&dataset, &records);
  std::vector<size_t> used;
  for (size_t i = 0; i < records.size(); ++i) {
    if (records[i].used && !dataset.samples[i].corners.empty()) {
      used.push_back(i);
    }
  }
  if (used.size() < 4) {
    std::string reason = records.empty() ? "no samples" : records[0].reason;
    for (const ViewRecord& r : records) {
      if (!r.reason.empty()) reason = r.reason;
    }
    notes->push_back(label + ": skipped: " + std::to_string(used.size()) +
                     " usable views with corners (" + reason + ")");
    return;
  }
  std::vector<std::optional<Rigid3d>> cv_pose(dataset.samples.size());
  for (size_t i : used) {
    Rigid3d pose;
    if (OpenCvCameraFromTarget(*dataset.camera, *dataset.target,
                               dataset.samples[i].corners, &pose)) {
      cv_pose[i] = pose;
    }
  }
  const Dataset all = UsedSamples(dataset, records);
  std::optional<RefineResult> refined;
  const auto fit = SolveAll(dataset.setup, all, records, cv_pose, &refined);
  // Leave-one-view-out (tools/calib/leave_one_out.h, the report's): the
  // closed forms and OpenCV solved on every fold, the refinement's folds
  // from the full fit's one-step estimates where they hold.
  std::vector<std::string> held_out;
  for (size_t k : used) held_out.push_back(dataset.samples[k].id);
  const FoldSolver opencv = [&](const Dataset&,
                                const std::vector<ViewRecord>& fold) {
    const auto estimates = SolveOpenCv(dataset.setup, fold, cv_pose);
    std::vector<FoldEstimate> out;
    for (int k = 0; k < kNumOpenCv; ++k) {
      FoldEstimate f;
      f.method = FoldMethodName(kNumClosedForms + k);
      f.ok = estimates[k].has_value();
      if (f.ok) {
        f.estimate =
            EstimateOf(estimates[k]->robot_side, estimates[k]->world_side);
      }
      out.push_back(f);
    }
    return out;
  };
  const RefineOptions refine_options = BenchRefineOptions();
  const LeaveOneOutResult loo = RunLeaveOneOut(
      dataset, records, held_out, ClosedFormMethod::kDqTwoStep,
      &refine_options, {}, refined ? &refined->leave_one_out : nullptr,
      &opencv);
  for (int e = 0; e < kNumEstimators; ++e) {
    RealRow row;
    row.dataset = label;
    row.name = BenchEstimatorName(e);
    row.setup = SetupName(dataset.setup);
    row.views = static_cast<int>(used.size());
    const std::string method = FoldMethodName(e);
    const auto answered = loo.answered_folds.find(method);
    row.folds = answered != loo.answered_folds.end() ? answered->second : 0;
    const auto pooled = loo.pooled_rms_px.find(method);
    row.loo_rms_px = pooled != loo.pooled_rms_px.end()
                         ? pooled->second
                         : std::numeric_limits<double>::quiet_NaN();
    row.fit_rms_px = fit[e].has_value()
                         ? ChainReprojectionRms(all, fit[e]->robot_side,
                                                fit[e]->world_side, nullptr)
                         : std::numeric_limits<double>::quiet_NaN();
    row.std_over_jackknife = row.min_std_over_jackknife =
        std::numeric_limits<double>::quiet_NaN();
    rows->push_back(row);
  }
  AddNoiseModelRows(dataset, records, held_out, label, used.size(), rows);
  notes->push_back(label + ": " + found.kind + ", " +
                   std::to_string(used.size()) + " of " +
                   std::to_string(dataset.samples.size()) +
                   " views usable, camera and target as imported");
}

}  // namespace

bool RunRealData(const std::string& dir, const BenchProgress& progress,
                 std::vector<RealRow>* rows, std::vector<std::string>* notes,
                 std::string* error) {
  rows->clear();
  const std::vector<Found> found = FindDatasets(dir, error);
  if (!error->empty()) return false;
  if (found.empty()) {
    notes->push_back(dir + ": no visp or industrial_calibration dataset found");
  }
  ProgressLine line("real data", "datasets",
                    static_cast<int>(found.size()), progress.enabled,
                    progress.after_seconds, progress.out);
  int done = 0;
  for (const Found& f : found) {
    std::string label =
        fs::path(f.path).lexically_relative(fs::path(dir)).string();
    if (f.kind == "industrial_calibration" || f.kind == "dataset") {
      label = fs::path(label).parent_path().string();
    }
    RunOne(f, label, rows, notes);
    line.Update(++done);
  }
  return true;
}

}  // namespace handeye
