// The working points and the prior of the QA page (calibrate --point_mm /
// --points, --prior), and the rows shared with the verify page.
#include "io/report/internal/report_html_sections.h"
#include "io/report/internal/report_html_util.h"

namespace handeye {
namespace report_html {

std::string Triple(const Eigen::Vector3d& v) {
  return Mm(v[0]) + " / " + Mm(v[1]) + " / " + Mm(v[2]);
}

std::string WorkingPointsTable(const std::vector<WorkingPoint>& points) {
  std::vector<std::vector<std::string>> rows;
  bool moved = false;
  for (const WorkingPoint& p : points) moved |= p.displacement_mm.has_value();
  for (const WorkingPoint& p : points) {
    std::vector<std::string> row = {
        Escape(p.name), Triple(p.in_camera * 1e3), Triple(p.in_base * 1e3),
        Triple(p.calibration_semi_axes_mm), Triple(p.robot_semi_axes_mm),
        Triple(p.total_semi_axes_mm), Escape(p.sample)};
    if (moved) {
      row.push_back(p.displacement_mm.has_value()
                        ? Mm(p.displacement_mm->norm()) + " ± " +
                              Mm(p.displacement_std_mm)
                        : "—");
    }
    rows.push_back(row);
  }
  std::vector<std::string> header = {
      "point", "camera frame (mm)", "base frame (mm)",
      "3σ calibration (mm)", "3σ robot (mm)", "3σ both (mm)",
      "robot pose of"};
  if (moved) header.push_back("moved by (mm)");
  return Table(header, rows);
}

std::string WorkingPointsSection(const CalibrationResult& result) {
  std::string body;
  if (result.updated_from.has_value()) {
    body += "<p>Updated from <code>" + Escape(result.updated_from->first) +
            "</code> (sha256 <code>" +
            Escape(result.updated_from->second.substr(0, 16)) +
            "…</code>): its answer and covariance were the prior of this "
            "fit.</p>\n";
  }
  if (!result.points.empty()) {
    body += "<p>Each point given in the camera frame, mapped into the base "
            "frame through the answer; the 3σ semi-axes of its error "
            "ellipsoid (largest first): the calibration's share from the "
            "answer's covariance, the robot's from the noise model's robot "
            "component at that sample's pose, and both.</p>\n" +
            WorkingPointsTable(result.points);
  }
  if (body.empty()) return "";
  return Section("points", "Working points", body);
}

}  // namespace report_html
}  // namespace handeye
