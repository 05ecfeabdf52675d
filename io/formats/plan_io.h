// plan.yaml in and out (io/formats/FORMATS.md, "Planning: plan.yaml",
// `handeye-plan/1`): which robot poses to add next to a dataset, in order,
// with the largest standard deviations predicted after each. Standard
// deviations in degrees and millimetres (as the keys say); poses and joints
// SI (metres, radians).
#ifndef HANDEYE_IO_FORMATS_PLAN_IO_H_
#define HANDEYE_IO_FORMATS_PLAN_IO_H_

#include <optional>
#include <string>
#include <vector>

#include "core/rigid3.h"

namespace handeye {

inline constexpr char kPlanFormat[] = "handeye-plan/1";

struct PlanFileSigmas {
  double max_rotation_std_deg = 0.0;
  double max_translation_std_mm = 0.0;
};

struct PlanFileView {
  std::string id;
  PlanFileSigmas sigmas;  // after adding this view and all before it
  int corners = 0;        // predicted usable corners
  std::optional<Rigid3d> base_from_flange;
  std::optional<std::vector<double>> joints;
};

struct PlanFileSkipped {
  std::string id;
  std::string reason;
};

struct PlanFile {
  std::string dataset_path;
  std::string dataset_sha256;  // "" when unknown
  std::string criterion;
  std::string candidates;  // where they came from (a path or how sampled)
  int count = 0;           // views asked for
  PlanFileSigmas current;
  std::vector<PlanFileView> selected;  // in the order to collect them
  std::vector<PlanFileSkipped> skipped;
  std::vector<std::string> notes;
};

// The text WritePlan writes.
std::string PlanToYaml(const PlanFile& plan);

// Writes `plan` to `path` atomically (io/formats/atomic_file.h); false with
// *error when it cannot (an existing file is then left untouched).
bool WritePlan(const PlanFile& plan, const std::string& path,
               std::string* error);

// Reads a plan.yaml back. False with *error (file, line, key) when it is
// not one.
bool ReadPlan(const std::string& path, PlanFile* plan,
              std::vector<std::string>* warnings, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_PLAN_IO_H_
