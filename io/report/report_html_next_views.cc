// The "next views" section of the QA report: when the verdict fails on a
// standard deviation, the robot poses that would most help and how far each
// is predicted to bring the largest standard deviations.
#include <string>
#include <vector>

#include "core/rotation.h"
#include "io/report/internal/report_html_sections.h"
#include "io/report/internal/report_html_util.h"

namespace handeye {
namespace report_html {
namespace {

constexpr double kMmPerM = 1000.0;
constexpr double kDegPerRad = 180.0 / M_PI;

std::string Triple(const Eigen::Vector3d& v, int decimals) {
  return Fixed(v.x(), decimals) + ", " + Fixed(v.y(), decimals) + ", " +
         Fixed(v.z(), decimals);
}

}  // namespace

std::string NextViewsSection(const CalibrationResult& result) {
  const char* kTitle = "Next views to collect";
  if (!result.report.has_value()) {
    return Section("next-views", kTitle,
                   NotAvailable("the result has no report section"));
  }
  const NextViews& next = result.report->next_views;
  if (!next.present) {
    return Section("next-views", kTitle,
                   "<p>None needed: the QA verdict does not fail on a "
                   "standard deviation.</p>\n");
  }
  std::string body =
      "<p>The QA verdict fails on a standard deviation. These robot poses "
      "would most reduce the largest standard deviations of the two "
      "unknowns (predicted from the Fisher information at the current "
      "estimate, each row after adding it and the rows above). Now: "
      "rotation " + Deg(next.current_max_rotation_std_deg) +
      " deg, translation " + Mm(next.current_max_translation_std_mm) +
      " mm.</p>\n";
  if (!next.candidates.empty()) {
    body += "<p>Candidates: " + Escape(next.candidates) + ".</p>\n";
  }
  if (!next.views.empty()) {
    std::vector<std::vector<std::string>> rows;
    for (const SuggestedView& v : next.views) {
      const Eigen::Vector3d t_mm = v.base_from_flange.translation * kMmPerM;
      const Eigen::Vector3d rotvec_deg =
          LogSO3(v.base_from_flange.RotationMatrix()) * kDegPerRad;
      std::string joints = "—";
      if (!v.joints.empty()) {
        joints.clear();
        for (size_t i = 0; i < v.joints.size(); ++i) {
          joints += (i > 0 ? ", " : "") + Fixed(v.joints[i] * kDegPerRad, 2);
        }
      }
      rows.push_back({Escape(v.id), Triple(t_mm, 1), Triple(rotvec_deg, 2),
                      joints, std::to_string(v.corners),
                      Deg(v.max_rotation_std_deg),
                      Mm(v.max_translation_std_mm)});
    }
    body += Table({"pose", "base_from_flange t (mm)",
                   "base_from_flange rotation vector (deg)", "joints (deg)",
                   "corners", "largest rotation σ after (deg)",
                   "largest translation σ after (mm)"},
                  rows);
  }
  for (const std::string& note : next.notes) {
    body += "<p>Note: " + Escape(note) + "</p>\n";
  }
  return Section("next-views", kTitle, body);
}

}  // namespace report_html
}  // namespace handeye
