// The QA report page: its frame (style, title, contents, sign-off) and the
// first sections (verdict, setup, data, camera, target). The other sections
// are in io/report/report_html_answer.cc and io/report/report_html_sections.cc.
#include "io/report/report_html.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/statistics.h"
#include "io/formats/atomic_file.h"
#include "io/report/internal/report_html_sections.h"
#include "io/report/internal/report_html_util.h"

namespace handeye {
namespace report_html {
namespace {

// The camera model as the report names it.
std::string CameraModelDescription(CameraModelType model) {
  switch (model) {
    case CameraModelType::kPinhole:
      return "pinhole (no distortion)";
    case CameraModelType::kOpenCv:
      return "opencv (radial-tangential distortion)";
    case CameraModelType::kKannalaBrandt:
      return "kannala_brandt (equidistant fisheye, k1..k4)";
    case CameraModelType::kDoubleSphere:
      return "double_sphere (xi, alpha)";
    case CameraModelType::kEucm:
      return "eucm (enhanced unified, alpha, beta)";
    case CameraModelType::kMei:
      return "mei (unified + radial-tangential, xi, k1, k2, p1, p2)";
  }
  return CameraModelName(model);
}

// Inline only: the page must render the same with no network.
constexpr char kStyle[] = R"css(
body { font-family: "DejaVu Sans", "Liberation Sans", Arial, sans-serif;
       color: #1d1d1d; margin: 0 auto; padding: 16px 28px 40px;
       max-width: 1120px; font-size: 14px; line-height: 1.4; }
h1 { font-size: 24px; margin: 8px 0 2px; }
h2 { font-size: 19px; border-bottom: 2px solid #3b6fb6; padding-bottom: 3px;
     margin: 30px 0 10px; }
h3 { font-size: 15px; margin: 16px 0 6px; }
.sub { color: #555; margin: 0 0 12px; }
nav { font-size: 13px; margin: 8px 0 4px; }
nav a { margin-right: 10px; color: #3b6fb6; text-decoration: none; }
table { border-collapse: collapse; margin: 6px 0 10px; }
th, td { border: 1px solid #c8c8c8; padding: 3px 8px; text-align: left;
         vertical-align: top; }
th { background: #eef2f8; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums;
         white-space: nowrap; }
td.pass { color: #1a7f37; font-weight: 700; }
td.fail { color: #c62828; font-weight: 700; }
code, pre { font-family: "DejaVu Sans Mono", "Liberation Mono", monospace; }
pre { background: #f5f5f5; border: 1px solid #d8d8d8; padding: 8px 10px;
      font-size: 12.5px; margin: 4px 0 10px; white-space: pre-wrap;
      overflow-wrap: anywhere; }
.verdict { border-radius: 6px; padding: 10px 18px 6px; margin: 12px 0 8px; }
.verdict h2 { border: none; margin: 0; }
.verdict .banner { font-size: 34px; font-weight: 800; letter-spacing: 2px; }
.verdict.pass { background: #e7f5ea; border: 3px solid #1a7f37; }
.verdict.pass .banner { color: #1a7f37; }
.verdict.fail { background: #fdecea; border: 3px solid #c62828; }
.verdict.fail .banner { color: #c62828; }
.verdict.none { background: #f3f3f3; border: 3px solid #777; }
.verdict.none .banner { color: #555; }
.na { color: #8a5a00; background: #fff7e0; border-left: 4px solid #e0a800;
      padding: 4px 10px; margin: 6px 0; }
.two { display: flex; flex-wrap: wrap; gap: 24px; }
.two > div { flex: 1 1 440px; min-width: 0; }
.panels { display: flex; flex-wrap: wrap; gap: 4px; }
figure { margin: 10px 0 18px; }
figcaption { font-size: 13px; color: #333; max-width: 1000px;
             margin-top: 2px; }
svg { max-width: 100%; height: auto; font-family: "DejaVu Sans", Arial,
      sans-serif; }
svg .tick { font-size: 11px; fill: #333; }
svg .axis-title { font-size: 13px; fill: #111; }
svg .legend { font-size: 12px; fill: #222; }
svg .cell { font-size: 9px; }
svg .halo { paint-order: stroke; stroke: #fff; stroke-width: 3px; }
.signoff td { height: 28px; min-width: 260px; }
@media print { h2 { break-after: avoid; } figure { break-inside: avoid; } }
)css";

std::string Row2(const std::string& key, const std::string& value) {
  return "<tr><th>" + key + "</th><td>" + value + "</td></tr>\n";
}

std::string CodeText(const std::string& text) {
  return "<code>" + Escape(text) + "</code>";
}

}  // namespace

std::string Section(const std::string& id,
                    const std::string& title,
                    const std::string& body) {
  return "<section id=\"" + id + "\">\n<h2>" + Escape(title) + "</h2>\n" +
         body + "</section>\n";
}

std::string VerdictSection(const CalibrationResult& result) {
  if (!result.report.has_value()) {
    return "<section id=\"verdict\" class=\"verdict none\">\n"
           "<div class=\"banner\">NO VERDICT</div>\n" +
           NotAvailable(
               "the result has no report section, so no QA checks "
               "were recorded; rerun `handeye calibrate`") +
           "</section>\n";
  }
  const QaVerdict& qa = result.report->qa;
  const bool pass = qa.pass;
  std::string body = std::string("<div class=\"banner\">") +
                     (pass ? "PASS" : "FAIL") + "</div>\n";
  if (!qa.summary.empty()) body += "<p>" + Escape(qa.summary) + "</p>\n";
  if (qa.checks.empty()) {
    body += NotAvailable("no QA checks were run");
  } else {
    bool notes = false;
    for (const QaCheck& c : qa.checks) notes |= !c.note.empty();
    body +=
        "<table class=\"qa\">\n<thead><tr><th>check</th><th>value</th>"
        "<th>limit</th><th>unit</th><th>result</th>" +
        std::string(notes ? "<th>note</th>" : "") + "</tr></thead>\n<tbody>\n";
    for (const QaCheck& c : qa.checks) {
      body += "<tr><td>" + Escape(c.name) + "</td><td class=\"num\">" +
              FormatInUnit(c.value, c.unit) + "</td><td class=\"num\">" +
              FormatInUnit(c.limit, c.unit) + "</td><td>" + Escape(c.unit) +
              "</td>" +
              (!c.applies ? "<td class=\"na\">n/a</td>"
               : c.pass   ? "<td class=\"pass\">PASS</td>"
                          : "<td class=\"fail\">FAIL</td>") +
              (notes ? "<td>" + Escape(c.note) + "</td>" : "") + "</tr>\n";
    }
    body += "</tbody></table>\n";
  }
  return std::string("<section id=\"verdict\" class=\"verdict ") +
         (pass ? "pass" : "fail") + "\">\n<h2>QA verdict</h2>\n" + body +
         "</section>\n";
}

std::string SetupSection(const CalibrationResult& result) {
  const bool in_hand = result.setup == Setup::kEyeInHand;
  const std::string robot_side = RobotSideName(result.setup);
  const std::string world_side = WorldSideName(result.setup);
  std::string body = "<table>\n";
  body += Row2("setup",
               CodeText(SetupName(result.setup)) +
                   (in_hand ? " — the camera is on the robot's "
                              "flange, the target fixed in the cell"
                            : " — the camera is fixed in the cell, "
                              "the target on the robot's flange"));
  if (result.rig.has_value()) {
    // A camera rig: one unknown per camera and the shared one.
    const std::vector<NamedTransform>& unknowns = result.rig->closed_form;
    for (size_t k = 0; k + 1 < unknowns.size(); ++k) {
      const std::string& name = unknowns[k].name;
      const std::string id = name.substr(name.find("_from_") + 6);
      body += Row2("camera " + Escape(id),
                   CodeText(name) + (in_hand ? ": the camera's pose in the "
                                               "flange frame"
                                             : ": the camera's pose in the "
                                               "robot base frame"));
    }
    if (!unknowns.empty()) {
      body += Row2("shared unknown",
                   CodeText(unknowns.back().name) +
                       (in_hand ? ": the target's pose in the robot base "
                                  "frame, seen by every camera"
                                : ": the target's pose in the flange frame, "
                                  "seen by every camera"));
    }
    body += Row2("derived",
                 "<code>&lt;a&gt;_from_&lt;b&gt;</code>: camera b's pose in "
                 "camera a's frame, for each pair, its σ propagated from the "
                 "joint covariance");
  } else {
    body += Row2("unknown on the robot",
                 CodeText(robot_side) +
                     (in_hand ? ": the camera's pose in the flange frame"
                              : ": the target's pose in the flange frame"));
    body += Row2("unknown in the world",
                 CodeText(world_side) +
                     (in_hand ? ": the target's pose in the robot base frame"
                              : ": the camera's pose in the robot base "
                                "frame"));
  }
  body += Row2("frames",
               "<code>base</code> (robot base), <code>flange</code>, "
               "<code>camera</code> (x right, y down, z along the optical "
               "axis), <code>target</code> (the board; z = 0 on its "
               "surface). <code>b_from_a</code> maps points from frame a "
               "into frame b.");
  body += Row2("dataset",
               CodeText(result.dataset_path.empty() ? std::string("(built in)")
                                                    : result.dataset_path));
  if (!result.dataset_sha256.empty()) {
    body += Row2("dataset SHA-256", CodeText(result.dataset_sha256));
  }
  if (result.report.has_value() &&
      !result.report->dataset_description.empty()) {
    body += Row2("description", Escape(result.report->dataset_description));
  }
  body += "</table>\n";
  return Section("setup", "Setup", body);
}

std::string DataSection(const CalibrationResult& result) {
  const std::vector<ResultSampleResidual>& samples = result.residuals.samples;
  int used = 0, corners = 0;
  std::vector<std::vector<std::string>> aside;
  for (const ResultSampleResidual& s : samples) {
    if (s.status == "used") {
      ++used;
      corners += s.corners;
      continue;
    }
    aside.push_back(
        {Escape(s.id),
         Escape(s.status),
         std::to_string(s.corners),
         s.rms_px > 0.0 ? Px(s.rms_px) : "—",
         s.reason.empty() ? "(no reason given)" : Escape(s.reason)});
  }
  int total = static_cast<int>(samples.size());
  if (result.report.has_value() && result.report->views_total > 0) {
    total = result.report->views_total;
  }
  std::string body;
  if (samples.empty()) {
    body += NotAvailable("the result lists no views");
    return Section("data", "Data", body);
  }
  double median = result.residuals.median_px;
  double p95 = result.residuals.p95_px;
  std::string derived;
  if (median == 0.0 && p95 == 0.0 && result.report.has_value()) {
    // The result left them out: the kept corners' residual magnitudes.
    std::vector<double> m;
    for (const CornerResidual& c : result.report->corners) {
      if (c.kept) m.push_back(std::hypot(c.du, c.dv));
    }
    if (!m.empty()) {
      median = Median(m);
      p95 = Quantile(m, 0.95);
      derived = " (median and percentile from the report's kept corners)";
    }
  }
  body += "<p><b>" + std::to_string(used) + " of " + std::to_string(total) +
          " views used</b> (" + std::to_string(corners) +
          " corners in the used views); " + std::to_string(aside.size()) +
          " set aside. " +
          (PoseOnlyResidualText(result).empty()
               ? "Reprojection residual over the used views: RMS " +
                     Px(result.residuals.rms_px) + " px, median " +
                     Px(median) + " px, 95th percentile " + Px(p95) + " px" +
                     derived
               : "Pose-only samples, no reprojection: the pose residual " +
                     PoseOnlyResidualText(result)) +
          ".</p>\n";
  if (aside.empty()) {
    body += "<p>No view was set aside.</p>\n";
  } else {
    body += "<h3>Views set aside</h3>\n" +
            Table({"view", "status", "corners", "RMS (px)", "reason"}, aside);
  }
  return Section("data", "Data", body);
}

std::string CameraSection(const CalibrationResult& result) {
  if (!result.report.has_value()) {
    return Section("camera",
                   "Camera",
                   NotAvailable("the result has no report section (the "
                                "camera used is not recorded in it)"));
  }
  const ReportCamera& rc = result.report->camera;
  const CameraModel& cam = rc.camera;
  std::string source = Escape(rc.source);
  if (rc.source == "dataset") source += " (given in the dataset)";
  if (rc.source == "calibrated") {
    source += " (calibrated from the dataset's own views by this run)";
  }
  if (rc.source == "refined") {
    source += " (refined jointly with the hand-eye transforms)";
  }
  std::string body = "<table>\n";
  body += Row2("intrinsics from", source);
  body += Row2("model", CameraModelDescription(cam.model));
  body += Row2(
      "image size",
      cam.width > 0 && cam.height > 0
          ? std::to_string(cam.width) + " × " + std::to_string(cam.height) +
                " px"
          : std::string("not known (no images: pose-only samples)"));
  if (cam.HasIntrinsics()) {
    body += Row2("fx, fy (px)", Px(cam.fx) + ", " + Px(cam.fy));
    body += Row2("cx, cy (px)", Px(cam.cx) + ", " + Px(cam.cy));
  } else {
    body += Row2("intrinsics", "not recorded");
  }
  if (!cam.distortion.empty()) {
    const std::vector<std::string> names =
        DistortionNames(cam.model, cam.distortion.size());
    std::string d;
    for (size_t i = 0; i < names.size(); ++i) {
      d += (i ? ", " : "") + names[i] + " = " +
           General(cam.distortion[i], 6);
    }
    body += Row2("distortion", d);
  }
  if (result.refined.has_value() && result.refined->camera.has_value()) {
    const CameraModel& r = *result.refined->camera;
    body +=
        Row2("refined fx, fy, cx, cy (px)",
             Px(r.fx) + ", " + Px(r.fy) + ", " + Px(r.cx) + ", " + Px(r.cy));
  }
  body += "</table>\n";
  if (rc.source == "calibrated" || !rc.intrinsics.empty()) {
    body += "<p>Intrinsics calibration RMS: " + Px(rc.calibration_rms_px) +
            " px.</p>\n";
    if (rc.intrinsics.empty()) {
      body += NotAvailable("no per-parameter standard deviations recorded");
    } else {
      std::vector<std::vector<std::string>> rows;
      for (const IntrinsicUncertainty& p : rc.intrinsics) {
        const bool px =
            p.name.size() == 2 && (p.name[0] == 'f' || p.name[0] == 'c');
        rows.push_back({Escape(p.name),
                        px ? Px(p.value) : General(p.value, 6),
                        "±" + (px ? Px(p.stddev) : General(p.stddev, 3)),
                        px ? "px" : ""});
      }
      body += Table({"parameter", "value", "σ", "unit"}, rows);
    }
  }
  return Section("camera", "Camera", body);
}

std::string TargetSection(const CalibrationResult& result) {
  if (!result.report.has_value() || result.report->target_description.empty()) {
    return Section("target",
                   "Target",
                   NotAvailable("the result does not describe the target"));
  }
  return Section("target",
                 "Target",
                 "<p>" + Escape(result.report->target_description) + "</p>\n");
}

}  // namespace report_html

std::string RenderReportHtml(const CalibrationResult& result) {
  using namespace report_html;  // NOLINT(build/namespaces)
  std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, "
      "initial-scale=1\">\n<title>handeye calibration report — " +
      Escape(result.dataset_path.empty() ? std::string("built-in dataset")
                                         : result.dataset_path) +
      "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  std::string unknowns = Escape(RobotSideName(result.setup)) + " and " +
                         Escape(WorldSideName(result.setup));
  if (result.rig.has_value()) {
    // A camera rig: its own unknowns (tools/calib/calibrate_rig.h).
    unknowns.clear();
    for (const NamedTransform& t : result.rig->closed_form) {
      unknowns += (unknowns.empty() ? "" : ", ") + Escape(t.name);
    }
  }
  page += "<h1>Hand-eye calibration QA report</h1>\n<p class=\"sub\">" +
          Escape(SetupName(result.setup)) + " · " + unknowns + " · dataset " +
          Escape(result.dataset_path.empty() ? std::string("(built in)")
                                             : result.dataset_path) +
          "</p>\n";
  if (result.rig.has_value()) {
    // A camera rig: its own sections (report_html_rig.cc).
    page += RigNavigation(result);
  } else {
    page +=
        "<nav><a href=\"#verdict\">verdict</a><a href=\"#setup\">setup</a>"
        "<a href=\"#data\">data</a><a href=\"#camera\">camera</a>"
        "<a href=\"#target\">target</a><a href=\"#answer\">answer</a>"
        "<a href=\"#exports\">exports</a><a href=\"#methods\">methods</a>"
        "<a href=\"#uncertainty\">uncertainty</a>"
        "<a href=\"#residuals\">residuals</a><a href=\"#motion\">motion</a>"
        "<a href=\"#leave-one-out\">leave-one-out</a>"
        "<a href=\"#corrections\">robot corrections</a></nav>\n";
  }
  page += VerdictSection(result);
  page += SetupSection(result);
  page += DataSection(result);
  if (result.rig.has_value()) {
    // A camera rig: one section per camera, then the rig.
    page += TargetSection(result);
    page += RigSections(result);
  } else {
    page += CameraSection(result);
    page += TargetSection(result);
    page += AnswerSection(result);
    page += ExportsSection(result);
    page += MethodsSection(result);
  }
  page += UncertaintySection(result);
  page += WorkingPointsSection(result);
  page += NextViewsSection(result);
  page += ResidualsSection(result);
  if (!result.rig.has_value()) page += MotionSection(result);
  page += LeaveOneOutSection(result);
  if (!result.rig.has_value()) page += CorrectionsSection(result);
  page +=
      "<section id=\"signoff\">\n<h2>Sign-off</h2>\n<table class=\"signoff\">"
      "<tr><th>checked by</th><td></td></tr><tr><th>date</th><td></td></tr>"
      "<tr><th>signature</th><td></td></tr></table>\n</section>\n";
  page += "</body>\n</html>\n";
  return page;
}

bool WriteReportHtml(const CalibrationResult& result,
                     const std::string& path,
                     std::string* error) {
  return WriteFileAtomically(path, RenderReportHtml(result), error);
}

}  // namespace handeye
