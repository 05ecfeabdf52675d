// handeye calibrate --dataset=D --out=DIR: detection (when needed), every
// closed form, the refinement and its covariance; writes DIR/result.yaml
// with its `report:` section, the QA page DIR/report.html and, with
// --overlays, DIR/overlays/<id>.png per view with an image.
// Without --dataset it runs on a built-in simulated dataset.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "io/formats/dataset_io.h"
#include "io/formats/result_io.h"
#include "io/formats/sha256.h"
#include "io/report/report_html.h"
#include "io/vision/overlay.h"
#include "refine/refinement.h"
#include "tools/calib/calibrate_outputs.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/report_builder.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/simulate_flags.h"

DECLARE_string(out);
DECLARE_string(dataset);
DECLARE_uint64(seed);

DEFINE_string(method, "dq_two_step",
              "closed form that seeds the refinement: dq_two_step | "
              "quat_two_step | dq_one_step | li | shah (all five are "
              "computed and reported)");
DEFINE_bool(refine, true, "refine on the corner reprojection error");
DEFINE_bool(refine_robot, false, "also refine the robot's DH offsets");
DEFINE_bool(refine_intrinsics, false, "also refine the camera intrinsics");
DEFINE_string(loss, "huber",
              "robust loss of the first solve: none | huber | cauchy | "
              "soft_l1 | tukey");
DEFINE_double(loss_scale_px, 1.0, "scale of the robust loss, pixels");
DEFINE_double(joint_sigma_deg, 0.0,
              "> 0: estimate a per-view joint correction with this prior "
              "(robot measurement noise), degrees");

DEFINE_double(pose_sigma_deg, 0.0,
              "> 0 (with --pose_sigma_mm): estimate a per-view correction of "
              "the measured base_from_flange with this rotation prior, "
              "degrees (robot measurement noise)");
DEFINE_double(pose_sigma_mm, 0.0,
              "> 0: translation prior of the per-view pose correction, mm");

DEFINE_double(qa_max_rms_px, 1.0,
              "QA: largest acceptable reprojection RMS of the final "
              "estimate, pixels");
DEFINE_double(qa_max_rotation_std_deg, 0.1,
              "QA: largest acceptable rotation standard deviation of any "
              "component of the two unknowns, degrees");
DEFINE_double(qa_max_translation_std_mm, 1.0,
              "QA: largest acceptable translation standard deviation of any "
              "component of the two unknowns, mm");
DEFINE_bool(qa_strict, false,
            "exit with code 4 when the QA verdict fails (after writing "
            "result.yaml and report.html)");
DEFINE_bool(overlays, false,
            "write DIR/overlays/<id>.png for every view with an image: "
            "detected and reprojected corners, residuals magnified");
DEFINE_bool(loo, true,
            "leave-one-view-out: solve without each used view in turn and "
            "report its reprojection RMS");

namespace handeye {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// "rot_err deg / trans_err mm" of an estimate against the truth.
std::string FormatError(const Rigid3d& estimate, const Rigid3d& truth) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%8.4f deg %8.3f mm",
                RotationDistance(estimate.RotationMatrix(),
                                 truth.RotationMatrix()) *
                    kRadToDeg,
                1e3 * (estimate.translation - truth.translation).norm());
  return buffer;
}

bool LoadOrSimulate(Dataset* dataset, std::string* source, std::string* error,
                    int* exit_code) {
  if (!FLAGS_dataset.empty()) {
    std::vector<std::string> warnings;
    if (!ReadDataset(FLAGS_dataset, dataset, &warnings, error)) {
      *exit_code = kExitBadInput;
      return false;
    }
    for (const std::string& w : warnings) {
      std::fprintf(stderr, "warning: %s\n", w.c_str());
    }
    *source = FLAGS_dataset;
    return true;
  }
  SceneOptions options;
  if (!SceneOptionsFromFlags(&options, error)) {
    *exit_code = kExitBadInput;
    return false;
  }
  if (!SynthesizeScene(options, dataset, nullptr, error)) {
    *exit_code = kExitFailure;
    return false;
  }
  *source = "built-in simulated dataset (seed " + std::to_string(FLAGS_seed) +
            ", " + std::to_string(options.views) + " views, " +
            SetupName(options.setup) + ")";
  return true;
}

bool RefineOptionsFromFlags(RefineOptions* options, std::string* error) {
  if (!ParseLossType(FLAGS_loss, &options->loss)) {
    *error = "flag --loss: unknown loss '" + FLAGS_loss +
             "' (none | huber | cauchy | soft_l1 | tukey)";
    return false;
  }
  options->loss_scale_px = FLAGS_loss_scale_px;
  options->refine_robot = FLAGS_refine_robot;
  options->refine_intrinsics = FLAGS_refine_intrinsics;
  options->joint_correction_sigma_rad = FLAGS_joint_sigma_deg * M_PI / 180.0;
  options->pose_correction_sigma_rad = FLAGS_pose_sigma_deg * M_PI / 180.0;
  options->pose_correction_sigma_m = FLAGS_pose_sigma_mm * 1e-3;
  return options->IsValid(error);
}

Uncertainty ToUncertainty(const RefineSummary& summary,
                          const CovarianceReport& report) {
  Uncertainty u;
  u.sigma_px = summary.sigma_px;
  for (const auto& p : report.parameters) {
    u.parameters.push_back({p.name, p.value, p.std, p.unit});
  }
  u.covariance_labels = report.labels;
  u.covariance = report.covariance;
  for (const auto& f : summary.fixed) u.fixed.push_back({f.name, f.reason});
  return u;
}

bool QaLimitsFromFlags(QaLimits* limits, std::string* error) {
  const struct {
    const char* flag;
    double value;
  } flags[3] = {{"qa_max_rms_px", FLAGS_qa_max_rms_px},
                {"qa_max_rotation_std_deg", FLAGS_qa_max_rotation_std_deg},
                {"qa_max_translation_std_mm", FLAGS_qa_max_translation_std_mm}};
  for (const auto& f : flags) {
    if (!(f.value >= 0.0) || !std::isfinite(f.value)) {
      *error = std::string("flag --") + f.flag +
               ": must be a finite number >= 0, got " + std::to_string(f.value);
      return false;
    }
  }
  limits->max_rms_px = FLAGS_qa_max_rms_px;
  limits->max_rotation_std_deg = FLAGS_qa_max_rotation_std_deg;
  limits->max_translation_std_mm = FLAGS_qa_max_translation_std_mm;
  return true;
}

// Without the refinement, the residual statistics of the result come from
// the closed form's per-corner residuals (the report's corners).
void FillClosedFormResiduals(const ReportData& report, Residuals* residuals) {
  std::map<std::string, std::pair<double, int>> per_view;  // sum |r|^2, count
  std::vector<double> norms;
  for (const CornerResidual& c : report.corners) {
    const double n2 = c.du * c.du + c.dv * c.dv;
    per_view[c.sample_id].first += n2;
    ++per_view[c.sample_id].second;
    if (c.kept) norms.push_back(std::sqrt(n2));
  }
  for (ResultSampleResidual& s : residuals->samples) {
    const auto it = per_view.find(s.id);
    if (it != per_view.end() && it->second.second > 0) {
      s.rms_px = std::sqrt(it->second.first / it->second.second);
    }
  }
  if (norms.empty()) return;
  std::sort(norms.begin(), norms.end());
  const auto quantile = [&norms](double q) {
    return norms[std::min(norms.size() - 1,
                          static_cast<size_t>(q * (norms.size() - 1) + 0.5))];
  };
  residuals->median_px = quantile(0.5);
  residuals->p95_px = quantile(0.95);
}

int RunCalibrate() {
  if (FLAGS_out.empty()) {
    PrintError("calibrate", "flag --out is required (the output directory)");
    return kExitBadInput;
  }
  ClosedFormMethod method;
  if (!ParseClosedFormMethod(FLAGS_method, &method)) {
    PrintError("calibrate", "flag --method: unknown method '" + FLAGS_method +
                                "' (dq_two_step | quat_two_step | dq_one_step "
                                "| li | shah)");
    return kExitBadInput;
  }
  RefineOptions refine_options;
  std::string error;
  if (!RefineOptionsFromFlags(&refine_options, &error)) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }
  QaLimits qa_limits;
  if (!QaLimitsFromFlags(&qa_limits, &error)) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }

  Dataset dataset;
  std::string source;
  int exit_code = kExitFailure;
  if (!LoadOrSimulate(&dataset, &source, &error, &exit_code)) {
    PrintError("calibrate", error);
    return exit_code;
  }

  std::vector<ViewRecord> records;
  if (!DetectCorners(FLAGS_dataset, &dataset, &records, true, &error)) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }
  IntrinsicsCalibration intrinsics;
  if (!CalibrateIntrinsicsIfMissing(&dataset, records, &intrinsics, &error)) {
    PrintError("calibrate", error);
    return kExitUndetermined;
  }
  ComputeViewPoses(dataset, &records);
  int relabelled = 0;
  if (!UnifyTargetLabels(&dataset, &records, &relabelled, &error)) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }
  int used = 0;
  for (const ViewRecord& r : records) used += r.used ? 1 : 0;
  std::printf("handeye calibrate: %s\n  %s, %d of %zu views used\n",
              source.c_str(), SetupName(dataset.setup), used,
              dataset.samples.size());
  if (intrinsics.performed) {
    std::printf("  intrinsics calibrated from the views: %.3f px RMS\n",
                intrinsics.rms_px);
  }
  for (const ViewRecord& r : records) {
    if (!r.used) std::printf("  set aside \"%s\": %s\n", r.id.c_str(), r.reason.c_str());
  }
  if (relabelled > 0) {
    std::printf("  %d views saw the symmetric board turned (relabelled to the "
                "first view's corner order):", relabelled);
    for (const ViewRecord& r : records) {
      if (r.relabel_quarter_turns != 0) {
        std::printf(" \"%s\" (%d deg)", r.id.c_str(), 90 * r.relabel_quarter_turns);
      }
    }
    std::printf("\n");
  }

  const std::vector<ClosedFormRun> runs =
      RunClosedForms(dataset.setup, records, method);
  const ClosedFormRun& chosen = runs.front();
  if (!chosen.ok) {
    PrintError("calibrate", std::string(ClosedFormMethodName(method)) + ": " +
                                chosen.summary.message);
    return chosen.summary.status == ClosedFormStatus::kInconsistent
               ? kExitBadInput
               : kExitUndetermined;
  }
  if (chosen.summary.status == ClosedFormStatus::kWeak) {
    std::printf("  warning: %s\n", chosen.summary.message.c_str());
  }

  const Dataset used_dataset = UsedSamples(dataset, records);
  const std::optional<GroundTruth>& truth = dataset.ground_truth;
  const char* robot_name = RobotSideName(dataset.setup);
  const char* world_name = WorldSideName(dataset.setup);

  std::printf("\n  %-14s %-6s %9s", "method", "status", "reproj px");
  if (truth) std::printf("   %-23s   %-23s", (std::string(robot_name) + " error").c_str(),
                         (std::string(world_name) + " error").c_str());
  std::printf("\n");
  for (const ClosedFormRun& run : runs) {
    std::printf("  %-14s %-6s", ClosedFormMethodName(run.method),
                ClosedFormStatusName(run.summary.status));
    if (!run.ok) {
      std::printf(" %9s\n", "-");
      continue;
    }
    std::printf(" %9.3f", ChainReprojectionRms(used_dataset, run.robot_side,
                                               run.world_side, nullptr));
    if (truth) {
      std::printf("   %s   %s", FormatError(run.robot_side, truth->robot_side).c_str(),
                  FormatError(run.world_side, truth->world_side).c_str());
    }
    std::printf("\n");
  }

  CalibrationResult result;
  result.setup = dataset.setup;
  result.dataset_path = FLAGS_dataset.empty() ? "builtin:simulated" : FLAGS_dataset;
  if (!FLAGS_dataset.empty()) {
    std::string sha;
    if (Sha256OfFile(FLAGS_dataset, &sha, &error)) result.dataset_sha256 = sha;
  }
  result.closed_form = ToSolution(chosen);
  for (size_t i = 1; i < runs.size(); ++i) {
    result.alternatives.push_back(ToSolution(runs[i]));
  }

  std::vector<double> per_sample;
  const double closed_rms = ChainReprojectionRms(
      used_dataset, chosen.robot_side, chosen.world_side, &per_sample);
  result.residuals.rms_px = closed_rms;

  RefineResult refined;
  RefineSummary summary;
  if (FLAGS_refine) {
    RefineInput input{chosen.robot_side, chosen.world_side};
    if (!Refine(used_dataset, input, refine_options, &refined, &summary)) {
      PrintError("calibrate", "refinement: " + summary.message);
      return summary.status == RefineStatus::kInvalidInput ? kExitBadInput
             : summary.status == RefineStatus::kDegenerate ? kExitUndetermined
                                                            : kExitFailure;
    }
    std::printf("  %-14s %-6s %9.3f", "refined", RefineStatusName(summary.status),
                summary.final_rms_px);
    if (truth) {
      std::printf("   %s   %s", FormatError(refined.robot_side, truth->robot_side).c_str(),
                  FormatError(refined.world_side, truth->world_side).c_str());
    }
    std::printf("\n");
    RefinedSolution solution;
    solution.robot_side = refined.robot_side;
    solution.world_side = refined.world_side;
    solution.robot = refined.robot;
    solution.camera = refined.camera;
    result.refined = solution;
    if (refined.covariance.ok()) {
      result.uncertainty = ToUncertainty(summary, refined.covariance);
    }
    result.residuals.rms_px = summary.final_rms_px;
    result.residuals.median_px = summary.median_px;
    result.residuals.p95_px = summary.p95_px;
    for (const auto& s : summary.samples) {
      result.residuals.samples.push_back(
          {s.sample_id, s.rms_px, s.corners, s.used ? "used" : "rejected", s.reason});
    }
    // Views set aside before the solvers are listed with their reasons too.
    for (const ViewRecord& r : records) {
      if (!r.used) {
        result.residuals.samples.push_back({r.id, 0.0, r.corners, "set_aside", r.reason});
      }
    }
    result.solver = SolverInfo{summary.iterations, summary.termination, summary.seconds};

    std::printf("\n  sigma_hat %.3f px; %zu corners and %zu views rejected\n",
                summary.sigma_px, summary.rejected_corners.size(),
                summary.rejected_views.size());
    for (const auto& v : summary.rejected_views) {
      std::printf("  rejected view \"%s\": %s\n", v.sample_id.c_str(), v.reason.c_str());
    }
    for (const auto& f : summary.fixed) {
      std::printf("  held fixed %s: %s\n", f.name.c_str(), f.reason.c_str());
    }
    if (refined.covariance.ok()) {
      std::printf("\n  %-28s %14s %12s\n", "parameter", "value", "std");
      for (const auto& p : refined.covariance.parameters) {
        std::printf("  %-28s %14.4f %12.4f %s\n", p.name.c_str(), p.value, p.std,
                    p.unit.c_str());
      }
      const Eigen::Vector3d& axes = refined.covariance.target_origin_semi_axes_mm;
      std::printf("  target origin in the base frame, 3-sigma semi-axes: "
                  "%.3f, %.3f, %.3f mm\n", axes.x(), axes.y(), axes.z());
    } else {
      std::printf("  covariance: %s\n", refined.covariance.message.c_str());
    }
  } else {
    for (size_t i = 0; i < records.size(); ++i) {
      const ViewRecord& r = records[i];
      result.residuals.samples.push_back(
          {r.id, 0.0, r.corners, r.used ? "used" : "set_aside", r.reason});
    }
  }
  result.exports = StandardExports(dataset.setup, result.RobotSide(), result.WorldSide());

  ReportInputs inputs;
  inputs.dataset_description =
      FLAGS_dataset.empty()
          ? source
          : FLAGS_dataset + " (" + std::to_string(dataset.samples.size()) +
                " views)";
  inputs.dataset = &dataset;
  inputs.records = &records;
  inputs.runs = &runs;
  if (FLAGS_refine) {
    inputs.refined = &refined;
    inputs.summary = &summary;
  }
  inputs.refine_options = &refine_options;
  inputs.leave_one_out = FLAGS_loo;
  inputs.qa = qa_limits;
  if (dataset.camera.has_value()) inputs.camera.camera = *dataset.camera;
  if (intrinsics.performed) {
    inputs.camera.source = "calibrated";
    inputs.camera.calibration_rms_px = intrinsics.rms_px;
    inputs.camera.intrinsics = intrinsics.parameters;
  }
  if (FLAGS_refine && refined.camera.has_value()) {
    inputs.camera.source = "refined";
    inputs.camera.camera = *refined.camera;
  }
  const auto report_start = std::chrono::steady_clock::now();
  result.report = BuildReportData(inputs, result);
  const ReportData& report = *result.report;
  if (!FLAGS_refine) FillClosedFormResiduals(report, &result.residuals);
  if (FLAGS_loo && !report.leave_one_out.empty()) {
    std::printf("\n  leave-one-view-out: %zu views held out in turn (%.1f s)\n",
                report.leave_one_out.size(),
                std::chrono::duration<double>(
                    std::chrono::steady_clock::now() - report_start)
                    .count());
  }
  if (!report.motion.advice.empty()) {
    std::printf("  motion: %s\n", report.motion.advice.c_str());
  }

  std::printf("\n  summary\n  reprojection RMS: closed form (%s) %.3f px",
              ClosedFormMethodName(chosen.method), closed_rms);
  if (FLAGS_refine) std::printf(", refined %.3f px", summary.final_rms_px);
  std::printf("\n  %s: %s\n  %s: %s\n", robot_name,
              FormatWithStd(result, robot_name, result.RobotSide()).c_str(),
              world_name,
              FormatWithStd(result, world_name, result.WorldSide()).c_str());
  std::printf("  QA %s\n", report.qa.summary.c_str());

  std::error_code ec;
  std::filesystem::create_directories(FLAGS_out, ec);
  if (ec) {
    PrintError("calibrate", "cannot create " + FLAGS_out + ": " + ec.message());
    return kExitFailure;
  }
  const std::string path =
      (std::filesystem::path(FLAGS_out) / "result.yaml").string();
  if (!WriteResult(result, path, &error)) {
    PrintError("calibrate", error);
    return kExitFailure;
  }
  const std::string html =
      (std::filesystem::path(FLAGS_out) / "report.html").string();
  if (!WriteReportHtml(result, html, &error)) {
    PrintError("calibrate", error);
    return kExitFailure;
  }
  std::printf("\n  wrote %s\n  wrote %s\n", path.c_str(), html.c_str());
  if (FLAGS_overlays) WriteOverlays(dataset, FLAGS_dataset, report, FLAGS_out);
  if (FLAGS_qa_strict && !report.qa.pass) {
    PrintError("calibrate", "QA failed (--qa_strict): " + report.qa.summary);
    return kExitQaFailed;
  }
  return kExitOk;
}

}  // namespace

const Command& CalibrateCommand() {
  static const Command command = {
      "calibrate",
      "closed form, refinement, covariance and the QA report: "
      "DIR/result.yaml and DIR/report.html (without "
      "--dataset: a built-in simulated dataset, configured by the simulate "
      "flags)",
      {"dataset", "out", "method", "refine", "refine_robot",
       "refine_intrinsics", "loss", "loss_scale_px", "seed",
       "joint_sigma_deg", "pose_sigma_deg", "pose_sigma_mm",
       // The built-in simulated dataset: the simulate flags but --render.
       "setup", "views", "pixel_noise", "robot", "joint_noise_deg",
       "dh_noise", "pose_noise_deg", "pose_noise_mm", "distortion",
       "outliers", "outlier_px", "bad_views", "board", "board_cols",
       "board_rows", "square_mm", "camera_width", "camera_height", "focal_px",
       "qa_max_rms_px", "qa_max_rotation_std_deg", "qa_max_translation_std_mm",
       "qa_strict", "overlays", "loo"},
      &RunCalibrate};
  return command;
}

}  // namespace handeye
