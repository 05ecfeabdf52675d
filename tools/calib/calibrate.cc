#include "tools/calib/calibrate.h"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <optional>
#include <utility>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "io/formats/dataset_io.h"
#include "io/formats/sha256.h"
#include "io/report/report_html.h"
#include "tools/calib/calibrate_conventions.h"
#include "tools/calib/calibrate_held.h"
#include "tools/calib/calibrate_noise.h"
#include "tools/calib/calibrate_outputs.h"
#include "tools/calib/calibrate_rig.h"
#include "tools/calib/intrinsics_plan.h"
#include "tools/calib/leave_one_out.h"
#include "tools/calib/plausibility.h"

namespace handeye {
namespace {

// The console text, printf-style; split into lines at the end.
class Console {
 public:
  void Printf(const char* format, ...) __attribute__((format(printf, 2, 3))) {
    va_list args;
    va_start(args, format);
    va_list copy;
    va_copy(copy, args);
    const int n = std::vsnprintf(nullptr, 0, format, copy);
    va_end(copy);
    if (n > 0) {
      std::string chunk(static_cast<size_t>(n) + 1, '\0');
      std::vsnprintf(chunk.data(), chunk.size(), format, args);
      chunk.resize(static_cast<size_t>(n));
      text_ += chunk;
    }
    va_end(args);
  }
  std::vector<std::string> Lines() const {
    std::vector<std::string> lines;
    size_t start = 0;
    while (start < text_.size()) {
      size_t end = text_.find('\n', start);
      if (end == std::string::npos) end = text_.size();
      lines.push_back(text_.substr(start, end - start));
      start = end + 1;
    }
    return lines;
  }

 private:
  std::string text_;
};

CalibrateStatus FromClosedForm(ClosedFormStatus status) {
  return status == ClosedFormStatus::kInconsistent
             ? CalibrateStatus::kBadInput
             : CalibrateStatus::kUndetermined;
}

CalibrateStatus FromRefine(RefineStatus status) {
  return status == RefineStatus::kInvalidInput ? CalibrateStatus::kBadInput
         : status == RefineStatus::kDegenerate ? CalibrateStatus::kUndetermined
                                               : CalibrateStatus::kFailed;
}

// The refinement's part of the result and of the console.
void AddRefinement(const Dataset& dataset,
                   const std::vector<ViewRecord>& records,
                   const RefineResult& refined, const RefineSummary& summary,
                   bool chosen_by_flag, CalibrationResult* result,
                   Console* console) {
  RefinedSolution solution;
  solution.robot_side = refined.robot_side;
  solution.world_side = refined.world_side;
  solution.robot = refined.robot;
  solution.camera = refined.camera;
  result->refined = solution;
  if (refined.covariance.ok()) {
    result->uncertainty = ToUncertainty(summary, refined.covariance);
  }
  result->residuals.rms_px = summary.final_rms_px;
  result->residuals.median_px = summary.median_px;
  result->residuals.p95_px = summary.p95_px;
  for (const auto& s : summary.samples) {
    ResultSampleResidual row;
    row.id = s.sample_id;
    row.rms_px = s.rms_px;
    row.corners = s.corners;
    row.pose = s.pose;
    row.rot_deg = s.rot_deg;
    row.trans_mm = s.trans_mm;
    row.status = s.used ? "used" : "rejected";
    row.reason = s.reason;
    result->residuals.samples.push_back(row);
  }
  const RobotModel* robot = refined.robot.has_value() ? &*refined.robot
                            : dataset.robot.has_value() ? &*dataset.robot
                                                        : nullptr;
  result->noise = ToNoiseModelInfo(summary, chosen_by_flag, dataset, robot);
  // Views set aside before the solvers are listed with their reasons too.
  for (const ViewRecord& r : records) {
    if (!r.used) {
      result->residuals.samples.push_back(
          {r.id, 0.0, r.corners, "set_aside", r.reason});
    }
  }
  result->solver =
      SolverInfo{summary.iterations, summary.termination, summary.seconds};

  console->Printf("%s", NoiseModelText(summary).c_str());
  console->Printf("  %zu corners and %zu views rejected\n",
                  summary.rejected_corners.size(),
                  summary.rejected_views.size());
  for (const auto& v : summary.rejected_views) {
    console->Printf("  rejected view \"%s\": %s\n", v.sample_id.c_str(),
                    v.reason.c_str());
  }
  for (const auto& f : summary.fixed) {
    console->Printf("  held fixed %s: %s\n", f.name.c_str(), f.reason.c_str());
  }
  if (!refined.covariance.ok()) {
    console->Printf("  covariance: %s\n", refined.covariance.message.c_str());
  }
}

// Observations: detection, intrinsics, poses, relabelling; prints the
// header. False with out->status and *error.
bool PrepareViews(const CalibrateOptions& options, CalibrateOutput* out,
                  Console* console, std::string* error) {
  Dataset& dataset = out->dataset;
  std::vector<ViewRecord>& records = out->records;
  int relabelled = 0;
  bool undetermined = false;
  if (!PrepareCameraViews(options.dataset_path,
                          options.show_detection_progress,
                          options.keep_images, &dataset, &records,
                          &out->intrinsics, &relabelled, &undetermined,
                          error)) {
    out->status = undetermined ? CalibrateStatus::kUndetermined
                               : CalibrateStatus::kBadInput;
    return false;
  }
  int used = 0;
  for (const ViewRecord& r : records) used += r.used ? 1 : 0;
  const std::string& source = options.dataset_path.empty()
                                  ? options.source_description
                                  : options.dataset_path;
  console->Printf("handeye calibrate: %s\n  %s, %d of %zu views used\n",
                  source.c_str(), SetupName(dataset.setup), used,
                  dataset.samples.size());
  if (out->intrinsics.performed) {
    console->Printf("  intrinsics calibrated from the views: %.3f px RMS\n",
                    out->intrinsics.rms_px);
  }
  for (const ViewRecord& r : records) {
    if (!r.used) {
      console->Printf("  set aside \"%s\": %s\n", r.id.c_str(),
                      r.reason.c_str());
    }
  }
  if (relabelled > 0) {
    console->Printf("  %d views saw the symmetric board turned (relabelled "
                    "to the first view's corner order):", relabelled);
    for (const ViewRecord& r : records) {
      if (r.relabel_quarter_turns != 0) {
        console->Printf(" \"%s\" (%d deg)", r.id.c_str(),
                        90 * r.relabel_quarter_turns);
      }
    }
    console->Printf("\n");
  }
  return true;
}

// The report's inputs from what the pipeline computed.
ReportInputs MakeReportInputs(const CalibrateOptions& options,
                              const CalibrateOutput& out) {
  const Dataset& dataset = out.dataset;
  ReportInputs inputs;
  inputs.dataset_description =
      options.dataset_path.empty()
          ? options.source_description
          : options.dataset_path + " (" +
                std::to_string(dataset.samples.size()) + " views)";
  if (dataset.time_offset.has_value()) {
    inputs.dataset_description +=
        "; streams paired at camera time + " +
        TimeOffsetText(*dataset.time_offset);
  }
  inputs.dataset = &dataset;
  inputs.records = &out.records;
  inputs.runs = &out.runs;
  if (out.refined) {
    inputs.refined = &out.refine_result;
    inputs.summary = &out.refine_summary;
  }
  inputs.refine_options = &options.refine_options;
  inputs.leave_one_out = options.leave_one_out;
  inputs.leave_one_out_progress = options.leave_one_out_progress;
  inputs.qa = options.qa;
  if (dataset.camera.has_value()) inputs.camera.camera = *dataset.camera;
  if (out.intrinsics.performed) {
    inputs.camera.source = "calibrated";
    inputs.camera.calibration_rms_px = out.intrinsics.rms_px;
    inputs.camera.intrinsics = out.intrinsics.parameters;
  }
  if (out.refined && out.refine_result.camera.has_value()) {
    inputs.camera.source = "refined";
    inputs.camera.camera = *out.refine_result.camera;
  }
  return inputs;
}

// The closed forms' table: each method's status, residual and (with a
// ground truth) its errors.
void PrintClosedFormTable(const Dataset& used_dataset,
                          const std::optional<GroundTruth>& truth,
                          const std::vector<ClosedFormRun>& runs,
                          bool pose_only, Console* console) {
  const char* robot_name = RobotSideName(used_dataset.setup);
  const char* world_name = WorldSideName(used_dataset.setup);
  console->Printf("\n  %-14s %-6s %9s", "method", "status",
                  pose_only ? "pose residual RMS" : "reproj px");
  if (truth) {
    console->Printf("   %-23s   %-23s",
                    (std::string(robot_name) + " error").c_str(),
                    (std::string(world_name) + " error").c_str());
  }
  console->Printf("\n");
  for (const ClosedFormRun& run : runs) {
    console->Printf("  %-14s %-6s", ClosedFormMethodName(run.method),
                    ClosedFormStatusName(run.summary.status));
    if (!run.ok) {
      console->Printf(" %9s\n", "-");
      continue;
    }
    const double run_px = ChainReprojectionRms(used_dataset, run.robot_side,
                                               run.world_side, nullptr);
    console->Printf(" %9s", ResidualText(used_dataset,
                                         EstimateOf(run.robot_side,
                                                    run.world_side),
                                         run_px).c_str());
    if (truth) {
      console->Printf("   %s   %s",
                      FormatError(run.robot_side, truth->robot_side).c_str(),
                      FormatError(run.world_side, truth->world_side).c_str());
    }
    console->Printf("\n");
  }
}

// The closing summary: the closed form's and the refinement's residual,
// the two unknowns with their std, the robot's error and the camera-model
// check.
void PrintSummary(const Dataset& used_dataset, const ClosedFormRun& chosen,
                  double closed_rms, const CalibrateOutput& out_ref,
                  const DistortionCheck& distortion, bool pose_only,
                  Console* console) {
  const CalibrateOutput* out = &out_ref;
  const CalibrationResult& result = out->result;
  const char* robot_name = RobotSideName(used_dataset.setup);
  const char* world_name = WorldSideName(used_dataset.setup);
  console->Printf("\n  summary\n  %s: closed form (%s) %s%s",
                  pose_only ? "pose residual RMS" : "reprojection RMS",
                  ClosedFormMethodName(chosen.method),
                  ResidualText(used_dataset,
                               EstimateOf(chosen.robot_side, chosen.world_side),
                               closed_rms).c_str(),
                  pose_only ? "" : " px");
  if (out->refined) {
    console->Printf(", refined %s%s",
                    ResidualText(used_dataset, EstimateOf(out->refine_result),
                                 out->refine_summary.final_rms_px,
                                 out->refine_summary.rejected_views).c_str(),
                    pose_only ? "" : " px");
  }
  console->Printf(
      "\n  %s: %s\n  %s: %s\n", robot_name,
      FormatWithStd(result, robot_name, result.RobotSide()).c_str(),
      world_name,
      FormatWithStd(result, world_name, result.WorldSide()).c_str());
  const std::string robot_sentence = RobotErrorSentence(result);
  if (!robot_sentence.empty()) {
    console->Printf("  %c%s.\n", std::toupper(robot_sentence[0]),
                    robot_sentence.c_str() + 1);
  }
  if (distortion.performed && !distortion.suspect) {
    console->Printf("  Camera-model check: %s.\n", distortion.text.c_str());
  }
}

// The refinement of the closed form's answer (the intrinsics' plan, the
// weak-distortion refit, the console's row), into out->refine_* and the
// result; without --refine the views' rows. *effective: the options it ran
// with. False (out->status and *error set) when it fails.
bool RefineStage(const CalibrateOptions& options,
                 const std::vector<ViewRecord>& records,
                 const Dataset& used_dataset, const ClosedFormRun& chosen,
                 CalibrateOptions* effective_out, DistortionCheck* distortion,
                 CalibrateOutput* out, Console* console, std::string* error) {
  CalibrateOptions& effective = *effective_out;
  const Dataset& dataset = out->dataset;
  const std::optional<GroundTruth>& truth = dataset.ground_truth;
  CalibrationResult& result = out->result;
  if (options.refine) {
    RefineResult& refined = out->refine_result;
    RefineSummary& summary = out->refine_summary;
    const IntrinsicsPlan plan = PlanIntrinsics(options, dataset,
                                               out->intrinsics);
    RefineOptions& refine_options = effective.refine_options;
    refine_options.refine_intrinsics |= plan.refine;
    // The report's leave-one-view-out takes its folds from this solve.
    refine_options.leave_one_out_steps = options.leave_one_out;
    if (!Refine(used_dataset, RefineInput{chosen.robot_side, chosen.world_side},
                refine_options, &refined, &summary)) {
      *error = "refinement: " + summary.message;
      out->status = FromRefine(summary.status);
      return false;
    }
    out->refined = true;
    RefitWithoutWeakDistortion(
        used_dataset, RefineInput{chosen.robot_side, chosen.world_side},
        &refine_options, &refined, &summary);
    const std::string intrinsics_text = SettleIntrinsics(
        plan, used_dataset, &refine_options, out, distortion);
    refine_options.leave_one_out_steps = false;
    console->Printf("  %-14s %-6s %9s", "refined",
                    RefineStatusName(summary.status),
                    ResidualText(used_dataset, EstimateOf(refined),
                                 summary.final_rms_px,
                                 summary.rejected_views).c_str());
    if (truth) {
      console->Printf(
          "   %s   %s",
          FormatError(refined.robot_side, truth->robot_side).c_str(),
          FormatError(refined.world_side, truth->world_side).c_str());
    }
    console->Printf("\n");
    console->Printf("%s", intrinsics_text.c_str());
    const RefineOptions& ro = options.refine_options;
    const bool chosen_by_flag = ro.robot_noise != RobotNoise::kAuto ||
                                ro.joint_correction_sigma_rad > 0.0 ||
                                ro.pose_correction_sigma_rad > 0.0;
    AddRefinement(out->dataset, records, refined, summary, chosen_by_flag,
                  &result, console);
    AddHeldToResult(summary, &result);
    const std::string held_check = HeldCheckSentence(summary);
    if (!held_check.empty()) {
      console->Printf("  warning: %s\n", held_check.c_str());
    }
  } else {
    for (const ViewRecord& r : records) {
      result.residuals.samples.push_back(
          {r.id, 0.0, r.corners, r.used ? "used" : "set_aside", r.reason});
    }
  }
  return true;
}

bool CalibrateImpl(const CalibrateOptions& options, CalibrateOutput* out,
                   Console* console, std::string* error) {
  if (!options.IsValid(error)) {
    out->status = CalibrateStatus::kBadInput;
    return false;
  }
  if (!PrepareViews(options, out, console, error)) return false;
  const Dataset& dataset = out->dataset;
  const std::vector<ViewRecord>& records = out->records;

  if (!(*error = TooFewViewsMessage(records)).empty()) {
    out->status = CalibrateStatus::kUndetermined;
    return false;
  }

  out->runs = RunClosedForms(dataset.setup, records, options.method);
  const std::vector<ClosedFormRun>& runs = out->runs;
  const ClosedFormRun& chosen = runs.front();
  DatasetDiagnosis diagnosis;
  if (!ConventionsHold(options.dataset_path, dataset, records, chosen,
                       &diagnosis, error)) {
    out->status = CalibrateStatus::kUndetermined;
    return false;
  }
  if (!chosen.ok) {
    *error = std::string(ClosedFormMethodName(options.method)) + ": " +
             chosen.summary.message;
    out->status = FromClosedForm(chosen.summary.status);
    return false;
  }
  if (chosen.summary.status == ClosedFormStatus::kWeak ||
      (chosen.summary.status == ClosedFormStatus::kUnderdetermined &&
       !options.refine)) {
    console->Printf("  warning: %s\n", chosen.summary.message.c_str());
  }

  const Dataset used_dataset = UsedSamples(dataset, records);
  const std::optional<GroundTruth>& truth = dataset.ground_truth;

  // Pose-only data: residuals in deg / mm, not a reprojection in px.
  const bool pose_only = IsPoseOnly(used_dataset);
  PrintClosedFormTable(used_dataset, truth, runs, pose_only, console);

  CalibrationResult& result = out->result;
  result.setup = dataset.setup;
  RecordDatasetSource(options, &result);
  result.closed_form = ToSolution(chosen);
  for (size_t i = 1; i < runs.size(); ++i) {
    result.alternatives.push_back(ToSolution(runs[i]));
  }
  const double closed_rms = ChainReprojectionRms(
      used_dataset, chosen.robot_side, chosen.world_side, nullptr);
  result.residuals.rms_px = closed_rms;

  DistortionCheck distortion;
  // The options the refinement ran with (the intrinsics' plan), for the
  // report's leave-one-view-out too.
  CalibrateOptions effective = options;
  if (!RefineStage(options, records, used_dataset, chosen, &effective,
                   &distortion, out, console, error)) {
    return false;
  }
  result.exports =
      StandardExports(dataset.setup, result.RobotSide(), result.WorldSide());

  const auto report_start = std::chrono::steady_clock::now();
  std::map<std::string, double> jackknife;
  // The leave-one-view-out refits hold what the full solve held.
  CalibrateOptions report_options = effective;
  if (out->refined) {
    report_options.refine_options = WithChosenValuesHeld(
        effective.refine_options, out->refine_summary);
  }
  ReportInputs report_inputs = MakeReportInputs(report_options, *out);
  report_inputs.jackknife_std = &jackknife;
  result.report = BuildReportData(report_inputs, result);
  if (out->refined) AddHeldAdvice(out->refine_summary, &*result.report);
  result.report->camera.distortion_check = distortion.text;
  result.report->camera.distortion_suspect = distortion.suspect;
  if (result.uncertainty.has_value() && !jackknife.empty()) {
    ApplyJackknife(jackknife, &*result.uncertainty);
  }
  // Again with the report's data (the jackknife, the camera's source).
  PlausibilityFacts facts = ComputePlausibilityFacts(
      dataset, records, result.RobotSide(), result.WorldSide());
  facts.conventions_fit = AsGivenFitsBest(diagnosis);
  result.report->qa = EvaluateQa(result, options.qa, &facts);
  out->conventions_fix = ConventionsFix(result.report->qa, diagnosis);
  const ReportData& report = *result.report;
  if (out->refined && out->refine_result.covariance.ok()) {
    console->Printf("%s", ParameterTableText(out->refine_result.covariance,
                                             result.uncertainty)
                              .c_str());
  }
  if (!options.refine) FillClosedFormResiduals(report, &result.residuals);
  if (options.leave_one_out && !report.leave_one_out.empty()) {
    console->Printf(
        "\n  leave-one-view-out: %zu views held out in turn (%.1f s)\n",
        report.leave_one_out.size(),
        std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                      report_start)
            .count());
  }
  if (!report.motion.advice.empty()) {
    console->Printf("  motion: %s\n", report.motion.advice.c_str());
  }

  PrintSummary(used_dataset, chosen, closed_rms, *out, distortion, pose_only,
               console);
  console->Printf("  QA %s\n", report.qa.summary.c_str());
  out->status = CalibrateStatus::kOk;
  return true;
}

}  // namespace

bool CalibrateOptions::IsValid(std::string* error) const {
  const struct {
    const char* name;
    double value;
  } limits[9] = {{"qa_max_rms_px", qa.max_rms_px},
                 {"qa_max_rotation_std_deg", qa.max_rotation_std_deg},
                 {"qa_max_translation_std_mm", qa.max_translation_std_mm},
                 {"qa_min_sigma_ratio", qa.min_sigma_ratio},
                 {"qa_max_pose_rotation_deg", qa.max_pose_rotation_deg},
                 {"qa_max_pose_translation_mm", qa.max_pose_translation_mm},
                 {"qa_max_robot_rotation_deg", qa.max_robot_rotation_deg},
                 {"qa_max_robot_translation_mm", qa.max_robot_translation_mm},
                 {"qa_max_robot_joint_deg", qa.max_robot_joint_deg}};
  for (const auto& l : limits) {
    if (!(l.value >= 0.0) || !std::isfinite(l.value)) {
      *error = std::string("QA limit ") + l.name +
               ": must be a finite number >= 0, got " + std::to_string(l.value);
      return false;
    }
  }
  return refine_options.IsValid(error);
}

void RecordDatasetSource(const CalibrateOptions& options,
                         CalibrationResult* result) {
  result->dataset_path = options.dataset_path.empty() ? "builtin:simulated"
                                                      : options.dataset_path;
  if (!options.dataset_path.empty()) {
    std::string sha, sha_error;
    if (Sha256OfFile(options.dataset_path, &sha, &sha_error)) {
      result->dataset_sha256 = sha;
    }
  }
}

bool Calibrate(const CalibrateOptions& options, const Dataset& dataset,
               CalibrateOutput* out, std::string* error) {
  *out = CalibrateOutput();
  if (IsRig(dataset)) {
    // Several cameras: tools/calib/calibrate_rig.h.
    if (!options.IsValid(error)) {
      out->status = CalibrateStatus::kBadInput;
      return false;
    }
    if (!options.refine_options.held_values.empty()) {
      *error = "flag --fix: holding parameters is for one camera; this "
               "dataset is a camera rig";
      out->status = CalibrateStatus::kBadInput;
      return false;
    }
    return CalibrateRig(options, dataset, out, error);
  }
  out->dataset = dataset;
  Console console;
  const bool ok = CalibrateImpl(options, out, &console, error);
  out->lines = console.Lines();
  return ok;
}

}  // namespace handeye
