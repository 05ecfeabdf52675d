// The QA page of a camera rig (formats.md "Several cameras"): one section
// per camera (its unknown ± σ, its views' residuals), the shared unknown,
// then the rig: the camera-to-camera transforms ± σ and their correlation
// with the shared unknown, and the exports of every transform.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "core/statistics.h"
#include "io/report/internal/report_html_sections.h"
#include "io/report/internal/report_html_util.h"

namespace handeye {
namespace report_html {
namespace {

std::string Suffix(const std::string& name) {
  const size_t at = name.find("_from_");
  return at == std::string::npos ? name : name.substr(at + 6);
}

// The largest |correlation| of any row of `a` with any row of `b`.
double LargestCorrelation(const Uncertainty& u, const std::string& a,
                          const std::string& b) {
  double best = 0.0;
  const Eigen::MatrixXd& c = u.covariance;
  for (size_t i = 0; i < u.covariance_labels.size(); ++i) {
    if (u.covariance_labels[i].rfind(a + ".", 0) != 0) continue;
    for (size_t j = 0; j < u.covariance_labels.size(); ++j) {
      if (u.covariance_labels[j].rfind(b + ".", 0) != 0) continue;
      const double s = std::sqrt(c(i, i) * c(j, j));
      if (s > 0.0) best = std::max(best, std::abs(c(i, j)) / s);
    }
  }
  return best;
}

std::string CameraSectionOf(const CalibrationResult& result,
                            const NamedTransform& unknown) {
  const std::string id = Suffix(unknown.name);
  std::string body = NamedTransformTable(result, unknown.name, unknown.pose);
  std::vector<std::vector<std::string>> rows;
  std::vector<double> rms;
  for (const ResultSampleResidual& s : result.residuals.samples) {
    const size_t slash = s.id.rfind('/');
    if (slash == std::string::npos || s.id.substr(slash + 1) != id) continue;
    rows.push_back({Escape(s.id.substr(0, slash)), Px(s.rms_px),
                    std::to_string(s.corners), Escape(s.status)});
    if (s.status == "used") rms.push_back(s.rms_px);
  }
  if (rows.empty()) {
    body += NotAvailable("per-view residuals: the result has none");
  } else {
    body += "<p>" + std::to_string(rms.size()) + " views used; median view " +
            "RMS " + Px(rms.empty() ? 0.0 : Median(rms)) + " px.</p>\n";
    body += "<details><summary>per view</summary>\n" +
            Table({"sample", "RMS px", "corners", "status"}, rows) +
            "</details>\n";
  }
  return Section("camera-" + id, "Camera " + id, body);
}

}  // namespace

std::string RigNavigation(const CalibrationResult& result) {
  const RigSolution& rig = *result.rig;
  const std::vector<NamedTransform>& answer =
      rig.refined.empty() ? rig.closed_form : rig.refined;
  std::string nav =
      "<nav><a href=\"#verdict\">verdict</a><a href=\"#setup\">setup</a>"
      "<a href=\"#data\">data</a><a href=\"#target\">target</a>"
      "<a href=\"#rig-answer\">answer</a>";
  for (size_t k = 0; k + 1 < answer.size(); ++k) {
    const std::string id = Suffix(answer[k].name);
    nav += "<a href=\"#camera-" + Escape(id) + "\">camera " + Escape(id) +
           "</a>";
  }
  nav +=
      "<a href=\"#shared\">shared</a><a href=\"#rig\">rig</a>"
      "<a href=\"#exports\">exports</a>"
      "<a href=\"#uncertainty\">uncertainty</a>"
      "<a href=\"#residuals\">residuals</a>"
      "<a href=\"#leave-one-out\">leave-one-out</a></nav>\n";
  return nav;
}

std::string RigSections(const CalibrationResult& result) {
  const RigSolution& rig = *result.rig;
  const std::vector<NamedTransform>& answer =
      rig.refined.empty() ? rig.closed_form : rig.refined;
  std::string page;
  std::string intro =
      "<p>" + std::to_string(answer.size() - 1) + " cameras, " +
      (rig.refined.empty()
           ? std::string("closed form per camera (the refinement was off)")
           : "one joint refinement of every camera and the shared unknown") +
      (result.uncertainty.has_value()
           ? "; σ scaled by the measured residual (σ̂ = " +
                 Px(result.uncertainty->sigma_px) + " px per image axis)"
           : std::string()) +
      ". Residual RMS " + Px(result.residuals.rms_px) + " px, median " +
      Px(result.residuals.median_px) + " px, p95 " +
      Px(result.residuals.p95_px) + " px.</p>\n";
  page += Section("rig-answer", "Answer", intro);
  for (size_t k = 0; k + 1 < answer.size(); ++k) {
    page += CameraSectionOf(result, answer[k]);
  }
  const NamedTransform& shared = answer.back();
  page += Section("shared", "Shared: " + shared.name,
                  NamedTransformTable(result, shared.name, shared.pose));
  std::string body;
  if (rig.derived.empty()) {
    body += NotAvailable("camera-to-camera transforms: a rig of one camera "
                         "or no refinement");
  } else {
    std::vector<std::vector<std::string>> rows;
    for (const NamedTransform& d : rig.derived) {
      rows.push_back(
          {"<code>" + Escape(d.name) + "</code>",
           Mm(1e3 * d.pose.translation.norm()),
           Deg(RotationAngle(d.pose.RotationMatrix()) * 180.0 / M_PI),
           result.uncertainty.has_value()
               ? Fixed(LargestCorrelation(*result.uncertainty, d.name,
                                          shared.name),
                       2)
               : "—"});
    }
    body += "<p>Camera-to-camera transforms (σ propagated from the joint "
            "covariance) and the largest |correlation| of any of their "
            "components with <code>" +
            Escape(shared.name) + "</code>.</p>\n";
    body += Table({"transform", "baseline mm", "rotation deg",
                   "|ρ| with shared"},
                  rows);
    body += "<div class=\"two\">";
    for (const NamedTransform& d : rig.derived) {
      body += "<div>\n" + NamedTransformTable(result, d.name, d.pose) +
              "</div>\n";
    }
    body += "</div>\n";
  }
  page += Section("rig", "Rig", body);
  std::string exports =
      "<p>Ready to paste, every transform of the rig (ROS static transforms "
      "with parent and child frames named after the cameras).</p>\n";
  for (const NamedTransform& t : answer) {
    exports += NamedTransformExports(result, t.name, t.pose);
  }
  for (const NamedTransform& t : rig.derived) {
    exports += NamedTransformExports(result, t.name, t.pose);
  }
  page += Section("exports", "Exports", exports);
  return page;
}

}  // namespace report_html
}  // namespace handeye
