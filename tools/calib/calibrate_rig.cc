#include "tools/calib/calibrate_rig.h"

#include <cmath>
#include <cstdio>

#include "core/rig.h"
#include "core/rotation.h"
#include "refine/rig_refinement.h"
#include "tools/calib/calibrate_noise.h"
#include "tools/calib/internal/rig_labels.h"
#include "tools/calib/internal/rig_leave_one_out.h"
#include "tools/calib/leave_one_out.h"
#include "tools/calib/qa_verdict.h"
#include "tools/calib/report_builder.h"
#include "tools/calib/pipeline.h"

namespace handeye {
namespace {

std::string Format(const char* format, double a = 0, double b = 0,
                   double c = 0, double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c, d);
  return buffer;
}

// "name: r x.xxx deg (+- s), t x.x mm (+- s)" from the covariance rows.
std::string TransformLine(const std::string& name, const Rigid3d& pose,
                          const CovarianceReport& cov) {
  double rot_std = 0.0, trans_std = 0.0;
  for (const ParameterUncertainty& p : cov.parameters) {
    if (p.name.rfind(name + ".", 0) != 0) continue;
    const bool rotation = p.unit == "deg";
    double& s = rotation ? rot_std : trans_std;
    s = std::max(s, p.std);
  }
  return "  " + name +
         Format(": angle %.4f deg, |t| %.2f mm (largest std %.4f deg, "
                "%.3f mm)",
                RotationAngle(pose.RotationMatrix()) * kRadToDeg,
                1e3 * pose.translation.norm(), rot_std, trans_std);
}

// The largest |correlation| between the rows of `a` and those of `b`.
double LargestCorrelation(const CovarianceReport& cov, const std::string& a,
                          const std::string& b) {
  double best = 0.0;
  for (size_t i = 0; i < cov.labels.size(); ++i) {
    if (cov.labels[i].rfind(a + ".", 0) != 0) continue;
    for (size_t j = 0; j < cov.labels.size(); ++j) {
      if (cov.labels[j].rfind(b + ".", 0) != 0) continue;
      best = std::max(best, std::abs(cov.correlation(i, j)));
    }
  }
  return best;
}

}  // namespace

std::vector<Dataset> RigViewDatasets(const Dataset& rig) {
  std::vector<Dataset> out;
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    Dataset single = RigCameraDataset(rig, static_cast<int>(k));
    for (Sample& s : single.samples) s.id += "/" + rig.cameras[k].id;
    single.ground_truth.reset();
    out.push_back(single);
  }
  return out;
}

namespace {

// Each camera of the rig on its own: detection, intrinsics, PnP and the
// closed forms; its corners go back into the rig's views (the views set
// aside leave them, into *set_aside), its closed form's unknown into
// *start and its shared one into *shared_by_camera. False (out->status
// and *error set) when a camera cannot be calibrated.
bool ObserveRigCameras(const CalibrateOptions& options, Dataset* rig_in,
                       CalibrateOutput* out, RigRefineInput* start_out,
                       std::vector<Rigid3d>* shared_out,
                       std::vector<ResultSampleResidual>* set_aside_out,
                       std::string* error) {
  Dataset& rig = *rig_in;
  const Setup setup = rig.setup;
  const bool eih = setup == Setup::kEyeInHand;
  std::vector<std::string>& lines = out->lines;
  RigRefineInput& start = *start_out;
  std::vector<Rigid3d>& shared_by_camera = *shared_out;
  std::vector<ResultSampleResidual>& set_aside = *set_aside_out;
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    const std::string& id = rig.cameras[k].id;
    Dataset single = RigCameraDataset(rig, static_cast<int>(k));
    std::vector<ViewRecord> records;
    IntrinsicsCalibration intrinsics;
    int relabelled = 0;
    bool undetermined = false;
    if (!PrepareCameraViews(options.dataset_path,
                            options.show_detection_progress, nullptr, &single,
                            &records, &intrinsics, &relabelled, &undetermined,
                            error)) {
      *error = "camera '" + id + "': " + *error;
      out->status = undetermined ? CalibrateStatus::kUndetermined
                                 : CalibrateStatus::kBadInput;
      return false;
    }
    rig.cameras[k].model = *single.camera;
    // The detected (and relabelled) corners back into the rig's views; the
    // views set aside leave the joint refinement too.
    size_t next = 0;
    for (Sample& sample : rig.samples) {
      for (size_t v = 0; v < sample.views.size();) {
        if (sample.views[v].camera != id) {
          ++v;
          continue;
        }
        const size_t at = next++;
        sample.views[v].corners = single.samples[at].corners;
        if (records[at].used) {
          ++v;
        } else {
          set_aside.push_back({sample.id + "/" + id, 0.0,
                               records[at].corners, "set_aside",
                               records[at].reason});
          sample.views.erase(sample.views.begin() + v);
        }
      }
    }
    int used = 0;
    for (const ViewRecord& r : records) used += r.used ? 1 : 0;
    std::vector<ClosedFormRun> runs =
        RunClosedForms(setup, records, options.method);
    const ClosedFormRun& chosen = runs.front();
    lines.push_back("  camera '" + id + "': " + std::to_string(used) +
                    " of " + std::to_string(records.size()) +
                    " views used" +
                    (relabelled > 0 ? ", " + std::to_string(relabelled) +
                                          " relabelled (symmetric target)"
                                    : std::string()) +
                    (intrinsics.performed
                         ? Format(", intrinsics calibrated (%.3f px RMS)",
                                  intrinsics.rms_px)
                         : std::string()));
    for (const ViewRecord& r : records) {
      if (!r.used) {
        lines.push_back("    set aside \"" + r.id + "\": " + r.reason);
      }
    }
    if (!chosen.ok) {
      out->status = chosen.summary.status == ClosedFormStatus::kInconsistent
                        ? CalibrateStatus::kBadInput
                        : CalibrateStatus::kUndetermined;
      *error = "camera '" + id + "': closed form " +
               ClosedFormMethodName(chosen.method) + ": " +
               chosen.summary.message;
      return false;
    }
    start.cameras.push_back(eih ? chosen.robot_side : chosen.world_side);
    shared_by_camera.push_back(eih ? chosen.world_side : chosen.robot_side);
    if (k == 0) {
      start.shared = shared_by_camera[0];
      out->runs = runs;
    }
  }
  return true;
}

// The noise model as result.noise gives it: pixels only, or the robot
// corrections (one per sample, shared by its cameras) with their estimated
// sigmas; its console line into *lines.
NoiseModelInfo RigNoiseModel(const RefineOptions& ro,
                             const RigRefineSummary& summary,
                             const Dataset& rig,
                             std::vector<std::string>* out_lines) {
  std::vector<std::string>& lines = *out_lines;
  NoiseModelInfo noise;
  const bool by_flag = ro.pose_correction_sigma_rad > 0.0 ||
                       ro.pose_correction_sigma_m > 0.0 ||
                       ro.joint_correction_sigma_rad > 0.0 ||
                       ro.robot_noise != RobotNoise::kAuto;
  noise.chosen_by = by_flag ? std::string("flag") : summary.noise_reason;
  if (summary.noise_model != RobotNoise::kNone) {
    noise.model = RobotNoiseName(summary.noise_model);
    noise.components = ToResultComponents(
        summary.noise, rig, rig.robot.has_value() ? &*rig.robot : nullptr);
  } else {
    noise.model = "none";
    const int dof = summary.num_residuals - summary.num_parameters;
    noise.components.push_back(
        {"pixel", summary.sigma_px,
         dof > 0 ? summary.sigma_px / std::sqrt(2.0 * dof) : 0.0, "px",
         true});
  }
  std::string noise_line = "  noise model: " + noise.model + " (" +
                           noise.chosen_by + ")";
  for (const ResultNoiseComponent& c : noise.components) {
    noise_line += ", " + c.name + Format(" %.4g ", c.sigma) + c.unit;
  }
  lines.push_back(noise_line);
  return noise;
}

// The joint refinement's answer into the result and the console: the
// refined intrinsics (into the rig's cameras), the transforms, their
// uncertainty and fixed parameters, the noise model (the held-out refits
// then use the model chosen: *refine_options), the residuals and the
// exports.
void ReadOutRigRefinement(const CalibrateOptions& options,
                          const RigRefineResult& refined,
                          const RigRefineSummary& summary,
                          const std::vector<ResultSampleResidual>& set_aside,
                          RefineOptions* refine_options_out, Dataset* rig_in,
                          CalibrateOutput* out) {
  Dataset& rig = *rig_in;
  const RefineOptions& ro = options.refine_options;
  RefineOptions& refine_options = *refine_options_out;
  const Setup setup = rig.setup;
  const bool eih = setup == Setup::kEyeInHand;
  std::vector<std::string>& lines = out->lines;
  CalibrationResult& result = out->result;
  RigSolution& solution = *result.rig;
  lines.push_back(Format("  joint refinement: %.0f residuals, RMS "
                         "%.3f -> %.3f px, sigma %.3f px",
                         summary.num_residuals, summary.initial_rms_px,
                         summary.final_rms_px, summary.sigma_px) +
                  ", " + std::to_string(summary.rejected_corners.size()) +
                  " corners and " +
                  std::to_string(summary.rejected_views.size()) +
                  " views rejected");
  for (const RejectedView& v : summary.rejected_views) {
    lines.push_back("    rejected \"" + v.sample_id + "\": " + v.reason);
  }
  if (refine_options.refine_intrinsics) {
    for (size_t k = 0; k < rig.cameras.size(); ++k) {
      const CameraModel& before = rig.cameras[k].model;
      const CameraModel& after = refined.camera_models[k];
      lines.push_back("  camera '" + rig.cameras[k].id + "' intrinsics " +
                      Format("refined: fx %.2f -> %.2f, fy %.2f -> %.2f px",
                             before.fx, after.fx, before.fy, after.fy) +
                      Format(", cx %.2f -> %.2f, cy %.2f -> %.2f px",
                             before.cx, after.cx, before.cy, after.cy));
      rig.cameras[k].model = after;
    }
  }
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    solution.refined.push_back(
        {RigCameraUnknownName(setup, rig.cameras[k].id), refined.cameras[k]});
  }
  solution.refined.push_back({RigSharedUnknownName(setup), refined.shared});
  for (const RigDerived& d : refined.derived) {
    solution.derived.push_back({d.name, d.pose});
  }
  RefinedSolution single_view;
  single_view.robot_side = eih ? refined.cameras[0] : refined.shared;
  single_view.world_side = eih ? refined.shared : refined.cameras[0];
  single_view.robot = refined.robot;
  result.refined = single_view;
  const CovarianceReport& cov = refined.covariance;
  Uncertainty u;
  u.sigma_px = summary.sigma_px;
  for (const ParameterUncertainty& p : cov.parameters) {
    u.parameters.push_back({p.name, p.value, p.std, p.unit});
  }
  for (const FixedParameter& f : summary.fixed) {
    u.fixed.push_back({f.name, f.reason});
    lines.push_back("  held fixed " + f.name + ": " + f.reason);
  }
  u.covariance_labels = cov.labels;
  u.covariance = cov.covariance;
  result.uncertainty = u;
  // The held-out refits use the model chosen here.
  refine_options.robot_noise = summary.noise_model;
  result.noise = RigNoiseModel(ro, summary, rig, &lines);
  result.residuals.rms_px = summary.final_rms_px;
  result.residuals.median_px = summary.median_px;
  result.residuals.p95_px = summary.p95_px;
  for (const RigViewResidual& v : summary.views) {
    ResultSampleResidual row{v.sample_id + "/" + v.camera, v.rms_px,
                             v.corners, v.used ? "used" : "rejected",
                             v.reason};
    row.pose = v.pose;
    row.rot_deg = v.rot_deg;
    row.trans_mm = v.trans_mm;
    result.residuals.samples.push_back(row);
  }
  result.residuals.samples.insert(result.residuals.samples.end(),
                                  set_aside.begin(), set_aside.end());
  result.solver =
      SolverInfo{summary.iterations, summary.termination, summary.seconds};
  std::vector<NamedTransform> all = solution.refined;
  all.insert(all.end(), solution.derived.begin(), solution.derived.end());
  result.exports = TransformExports(all);
  for (const NamedTransform& t : solution.refined) {
    lines.push_back(TransformLine(t.name, t.pose, cov));
  }
  for (const NamedTransform& t : solution.derived) {
    const std::string shared = RigSharedUnknownName(setup);
    lines.push_back(TransformLine(t.name, t.pose, cov) + ", |correlation| " +
                    "with " + shared +
                    Format(" <= %.2f",
                           LargestCorrelation(cov, t.name, shared)));
  }
}

// The report's per-corner residuals of every camera (at the corrected
// robot poses and the refined robot) and, when asked, leave-one-sample-out
// with its jackknife scatter.
void RigResidualsAndLeaveOneOut(const CalibrateOptions& options,
                                const Dataset& rig,
                                const RigRefineResult& refined,
                                const RigRefineSummary& summary,
                                const RefineOptions& refine_options,
                                ReportData* report_out, CalibrateOutput* out) {
  ReportData& report = *report_out;
  CalibrationResult& result = out->result;
  std::vector<std::string>& lines = out->lines;
  const bool eih = rig.setup == Setup::kEyeInHand;
  // Every corner's residual, per camera, for the page and the overlays.
  std::vector<std::string> rejected;
  for (const RejectedView& v : summary.rejected_views) {
    rejected.push_back(v.sample_id);
  }
  for (const RejectedCorner& c : summary.rejected_corners) {
    rejected.push_back(c.sample_id + "/" + std::to_string(c.corner_id));
  }
  for (const RigCamera& camera : rig.cameras) {
    report.cameras.emplace_back(camera.id, camera.model);
  }
  const std::vector<Dataset> views = RigViewDatasets(rig);
  for (size_t k = 0; k < views.size(); ++k) {
    ChainEstimate chain = eih ? EstimateOf(refined.cameras[k], refined.shared)
                              : EstimateOf(refined.shared, refined.cameras[k]);
    chain.robot = refined.robot;
    // The residuals at the corrected robot poses (views[k]'s sample ids are
    // "<sample>/<camera>").
    for (const auto& [id, pose] : refined.corrected_base_from_flange) {
      chain.corrected_base_from_flange[id + "/" + rig.cameras[k].id] = pose;
    }
    const std::vector<CornerResidual> corners =
        ComputeCornerResiduals(views[k], chain, rejected);
    report.corners.insert(report.corners.end(), corners.begin(),
                          corners.end());
  }
  if (options.leave_one_out) {
    const RigLeaveOneOut loo = RigLeaveOneSampleOut(
        rig, options.method, refined, refine_options,
        options.leave_one_out_progress);
    ApplyJackknife(loo.jackknife_std, &*result.uncertainty);
    lines.push_back(
        "  leave-one-sample-out: " + std::to_string(loo.folds) +
        " robot poses held out in turn" +
        (loo.failed > 0 ? " (" + std::to_string(loo.failed) +
                              " failed: no jackknife scatter)"
                        : std::string()) +
        Format(", held-out RMS closed form %.3f px, refined %.3f px",
               loo.pooled_closed_form_px, loo.pooled_refined_px));
    report.leave_one_out = loo.rows;
  }
}

}  // namespace

bool CalibrateRig(const CalibrateOptions& options, const Dataset& dataset,
                  CalibrateOutput* out, std::string* error) {
  out->dataset = dataset;
  Dataset& rig = out->dataset;
  std::vector<std::string>& lines = out->lines;
  if (!ValidateRig(rig, error)) {
    out->status = CalibrateStatus::kBadInput;
    return false;
  }
  const RefineOptions& ro = options.refine_options;
  const Setup setup = rig.setup;
  const bool eih = setup == Setup::kEyeInHand;
  const std::string& source = options.dataset_path.empty()
                                  ? options.source_description
                                  : options.dataset_path;
  lines.push_back("handeye calibrate: " + source);
  lines.push_back(std::string("  ") + SetupName(setup) + ", a rig of " +
                  std::to_string(rig.cameras.size()) + " cameras, " +
                  std::to_string(rig.samples.size()) + " samples");

  // Each camera on its own: detection, intrinsics, PnP, closed forms.
  RigRefineInput start;
  std::vector<Rigid3d> shared_by_camera;  // each camera's closed form's
  std::vector<ResultSampleResidual> set_aside;  // views, "<sample>/<id>"
  CalibrationResult& result = out->result;
  result.rig.emplace();
  if (!ObserveRigCameras(options, &rig, out, &start, &shared_by_camera,
                         &set_aside, error)) {
    return false;
  }
  AlignCameraLabellings(&shared_by_camera, &rig, &lines);
  RigSolution& solution = *result.rig;
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    solution.closed_form.push_back(
        {RigCameraUnknownName(setup, rig.cameras[k].id), start.cameras[k]});
  }
  solution.closed_form.push_back({RigSharedUnknownName(setup), start.shared});
  result.setup = setup;
  RecordDatasetSource(options, &result);
  result.closed_form = ToSolution(out->runs.front());
  lines.push_back(std::string("  closed form: ") +
                  ClosedFormMethodName(options.method) +
                  " per camera; the shared " + RigSharedUnknownName(setup) +
                  " starts from camera '" + rig.cameras[0].id + "'");
  ReportData report;
  report.dataset_description = source + " (a rig of " +
                               std::to_string(rig.cameras.size()) +
                               " cameras, " +
                               std::to_string(rig.samples.size()) +
                               " robot poses)";
  report.target_description = rig.target.has_value()
                                  ? DescribeTarget(*rig.target)
                                  : "none (the views give target poses)";
  for (const Sample& s : dataset.samples) {
    report.views_total += static_cast<int>(s.views.size());
  }
  if (!options.refine) {
    result.exports = TransformExports(solution.closed_form);
    report.qa = EvaluateQa(result, options.qa);
    result.report = report;
    lines.push_back("  QA " + report.qa.summary);
    out->status = CalibrateStatus::kOk;
    return true;
  }

  RefineOptions refine_options = ro;
  RigRefineResult refined;
  RigRefineSummary summary;
  if (!RefineRig(rig, start, refine_options, &refined, &summary)) {
    out->status = summary.status == RefineStatus::kInvalidInput
                      ? CalibrateStatus::kBadInput
                  : summary.status == RefineStatus::kDegenerate
                      ? CalibrateStatus::kUndetermined
                      : CalibrateStatus::kFailed;
    *error = "rig refinement: " + summary.message;
    return false;
  }
  ReadOutRigRefinement(options, refined, summary, set_aside, &refine_options,
                       &rig, out);
  RigResidualsAndLeaveOneOut(options, rig, refined, summary, refine_options,
                             &report, out);
  report.qa = EvaluateQa(result, options.qa);
  result.report = report;
  lines.push_back("  QA " + report.qa.summary);
  out->status = CalibrateStatus::kOk;
  return true;
}

}  // namespace handeye
