// The analysis sections of the QA report: uncertainty, residuals, motion
// diversity, leave-one-view-out and the per-view robot corrections.
#include "io/report/internal/report_html_sections.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/statistics.h"
#include "io/report/internal/report_html_plots.h"
#include "io/report/internal/report_html_util.h"
#include "io/report/report_html.h"

namespace handeye {
namespace report_html {
namespace {

// The closed form's gap and rho: 4 significant digits, no exponent for the
// large rho of a well-conditioned motion.
std::string Ratio(double v) {
  return std::fabs(v) >= 1e4 ? Fixed(v, 0) : General(v, 4);
}

// Pairs above this |rho| are named in words under the heat map.
constexpr double kHighCorrelation = 0.95;

std::string HighCorrelations(const std::vector<std::string>& labels,
                             const Eigen::MatrixXd& rho) {
  std::string items;
  int count = 0;
  for (int i = 0; i < rho.rows(); ++i) {
    for (int j = i + 1; j < rho.cols(); ++j) {
      if (!(std::fabs(rho(i, j)) > kHighCorrelation)) continue;
      ++count;
      items += "<li><code>" + Escape(labels[i]) + "</code> and <code>" +
               Escape(labels[j]) + "</code>: ρ = " + Signed(rho(i, j), 3) +
               (rho(i, j) > 0 ? " (they move together"
                              : " (they move "
                                "against each other") +
               "; the data determine them only in combination)</li>\n";
    }
  }
  if (count == 0) {
    return "<p>No pair of parameters is correlated beyond |ρ| = 0.95.</p>\n";
  }
  return "<p><b>" + std::to_string(count) + " pair" + (count == 1 ? "" : "s") +
         " correlated beyond |ρ| = 0.95:</b></p>\n<ul>\n" + items + "</ul>\n";
}

std::string TargetOrigin(const CalibrationResult& result) {
  if (!result.report.has_value() || !result.report->has_target_origin) {
    return NotAvailable(
        "the report carries no propagated target-origin "
        "uncertainty");
  }
  const ReportData& r = *result.report;
  std::vector<std::vector<std::string>> rows;
  static const char* kNames[] = {"major", "middle", "minor"};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = r.target_origin_axes.col(i);
    rows.push_back({kNames[i],
                    Mm(r.target_origin_semi_axes_mm[i]),
                    "(" + Signed(d.x(), 3) + ", " + Signed(d.y(), 3) + ", " +
                        Signed(d.z(), 3) + ")"});
  }
  return "<p>The target origin in the robot base frame, through the "
         "calibrated chain: the 3σ ellipsoid of its position.</p>\n" +
         Table({"semi-axis", "3σ (mm)", "direction in the base frame"}, rows);
}

}  // namespace

std::string UncertaintySection(const CalibrationResult& result) {
  if (!result.uncertainty.has_value()) {
    return Section(
        "uncertainty",
        "Uncertainty",
        NotAvailable(result.refined.has_value()
                         ? "the result has no covariance (it could not be "
                           "computed for this refinement)"
                         : "the refinement was off, so there is no "
                           "covariance"));
  }
  const Uncertainty& u = *result.uncertainty;
  std::string body;
  if (result.noise.has_value() && !result.noise->components.empty()) {
    const NoiseModelInfo& n = *result.noise;
    body =
        "<p>One standard deviation of each free parameter, from the "
        "covariance of the final least-squares fit with every residual "
        "weighed by the σ̂ of its noise component. Noise model: <b>" +
        Escape(n.model) + "</b> (" + Escape(n.chosen_by) + ").</p>\n";
    std::vector<std::vector<std::string>> rows;
    for (const ResultNoiseComponent& c : n.components) {
      rows.push_back({"<code>" + Escape(c.name) + "</code>",
                      FormatInUnit(c.sigma, c.unit),
                      c.estimated ? "±" + FormatInUnit(c.stddev, c.unit)
                                  : std::string("fixed"),
                      Escape(c.unit)});
    }
    body += Table({"noise component", "σ̂", "its σ", "unit"}, rows);
  } else {
    body =
        "<p>One standard deviation of each free parameter, from the "
        "covariance of the final least-squares fit scaled by the measured "
        "residual σ̂ = " +
        Px(u.sigma_px) + " px per image axis.</p>\n";
  }
  if (u.parameters.empty()) {
    body += NotAvailable("the result lists no free parameters");
  } else {
    bool jackknife = false;
    for (const ResultParameter& p : u.parameters) {
      jackknife |= p.jackknife_std.has_value();
    }
    std::vector<std::vector<std::string>> rows;
    for (const ResultParameter& p : u.parameters) {
      std::string unit = p.unit;
      const double value = ToReportUnit(p.value, &unit);
      std::string su = p.unit;
      const double s = ToReportUnit(p.stddev, &su);
      std::vector<std::string> row = {"<code>" + Escape(p.name) + "</code>",
                                      FormatInUnit(value, unit),
                                      "±" + FormatInUnit(s, su)};
      if (jackknife) {
        if (p.jackknife_std.has_value()) {
          std::string ju = p.unit;
          const double j = ToReportUnit(*p.jackknife_std, &ju);
          row.push_back(FormatInUnit(j, ju));
          row.push_back(*p.jackknife_std > 0.0
                            ? General(p.stddev / *p.jackknife_std, 3)
                            : std::string("–"));
        } else {
          row.push_back("");
          row.push_back("");
        }
      }
      row.push_back(Escape(unit));
      rows.push_back(row);
    }
    if (jackknife) {
      body +=
          "<p>The leave-one-out scatter is the jackknife standard deviation "
          "of each component over the solutions with one view left out in "
          "turn; σ / scatter near 1 says the reported σ holds, well below 1 "
          "that it is too small.</p>\n";
      body += Table({"parameter", "value", "σ", "leave-one-out scatter",
                     "σ / scatter", "unit"},
                    rows);
    } else {
      body += Table({"parameter", "value", "σ", "unit"}, rows);
    }
  }
  body += "<h3>Correlations</h3>\n";
  const Eigen::MatrixXd rho = CorrelationFromCovariance(u.covariance);
  if (rho.rows() == 0 ||
      static_cast<int>(u.covariance_labels.size()) != rho.rows()) {
    body += NotAvailable("the result has no covariance matrix");
  } else {
    body += CorrelationFigure(u.covariance_labels, rho);
    body += HighCorrelations(u.covariance_labels, rho);
  }
  body += "<h3>Target origin</h3>\n" + TargetOrigin(result);
  body += "<h3>Held fixed</h3>\n";
  if (u.fixed.empty()) {
    body +=
        "<p>Nothing was held fixed: every parameter of the model was "
        "free.</p>\n";
  } else {
    std::vector<std::vector<std::string>> rows;
    for (const ResultFixedParameter& f : u.fixed) {
      rows.push_back({"<code>" + Escape(f.name) + "</code>", Escape(f.reason)});
    }
    body += Table({"parameter", "why it was held fixed"}, rows);
  }
  return Section("uncertainty", "Uncertainty", body);
}

namespace {

// result.residuals, with the RMS of a view the result left at zero
// computed from the report's kept corners (sqrt of the mean squared
// residual magnitude, as the per-view RMS is defined); *filled counts them.
Residuals FillPerViewRms(const CalibrationResult& result, int* filled) {
  Residuals residuals = result.residuals;
  *filled = 0;
  if (!result.report.has_value()) return residuals;
  for (ResultSampleResidual& s : residuals.samples) {
    if (s.rms_px > 0.0) continue;
    std::vector<double> magnitudes;
    for (const CornerResidual& c : result.report->corners) {
      if (c.sample_id != s.id || !c.kept) continue;
      magnitudes.push_back(std::hypot(c.du, c.dv));
    }
    if (magnitudes.empty()) continue;
    s.rms_px = Rms(magnitudes);
    ++*filled;
  }
  return residuals;
}

}  // namespace

std::string ResidualsSection(const CalibrationResult& result) {
  int filled = 0;
  const Residuals residuals = FillPerViewRms(result, &filled);
  std::string body = "<h3>Per view</h3>\n";
  if (filled > 0) {
    body += "<p>The result gives no RMS for " + std::to_string(filled) +
            " view" + (filled == 1 ? "" : "s") +
            "; their bars are computed from the report's per-corner "
            "residuals.</p>\n";
  }
  body += PerViewRmsFigure(residuals);
  if (!result.report.has_value()) {
    body += "<h3>Over the image and their distribution</h3>\n" +
            NotAvailable(
                "per-corner residuals: the result has no report "
                "section");
    return Section("residuals", "Residuals", body);
  }
  const ReportData& r = *result.report;
  if (r.cameras.empty()) {
    body += "<h3>Over the image</h3>\n" +
            CoverageFigure(r.corners, r.camera.camera.width,
                           r.camera.camera.height);
  }
  // A camera rig: each camera's corners (ids "<sample>/<camera>") over its
  // own image.
  for (const auto& [id, model] : r.cameras) {
    std::vector<CornerResidual> own;
    const std::string suffix = "/" + id;
    for (const CornerResidual& c : r.corners) {
      if (c.sample_id.size() > suffix.size() &&
          c.sample_id.compare(c.sample_id.size() - suffix.size(),
                              suffix.size(), suffix) == 0) {
        own.push_back(c);
      }
    }
    body += "<h3>Over the image of camera " + Escape(id) + "</h3>\n" +
            CoverageFigure(own, model.width, model.height);
  }
  double sigma = 0.0;
  std::string source;
  if (result.uncertainty.has_value() && result.uncertainty->sigma_px > 0.0) {
    sigma = result.uncertainty->sigma_px;
    source = "σ̂ of the fit";
  } else {
    // Without a covariance: the per-axis RMS of the kept residuals.
    std::vector<double> magnitudes;
    for (const CornerResidual& c : r.corners) {
      if (c.kept) magnitudes.push_back(std::hypot(c.du, c.dv));
    }
    sigma = Rms(magnitudes) / std::sqrt(2.0);
    source = "estimated from the kept residuals; the result has no σ̂";
  }
  body += "<h3>Distribution</h3>\n" + HistogramFigure(r.corners, sigma, source);
  return Section("residuals", "Residuals", body);
}

std::string MotionSection(const CalibrationResult& result) {
  const ClosedFormDiagnostics& d = result.closed_form.diagnostics;
  std::string body;
  if (!result.report.has_value()) {
    body += "<p>Closed form <code>" + Escape(result.closed_form.method) +
            "</code>: status " + Escape(d.status) + ", gap " + Ratio(d.gap) +
            ", ρ " + Ratio(d.rho) + ".</p>\n";
    if (!d.message.empty()) body += "<p>" + Escape(d.message) + "</p>\n";
    body += NotAvailable(
        "the rotation axes of the motions: the result has "
        "no report section");
    return Section("motion", "Motion diversity", body);
  }
  const MotionDiversity& m = result.report->motion;
  body += "<p>Closed form <code>" + Escape(result.closed_form.method) +
          "</code>: status <b>" + Escape(d.status) + "</b>; gap " +
          Ratio(m.gap) + " and ρ " + Ratio(m.rho) +
          ". With s₁ ≥ s₂ the largest singular values of the rotation "
          "system of n motions, gap = (s₁ − s₂)/n and ρ = (s₁ − s₂)/(n − s₁) "
          "(the gap against the rotation noise): a gap near 0 or a small ρ "
          "means the motions leave the rotation weakly determined.</p>\n";
  const Eigen::Vector3d w = m.weakest_axis_camera.normalized();
  body += "<p>Least-excited direction in the camera frame: (" +
          Signed(w.x(), 3) + ", " + Signed(w.y(), 3) + ", " + Signed(w.z(), 3) +
          "), with " + Fixed(100.0 * m.weakest_axis_share, 1) +
          "% of the rotation energy.</p>\n";
  if (m.advice.empty()) {
    body +=
        "<p><b>Advice:</b> none — the motion excites every "
        "direction.</p>\n";
  } else {
    body += "<p><b>Advice:</b> " + Escape(m.advice) + "</p>\n";
  }
  body += MotionFigure(m, result.setup);
  return Section("motion", "Motion diversity", body);
}

std::string LeaveOneOutSection(const CalibrationResult& result) {
  if (!result.report.has_value()) {
    return Section("leave-one-out",
                   "Leave-one-view-out",
                   NotAvailable("the result has no report section"));
  }
  std::vector<LeaveOneOutRow> rows, pose_rows;
  for (const LeaveOneOutRow& r : result.report->leave_one_out) {
    (r.pose ? pose_rows : rows).push_back(r);
  }
  // A camera rig holds out a robot pose (sample) with all its views.
  const bool rig = result.rig.has_value();
  std::string body;
  if (!rows.empty() || pose_rows.empty()) {
    body += LeaveOneOutFigure(rows, rig);
  }
  if (!rows.empty()) {
    std::vector<std::vector<std::string>> table;
    for (const LeaveOneOutRow& r : rows) {
      table.push_back({Escape(r.id),
                       Px(r.closed_form_rms_px),
                       r.refined_rms_px >= 0.0 ? Px(r.refined_rms_px) : "—"});
    }
    body +=
        "<details><summary>the numbers</summary>\n" +
        Table({rig ? "held-out robot pose / camera" : "held-out view",
               "closed form (px)", "refined (px)"},
              table) +
        "</details>\n";
  }
  if (!pose_rows.empty()) {
    // Pose-only samples: the held-out pose's residual in its own units.
    const auto value = [](double v, bool deg) {
      return v >= 0.0 ? (deg ? Deg(v) : Mm(v)) : std::string("—");
    };
    std::vector<std::vector<std::string>> table;
    for (const LeaveOneOutRow& r : pose_rows) {
      table.push_back({Escape(r.id), value(r.closed_form_rot_deg, true),
                       value(r.closed_form_trans_mm, false),
                       value(r.refined_rot_deg, true),
                       value(r.refined_trans_mm, false)});
    }
    body += "<p>Pose-only samples: each held out in turn, the residual of "
            "its measured camera_from_target against the pose predicted "
            "from the others' solution (rotation angle, translation "
            "length).</p>\n" +
            Table({"held-out sample", "closed form (deg)",
                   "closed form (mm)", "refined (deg)", "refined (mm)"},
                  table);
  }
  return Section("leave-one-out",
                 rig ? "Leave-one-robot-pose-out" : "Leave-one-view-out",
                 body);
}

}  // namespace report_html

std::string RobotErrorSentence(const CalibrationResult& result) {
  if (!result.noise.has_value() || result.noise->model == "none") return "";
  double rotation = -1.0, translation = -1.0, joints = -1.0;
  for (const ResultNoiseComponent& c : result.noise->components) {
    if (!c.estimated) continue;
    if (c.name == "robot.rotation" && c.unit == "deg") rotation = c.sigma;
    if (c.name == "robot.translation" && c.unit == "mm") translation = c.sigma;
    if (c.name.rfind("robot.joint", 0) == 0 && c.unit == "deg") {
      joints = std::max(joints, c.sigma);  // the revolute joints' sigma
    }
  }
  const bool suspect = CameraModelSuspect(result);
  bool implausible = false;
  if (result.report.has_value()) {
    for (const QaCheck& c : result.report->qa.checks) {
      implausible |= c.name == kPlausibleRobotNoiseCheck && c.applies &&
                     !c.pass;
    }
  }
  const std::string tail =
      implausible
          ? std::string(": more than any robot scatters, so not the "
                        "robot: the data's conventions (inverted poses, a "
                        "length unit, the setup; handeye diagnose tells) or "
                        "the camera model are the likelier cause")
      : suspect ? ", but the camera model has no lens distortion, and " +
                    result.report->camera.distortion_check +
                    ": an unmodelled distortion, not the robot, is the "
                    "likelier cause (omit the intrinsics so that calibrate "
                    "fits them with distortion from the views)"
              : std::string(": that, not the camera, limits this calibration");
  const std::string head =
      suspect || implausible ? "the residuals look like " : "";
  if (rotation >= 0.0 && translation >= 0.0) {
    return head +
           (suspect || implausible ? "a scatter of the robot's poses by about "
                    : "the robot's poses scatter by about ") +
           report_html::General(rotation, 2) + "° / " +
           report_html::General(translation, 2) + " mm" + tail;
  }
  if (joints >= 0.0) {
    return head +
           (suspect || implausible ? "a scatter of the robot's joints by about "
                    : "the robot's joints scatter by about ") +
           report_html::General(joints, 2) + "°" + tail;
  }
  return "";
}

bool CameraModelSuspect(const CalibrationResult& result) {
  return result.report.has_value() && result.report->camera.distortion_suspect;
}

namespace report_html {

std::string CorrectionsSection(const CalibrationResult& result) {
  const char* kTitle = "Per-view robot corrections";
  if (!result.report.has_value()) {
    return Section("corrections",
                   kTitle,
                   NotAvailable("the result has no report section"));
  }
  const std::vector<ViewCorrection>& c = result.report->corrections;
  if (c.empty()) {
    return Section("corrections",
                   kTitle,
                   NotAvailable("the run estimated no per-view corrections "
                                "of the robot measurement (see "
                                "--joint_sigma_deg / --pose_sigma_deg)"));
  }
  // Against the estimated sigma of the robot pose (per axis): a correction's
  // norm over three axes is about sqrt(3) sigma.
  double rotation_sigma = 0.0, translation_sigma = 0.0;
  if (result.noise.has_value() && result.noise->model == "pose") {
    for (const ResultNoiseComponent& n : result.noise->components) {
      if (n.name == "robot.rotation" && n.unit == "deg") {
        rotation_sigma = n.sigma;
      }
      if (n.name == "robot.translation" && n.unit == "mm") {
        translation_sigma = n.sigma;
      }
    }
  }
  const bool against = rotation_sigma > 0.0 && translation_sigma > 0.0;
  std::vector<std::vector<std::string>> rows;
  for (const ViewCorrection& v : c) {
    std::vector<std::string> row = {Escape(v.id), Deg(v.rotation_deg),
                                    Mm(v.translation_mm)};
    if (against) {
      row.push_back(
          General(v.rotation_deg / (std::sqrt(3.0) * rotation_sigma), 3));
      row.push_back(General(
          v.translation_mm / (std::sqrt(3.0) * translation_sigma), 3));
    }
    rows.push_back(row);
  }
  std::string body;
  const std::string sentence = RobotErrorSentence(result);
  if (!sentence.empty()) {
    body += "<p><b>" + Escape(sentence) + ".</b></p>\n";
  }
  if (against) {
    body += "<p>Estimated robot σ: " + Deg(rotation_sigma) + "° and " +
            Mm(translation_sigma) +
            " mm per axis; the last two columns give each correction over "
            "its expected size √3 σ (about 1 when the model holds, above 3 "
            "a view to look at).</p>\n";
  }
  if (!against && result.noise.has_value() &&
      result.noise->model == "joints") {
    for (const ResultNoiseComponent& n : result.noise->components) {
      if (n.name == "robot.joint1" && n.unit == "deg") {
        body += "<p>Estimated joint σ: " + Deg(n.sigma) +
                "° per joint; the bars are the change of the flange pose "
                "the joint corrections make.</p>\n";
      }
    }
  }
  body += against ? CorrectionsFigure(c, std::sqrt(3.0) * rotation_sigma,
                                      std::sqrt(3.0) * translation_sigma)
                  : CorrectionsFigure(c);
  body += "<details><summary>the numbers</summary>\n" +
          (against ? Table({"view", "rotation (deg)", "translation (mm)",
                            "rotation / √3σ", "translation / √3σ"},
                           rows)
                   : Table({"view", "rotation (deg)", "translation (mm)"},
                           rows)) +
          "</details>\n";
  return Section("corrections", kTitle, body);
}

}  // namespace report_html
}  // namespace handeye
