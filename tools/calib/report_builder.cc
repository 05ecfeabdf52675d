#include "tools/calib/report_builder.h"

#include <cstdio>

#include "core/rotation.h"

namespace handeye {

std::string DescribeTarget(const TargetSpec& target) {
  char buffer[160];
  if (target.type == TargetType::kPoints) {
    std::snprintf(buffer, sizeof(buffer), "points (%zu)", target.points.size());
  } else if (target.type == TargetType::kCharuco) {
    std::snprintf(buffer, sizeof(buffer),
                  "charuco %dx%d squares, %g mm (markers %g mm, %s)",
                  target.cols, target.rows, 1e3 * target.square,
                  1e3 * target.marker, target.dictionary.c_str());
  } else {
    std::snprintf(buffer, sizeof(buffer), "%s %dx%d, %g mm",
                  TargetTypeName(target.type), target.cols, target.rows,
                  1e3 * target.square);
  }
  return buffer;
}

void FillTruthError(const Rigid3d& robot_side,
                    const Rigid3d& world_side,
                    const std::optional<GroundTruth>& truth,
                    MethodComparison* row) {
  row->has_truth_error = truth.has_value();
  if (!truth.has_value()) return;
  row->robot_side_rotation_error_deg =
      RotationDistance(robot_side.RotationMatrix(),
                       truth->robot_side.RotationMatrix()) *
      kRadToDeg;
  row->robot_side_translation_error_mm =
      1e3 * (robot_side.translation - truth->robot_side.translation).norm();
  row->world_side_rotation_error_deg =
      RotationDistance(world_side.RotationMatrix(),
                       truth->world_side.RotationMatrix()) *
      kRadToDeg;
  row->world_side_translation_error_mm =
      1e3 * (world_side.translation - truth->world_side.translation).norm();
}

MethodComparison ClosedFormRow(const Dataset& used,
                               const ClosedFormRun& run,
                               const std::optional<GroundTruth>& truth) {
  MethodComparison row;
  row.method = ClosedFormMethodName(run.method);
  row.status = ClosedFormStatusName(run.summary.status);
  row.ok = run.ok;
  row.message = run.summary.message;
  if (!run.ok) return row;
  row.rms_px =
      ChainReprojectionRms(used, run.robot_side, run.world_side, nullptr);
  FillTruthError(run.robot_side, run.world_side, truth, &row);
  return row;
}

}  // namespace handeye
