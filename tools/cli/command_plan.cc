// handeye plan --dataset=D --candidates=C --count=K --out=DIR: calibrates D
// (Calibrate(), tools/calib/calibrate.h), then picks the K candidate robot
// poses of C that most reduce the largest standard deviation of the two
// unknowns on the answer's own noise model (tools/calib/plan.h); writes
// DIR/plan.yaml and prints the same as a table. Without --candidates the
// candidates are sampled (--samples, --seed).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gflags/gflags.h>

#include "core/limits.h"
#include "io/formats/candidates_io.h"
#include "io/formats/dataset_io.h"
#include "io/formats/plan_io.h"
#include "io/formats/sha256.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/plan.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/stage.h"

DECLARE_string(out);
DECLARE_string(dataset);
DECLARE_uint64(seed);
DECLARE_double(qa_max_rotation_std_deg);
DECLARE_double(qa_max_translation_std_mm);

DEFINE_string(candidates, "",
              "plan: candidate robot poses, a dataset-format file whose "
              "samples give only base_from_flange or joints (empty: sample "
              "them, see --samples)");
DEFINE_int32(count, 5, "plan: how many views to add");
DEFINE_int32(samples, 60,
             "plan without --candidates: how many candidates to sample "
             "(within the joint limits, else near the dataset's views)");
DEFINE_double(max_view_angle_deg, 60.0,
              "plan: a predicted corner is usable when its line of sight is "
              "at most this far from the target's normal, degrees");

namespace handeye {

namespace {

constexpr char kName[] = "plan";

// The calibration of D as `handeye calibrate` does it (its default options,
// the QA limits of the flags, no leave-one-out: it does not enter the
// covariance), and the plan's starting state from its answer: the views it
// kept, the estimate, the noise model and the covariance.
int CalibrateDataset(const Dataset& dataset, PlanProblem* problem,
                     int* used_views) {
  CalibrateOptions options;
  options.dataset_path = FLAGS_dataset;
  options.leave_one_out = false;
  options.qa.max_rotation_std_deg = FLAGS_qa_max_rotation_std_deg;
  options.qa.max_translation_std_mm = FLAGS_qa_max_translation_std_mm;
  CalibrateOutput out;
  std::string error;
  if (!Calibrate(options, dataset, &out, &error)) {
    PrintError(kName, error);
    switch (out.status) {
      case CalibrateStatus::kBadInput:
        return kExitBadInput;
      case CalibrateStatus::kUndetermined:
        return kExitUndetermined;
      default:
        return kExitFailure;
    }
  }
  if (!out.refined) {
    PrintError(kName, FLAGS_dataset + ": the calibration was not refined");
    return kExitFailure;
  }
  if (!PlanProblemOfCalibration(out.dataset, out.records, out.refine_result,
                                out.refine_summary, problem, &error)) {
    PrintError(kName, FLAGS_dataset + ": " + error);
    return kExitUndetermined;
  }
  *used_views = 0;
  std::set<std::string> rejected;
  for (const RejectedView& v : out.refine_summary.rejected_views) {
    rejected.insert(v.sample_id);
  }
  for (const Sample& s : UsedSamples(out.dataset, out.records).samples) {
    if (rejected.count(s.id) == 0 && !s.corners.empty()) ++*used_views;
  }
  return kExitOk;
}

PlanFile ToPlanFile(const PlanResult& plan, const std::string& sha256,
                    const std::string& candidates) {
  PlanFile file;
  file.dataset_path = FLAGS_dataset;
  file.dataset_sha256 = sha256;
  file.criterion = plan.criterion;
  file.candidates = candidates;
  file.count = FLAGS_count;
  file.current = {plan.current.max_rotation_std_deg,
                  plan.current.max_translation_std_mm};
  for (const PlannedView& v : plan.selected) {
    PlanFileView view;
    view.id = v.id;
    view.sigmas = {v.sigmas.max_rotation_std_deg,
                   v.sigmas.max_translation_std_mm};
    view.corners = v.corners;
    view.base_from_flange = v.base_from_flange;
    view.joints = v.joints;
    file.selected.push_back(std::move(view));
  }
  for (const SkippedCandidate& s : plan.skipped) {
    file.skipped.push_back({s.id, s.reason});
  }
  file.notes = plan.notes;
  return file;
}

void PrintPlan(const PlanFile& file, int used_views) {
  std::printf("handeye plan: %s (%d views used)\n  candidates: %s\n"
              "  criterion: %s\n  current: rotation %.4f deg, translation "
              "%.3f mm\n\n",
              file.dataset_path.c_str(), used_views, file.candidates.c_str(),
              file.criterion.c_str(), file.current.max_rotation_std_deg,
              file.current.max_translation_std_mm);
  std::printf("  %3s  %-12s %7s %13s %14s\n", "#", "id", "corners",
              "rot std deg", "trans std mm");
  int n = 0;
  for (const PlanFileView& v : file.selected) {
    std::printf("  %3d  %-12s %7d %13.4f %14.3f\n", ++n, v.id.c_str(),
                v.corners, v.sigmas.max_rotation_std_deg,
                v.sigmas.max_translation_std_mm);
  }
  for (const PlanFileSkipped& s : file.skipped) {
    std::printf("  skipped \"%s\": %s\n", s.id.c_str(), s.reason.c_str());
  }
  for (const std::string& note : file.notes) {
    std::printf("  note: %s\n", note.c_str());
  }
}

// The plan's options from the flags, and the flags' bounds: kExitOk, or
// kExitBadInput with the message printed.
int PlanOptionsFromFlags(PlanOptions* options) {
  if (FLAGS_out.empty()) {
    PrintError(kName, "flag --out is required (the output directory)");
    return kExitBadInput;
  }
  if (FLAGS_dataset.empty()) {
    PrintError(kName, "flag --dataset is required (the views so far)");
    return kExitBadInput;
  }
  options->count = FLAGS_count;
  options->max_rotation_std_deg = FLAGS_qa_max_rotation_std_deg;
  options->max_translation_std_mm = FLAGS_qa_max_translation_std_mm;
  options->max_view_angle_deg = FLAGS_max_view_angle_deg;
  std::string error;
  if (!options->IsValid(&error)) {
    PrintError(kName, "flag --" + error);
    return kExitBadInput;
  }
  if (FLAGS_candidates.empty() && FLAGS_samples < 1) {
    PrintError(kName, "flag --samples: must be at least 1, got " +
                          std::to_string(FLAGS_samples));
    return kExitBadInput;
  }
  const std::pair<const char*, int> bounded[] = {{"samples", FLAGS_samples},
                                                 {"count", FLAGS_count}};
  for (const auto& [flag, value] : bounded) {
    if (value > kMaxViews) {
      PrintError(kName, std::string("flag --") + flag + ": must be at most " +
                            std::to_string(kMaxViews) + ", got " +
                            std::to_string(value));
      return kExitBadInput;
    }
  }
  return kExitOk;
}

// --dataset and --candidates (when given: the dataset's setup, and ids
// its views do not use); false with the message printed.
bool ReadPlanInputs(Dataset* dataset, CandidatePoses* candidates) {
  std::vector<std::string> warnings;
  std::string error;
  SetStage("reading the dataset and the candidates");
  if (!ReadDataset(FLAGS_dataset, dataset, &warnings, &error)) {
    PrintError(kName, error);
    return false;
  }
  if (!FLAGS_candidates.empty()) {
    if (!ReadCandidates(FLAGS_candidates,
                        dataset->robot.has_value() ? &*dataset->robot : nullptr,
                        candidates, &warnings, &error)) {
      PrintError(kName, error);
      return false;
    }
    if (candidates->setup.has_value() && *candidates->setup != dataset->setup) {
      PrintError(kName, FLAGS_candidates + ": key 'setup': " +
                            SetupName(*candidates->setup) + ", but " +
                            FLAGS_dataset + " is " + SetupName(dataset->setup));
      return false;
    }
    std::set<std::string> ids;
    for (const Sample& s : dataset->samples) ids.insert(s.id);
    for (const Sample& c : candidates->samples) {
      if (ids.count(c.id) != 0) {
        PrintError(kName, FLAGS_candidates + ": sample \"" + c.id +
                              "\": id already used by a view of " +
                              FLAGS_dataset);
        return false;
      }
    }
  }
  PrintWarnings(warnings);
  return true;
}

// DIR/plan.yaml; false with the message printed.
bool WritePlanFile(const PlanFile& file) {
  std::error_code ec;
  std::filesystem::create_directories(FLAGS_out, ec);
  if (ec) {
    PrintError(kName, "cannot create " + FLAGS_out + ": " + ec.message());
    return false;
  }
  const std::string path =
      (std::filesystem::path(FLAGS_out) / "plan.yaml").string();
  SetStage("writing plan.yaml");
  std::string error;
  if (!WritePlan(file, path, &error)) {
    PrintError(kName, error);
    return false;
  }
  std::printf("\n  wrote %s\n", path.c_str());
  return true;
}

int RunPlan() {
  PlanOptions options;
  const int flags_code = PlanOptionsFromFlags(&options);
  if (flags_code != kExitOk) return flags_code;
  Dataset dataset;
  CandidatePoses candidates;
  if (!ReadPlanInputs(&dataset, &candidates)) return kExitBadInput;

  SetStage("calibrating and planning");
  PlanProblem problem;
  int used_views = 0;
  const int code = CalibrateDataset(dataset, &problem, &used_views);
  if (code != kExitOk) return code;
  if (candidates.robot.has_value()) problem.robot = candidates.robot;

  std::string error;
  std::string source = FLAGS_candidates;
  std::vector<Sample> pool = candidates.samples;
  if (FLAGS_candidates.empty()) {
    // Joint limits would come with the robot model; the dataset's model has
    // none, so the candidates come from the neighbourhood of its views.
    CandidateSampling sampling;
    sampling.samples = FLAGS_samples;
    sampling.seed = FLAGS_seed;
    if (!SampleCandidates(problem, sampling, options, &pool, &source,
                          &error)) {
      PrintError(kName, FLAGS_dataset + ": " + error);
      return kExitBadInput;
    }
  }
  PlanResult plan;
  if (!PlanNextViews(problem, pool, options, &plan, &error)) {
    PrintError(kName,
               (FLAGS_candidates.empty() ? FLAGS_dataset : FLAGS_candidates) +
                   ": " + error);
    return kExitBadInput;
  }
  if (FLAGS_candidates.empty()) {
    plan.notes.insert(plan.notes.begin(), "candidates: " + source);
  }
  std::string sha;
  if (!Sha256OfFile(FLAGS_dataset, &sha, &error)) sha.clear();
  const PlanFile file = ToPlanFile(plan, sha, source);
  PrintPlan(file, used_views);
  return WritePlanFile(file) ? kExitOk : kExitBadInput;
}

}  // namespace

const Command& PlanCommand() {
  static const Command command = {
      "plan",
      "which robot poses to add next to shrink the largest std: calibrates "
      "--dataset, picks --count of --candidates (or sampled ones), writes "
      "DIR/plan.yaml",
      {"dataset", "candidates", "count", "out", "samples", "seed",
       "qa_max_rotation_std_deg", "qa_max_translation_std_mm",
       "max_view_angle_deg"},
      &RunPlan};
  return command;
}

}  // namespace handeye
