// The sections of the QA report page (io/report/report_html.h), top to bottom.
// Each returns one <section id="..."> element; a section whose data the
// result does not carry says "not available: why" inside it. Internal to
// io/report/report_html*.cc.
#ifndef HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_SECTIONS_H_
#define HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_SECTIONS_H_

#include <string>
#include <vector>

#include "io/formats/result_io.h"

namespace handeye {
namespace report_html {

// <section id="id"><h2>title</h2>body</section>; `title` is escaped.
std::string Section(const std::string& id,
                    const std::string& title,
                    const std::string& body);

// io/report/report_html.cc
std::string VerdictSection(const CalibrationResult& result);
std::string SetupSection(const CalibrationResult& result);
std::string DataSection(const CalibrationResult& result);
std::string CameraSection(const CalibrationResult& result);
std::string TargetSection(const CalibrationResult& result);

// io/report/report_html_points.cc: the working points and the prior (empty
// when the result has neither); the points' table, shared with the verify
// page; "a / b / c" in mm.
std::string WorkingPointsSection(const CalibrationResult& result);
std::string WorkingPointsTable(const std::vector<WorkingPoint>& points);
std::string Triple(const Eigen::Vector3d& v);

// io/report/report_html_answer.cc
std::string AnswerSection(const CalibrationResult& result);
std::string ExportsSection(const CalibrationResult& result);
std::string MethodsSection(const CalibrationResult& result);
// One transform's table (value and σ from uncertainty.parameters) and its
// ready-to-paste exports, for any frame name (the camera rig's).
std::string NamedTransformTable(const CalibrationResult& result,
                                const std::string& name, const Rigid3d& pose);
std::string NamedTransformExports(const CalibrationResult& result,
                                  const std::string& name,
                                  const Rigid3d& pose);

// io/report/report_html_rig.cc: the page body of a camera rig (one
// section per camera, then the rig), used instead of the single-camera
// answer, exports and methods sections when result.rig is set.
std::string RigSections(const CalibrationResult& result);
// The rig page's <nav>: verdict, setup, data, target, answer, each camera,
// the shared unknown, the rig, exports, uncertainty, residuals,
// leave-one-out.
std::string RigNavigation(const CalibrationResult& result);

// io/report/report_html_sections.cc
std::string UncertaintySection(const CalibrationResult& result);
std::string ResidualsSection(const CalibrationResult& result);
std::string MotionSection(const CalibrationResult& result);
std::string LeaveOneOutSection(const CalibrationResult& result);
std::string CorrectionsSection(const CalibrationResult& result);

// io/report/report_html_next_views.cc
std::string NextViewsSection(const CalibrationResult& result);

// A value in the report's unit: metres become millimetres, radians
// degrees; `unit` is updated. Other units are returned unchanged.
double ToReportUnit(double value, std::string* unit);
// A value formatted for its unit: mm 3 decimals, deg 4, px 3, else 6
// significant digits.
std::string FormatInUnit(double value, const std::string& unit);

// Pose-only results (every residual row a camera_from_target pair, no
// corners): "RMS 0.053 deg and 0.46 mm over the N used pairs", the
// residual the report gives instead of pixels; "" for results with
// corners.
std::string PoseOnlyResidualText(const CalibrationResult& result);

}  // namespace report_html
}  // namespace handeye

#endif  // HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_SECTIONS_H_
