// Leave-one-view-out for the QA report and the bench
// (tools/calib/leave_one_out.h, RunLeaveOneOut) on its one fold loop.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tools/calib/leave_one_out.h"
#include "tools/calib/chain_evaluation.h"

namespace handeye {
namespace {

// The refinement's options on a refitted fold: only the estimate is
// needed, so no covariance, no steps of its own, a convex loss.
RefineOptions FoldRefineOptions(const RefineOptions& refine_options) {
  RefineOptions options = refine_options;
  options.compute_covariance = false;
  options.leave_one_out_steps = false;
  if (options.loss != LossType::kNone) options.loss = LossType::kHuber;
  return options;
}

// The fold's refined answer: the one-step estimate of its view when there
// is a usable one (`step`, may be null), else a refit seeded by `seed`
// (counted in *refitted). Not answered when neither is possible.
FoldEstimate RefinedFold(const Dataset& used, const std::string& held,
                         const LeaveOneOutStep* step, const ClosedFormRun& seed,
                         const RefineOptions& options,
                         std::vector<std::string>* refitted, int* one_step) {
  FoldEstimate e;
  e.method = "refined";
  if (step != nullptr) {
    RefineResult at;
    at.robot_side = step->robot_side;
    at.world_side = step->world_side;
    at.robot = step->robot;
    at.dh_offsets = step->dh_offsets;
    at.camera = step->camera;
    e.ok = true;
    e.estimate = EstimateOf(at);
    ++*one_step;
  } else if (seed.ok) {
    refitted->push_back(held);
    RefineResult refined;
    RefineSummary summary;
    e.ok = Refine(used, RefineInput{seed.robot_side, seed.world_side},
                  options, &refined, &summary);
    if (e.ok) e.estimate = EstimateOf(refined);
  }
  return e;
}

// The report row of one fold: the chosen closed form's and the refined
// held-out figures.
LeaveOneOutRow RowOf(const LeaveOneOutFold& fold,
                     const std::string& chosen_name) {
  LeaveOneOutRow row;
  row.id = fold.id;
  if (fold.pose) {
    row.pose = true;
    row.closed_form_rms_px = -1.0;
    const auto rot = fold.rot_deg.find(chosen_name);
    const auto trans = fold.trans_mm.find(chosen_name);
    if (rot != fold.rot_deg.end()) row.closed_form_rot_deg = rot->second;
    if (trans != fold.trans_mm.end()) row.closed_form_trans_mm = trans->second;
    const auto refined_rot = fold.rot_deg.find("refined");
    const auto refined_trans = fold.trans_mm.find("refined");
    if (refined_rot != fold.rot_deg.end()) {
      row.refined_rot_deg = refined_rot->second;
      row.refined_trans_mm = refined_trans->second;
    }
    return row;
  }
  const auto closed = fold.rms_px.find(chosen_name);
  row.closed_form_rms_px = closed != fold.rms_px.end() ? closed->second : -1;
  const auto refined = fold.rms_px.find("refined");
  if (refined != fold.rms_px.end()) row.refined_rms_px = refined->second;
  return row;
}

// The rows, the refined answers of the folds (all or none) and the pooled
// figures of the methods that answered every fold.
void CollectFigures(const LeaveOneOutFigures& figures,
                    const std::string& chosen_name, bool refined,
                    LeaveOneOutResult* result) {
  result->answered_folds = figures.answered_folds;
  for (const LeaveOneOutFold& fold : figures.folds) {
    result->rows.push_back(RowOf(fold, chosen_name));
  }
  if (refined) {
    for (const LeaveOneOutFold& fold : figures.folds) {
      const auto it = fold.estimates.find("refined");
      if (it == fold.estimates.end()) {
        result->refined_folds.clear();
        break;
      }
      result->refined_folds.push_back(it->second);
    }
  }
  // A method that failed on some fold has no figure in the report.
  for (const auto& [method, rms] : figures.pooled_rms_px) {
    const auto answered = figures.answered_folds.find(method);
    if (answered != figures.answered_folds.end() &&
        answered->second == static_cast<int>(figures.folds.size())) {
      result->pooled_rms_px[method] = rms;
    }
  }
}

}  // namespace

LeaveOneOutResult RunLeaveOneOut(const Dataset& dataset,
                                 const std::vector<ViewRecord>& records,
                                 const std::vector<std::string>& held_out,
                                 ClosedFormMethod chosen,
                                 const RefineOptions* refine_options,
                                 const LeaveOneOutProgress& progress,
                                 const std::vector<LeaveOneOutStep>* steps,
                                 const FoldSolver* more) {
  const RefineOptions options = refine_options != nullptr
                                    ? FoldRefineOptions(*refine_options)
                                    : RefineOptions();
  // The usable one-step estimates by held-out sample id.
  std::map<std::string, const LeaveOneOutStep*> step_of;
  if (steps != nullptr) {
    for (const LeaveOneOutStep& step : *steps) {
      if (step.ok && !step.influential) step_of[step.sample_id] = &step;
    }
  }
  LeaveOneOutResult result;
  const FoldSolver solve = [&](const Dataset& used,
                               const std::vector<ViewRecord>& fold) {
    std::vector<FoldEstimate> estimates;
    // The held-out view: used in `records`, not in the fold.
    std::string held;
    for (size_t i = 0; i < fold.size() && i < records.size(); ++i) {
      if (records[i].used && !fold[i].used) held = records[i].id;
    }
    const std::vector<ClosedFormRun> runs =
        RunClosedForms(dataset.setup, fold, chosen);
    for (const ClosedFormRun& run : runs) {
      FoldEstimate e;
      e.method = ClosedFormMethodName(run.method);
      e.ok = run.ok;
      if (run.ok) e.estimate = EstimateOf(run.robot_side, run.world_side);
      estimates.push_back(e);
    }
    if (refine_options != nullptr) {
      const auto step = step_of.find(held);
      estimates.push_back(RefinedFold(
          used, held, step != step_of.end() ? step->second : nullptr,
          runs.front(), options, &result.refitted, &result.one_step));
    }
    if (more != nullptr) {
      for (FoldEstimate& e : (*more)(used, fold)) {
        estimates.push_back(std::move(e));
      }
    }
    return estimates;
  };
  const LeaveOneOutFigures figures =
      LeaveOneViewOut(dataset, records, held_out, solve, progress);
  CollectFigures(figures, ClosedFormMethodName(chosen),
                 refine_options != nullptr, &result);
  return result;
}

}  // namespace handeye
