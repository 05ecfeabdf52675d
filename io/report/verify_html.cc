#include "io/report/verify_html.h"

#include "io/formats/atomic_file.h"
#include "io/report/internal/report_html_sections.h"
#include "io/report/internal/report_html_util.h"

namespace handeye {

using report_html::Deg;
using report_html::Escape;
using report_html::General;
using report_html::Mm;
using report_html::Px;
using report_html::Section;
using report_html::Table;

namespace {

constexpr char kStyle[] = R"css(
body{font:15px/1.45 system-ui,sans-serif;margin:2em auto;max-width:70em;
color:#222;padding:0 1em}
h1{font-size:1.5em}h2{font-size:1.15em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.5em 0}
td,th{padding:.2em .6em;border-bottom:1px solid #e4e4e4;text-align:left}
td.num{text-align:right;font-variant-numeric:tabular-nums}
.verdict{font-size:1.3em;font-weight:bold;padding:.4em .8em;display:inline-block}
.ok{background:#d8f0d8}.bad{background:#f6d5d5}
code{font-size:.9em}
)css";

std::string DisplacementTable(const VerifyFile& f) {
  std::vector<std::vector<std::string>> rows;
  for (const VerifyDisplacement& d : f.displacements) {
    rows.push_back({Escape(d.name), Deg(d.rotation_deg) + " ± " +
                                        Deg(d.rotation_std_deg),
                    Mm(d.translation_mm) + " ± " + Mm(d.translation_std_mm),
                    Mm(d.delta[3] * 1e3) + " / " + Mm(d.delta[4] * 1e3) +
                        " / " + Mm(d.delta[5] * 1e3),
                    General(d.p_value, 3)});
  }
  return Table({"unknown", "rotation (deg)", "translation (mm)",
                "Δt x / y / z (mm)", "p-value"},
               rows);
}

std::string ViewsTable(const VerifyFile& f) {
  std::vector<std::vector<std::string>> rows;
  for (const VerifyViewRow& v : f.views) {
    if (v.status != "used") {
      rows.push_back({Escape(v.id), Escape(v.status + ": " + v.reason), "",
                      ""});
      continue;
    }
    rows.push_back({Escape(v.id),
                    v.pose ? Deg(v.rot_deg) + " deg, " + Mm(v.trans_mm) + " mm"
                           : Px(v.rms_px) + " px",
                    std::to_string(v.dof), General(v.p_value, 3)});
  }
  return Table({"view", "residual at the stored answer", "dof", "p-value"},
               rows);
}

}  // namespace

std::string RenderVerifyHtml(const VerifyFile& f) {
  std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">"
      "\n<title>handeye verify: " +
      std::string(f.moved ? "moved" : "consistent") + "</title>\n<style>" +
      kStyle + "</style>\n</head>\n<body>\n<h1>Has the camera moved?</h1>\n";
  page += "<p>Stored result <code>" + Escape(f.result_path) +
          "</code>, new views <code>" + Escape(f.dataset_path) + "</code> (" +
          std::to_string(f.views_used) + " used; noise model " +
          Escape(f.noise_model) + ", pixel σ " + Px(f.sigma_px) +
          " px).</p>\n";
  std::string verdict =
      "<p class=\"verdict " + std::string(f.moved ? "bad" : "ok") + "\">" +
      (f.moved ? "MOVED" : "consistent") + "</p>\n<p>The new views' fit "
      "minus the stored answer, tested with both covariances: χ² " +
      General(f.chi2, 4) + " on " + std::to_string(f.dof) +
      " degrees of freedom, p = " + General(f.p_value, 3) +
      " (moved when p &lt; " + General(f.threshold, 3) + ").";
  if (f.moved) {
    verdict += " The larger move: <b>" + Escape(f.moved_transform.name) +
               "</b>, " + Deg(f.moved_transform.rotation_deg) + " ± " +
               Deg(f.moved_transform.rotation_std_deg) + " deg and " +
               Mm(f.moved_transform.translation_mm) + " ± " +
               Mm(f.moved_transform.translation_std_mm) + " mm.";
  }
  page += Section("verdict", "Verdict", verdict + "</p>\n");
  page += Section("displacement", "Displacement (new − stored)",
                  DisplacementTable(f));
  page += Section(
      "views", "Views",
      "<p>Each view's residuals at the stored answer, with the stored "
      "uncertainty and noise model propagated (a view with a tiny p-value "
      "does not fit the stored calibration). All views together: χ² " +
          General(f.residual_chi2, 5) + " on " +
          std::to_string(f.residual_dof) + " dof, p = " +
          General(f.residual_p_value, 3) + ".</p>\n" + ViewsTable(f));
  if (!f.points.empty()) {
    page += Section("points", "Working points",
                    "<p>At the stored answer: base-frame position, 3σ "
                    "semi-axes, and how far the new fit moves each point."
                    "</p>\n" +
                        report_html::WorkingPointsTable(f.points));
  }
  for (const std::string& n : f.notes) page += "<p>" + Escape(n) + "</p>\n";
  return page + "</body>\n</html>\n";
}

bool WriteVerifyHtml(const VerifyFile& file, const std::string& path,
                     std::string* error) {
  return WriteFileAtomically(path, RenderVerifyHtml(file), error);
}

}  // namespace handeye
