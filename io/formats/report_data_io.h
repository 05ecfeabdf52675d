// The `report:` section of result.yaml (io/formats/FORMATS.md): ReportData
// (io/formats/report_data.h) written and read back exactly. Internal to io/: the
// public entry points are WriteResult / ReadResult in io/formats/result_io.h.
//
// Layout (units as the key names say: _px pixels, _deg degrees, _mm
// millimetres; frame names of the setup, never "X" and "Y"):
//
//   report:
//     dataset: "dataset.yaml (20 views)"
//     target: "chessboard 9x6, 25 mm"
//     views_total: 20
//     camera: {source, calibration_rms_px, model: <camera>,
//              parameters: [{name, value, std}]}
//     methods: [{method, status, ok, message, rms_px, loo_rms_px,
//                truth_error: {<robot side>: {rotation_deg, translation_mm},
//                              <world side>: {...}}}]
//     corners: [[sample, corner, u, v, du, dv, kept], ...]
//     motion: {gap, rho, weakest_axis_camera, weakest_axis_share, advice,
//              rotations: [{from, to, axis, angle_deg}]}
//     leave_one_out: [{id, closed_form_rms_px, refined_rms_px}]
//     corrections: [{id, rotation_deg, translation_mm}]
//     target_origin: {semi_axes_mm: [a, b, c], axes: [[...], [...], [...]]}
//     qa: {pass, summary, checks: [{name, value, limit, unit, pass, note}]}
//     next_views: {current: {max_rotation_std_deg, max_translation_std_mm},
//                  candidates, views: [{id, max_rotation_std_deg,
//                  max_translation_std_mm, corners, base_from_flange,
//                  joints}], notes: [...]}   # only when the plan ran
//
// Corners are one flow row each (there are thousands).
#ifndef HANDEYE_IO_FORMATS_REPORT_DATA_IO_H_
#define HANDEYE_IO_FORMATS_REPORT_DATA_IO_H_

#include <string>

#include "core/dataset.h"
#include "io/formats/report_data.h"

namespace YAML {
class Node;
}  // namespace YAML

namespace handeye {
namespace internal {

class YamlWriter;
class YamlReader;

// Writes `key:` and the section at the writer's current level.
void WriteReportData(const char* key,
                     Setup setup,
                     const ReportData& report,
                     YamlWriter* writer);

// Reads the section under `key` (throws YamlInputError through `reader`
// for a malformed value; unknown keys are warnings).
ReportData ParseReportData(const YAML::Node& node,
                           const char* key,
                           Setup setup,
                           const YamlReader& reader);

// The `next_views:` key (io/formats/report_next_views_io.cc); nothing is
// written when `next.present` is false.
void WriteNextViews(const NextViews& next, YamlWriter* writer);
NextViews ParseNextViews(const YAML::Node& node, const std::string& path,
                         const YamlReader& reader);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_REPORT_DATA_IO_H_
