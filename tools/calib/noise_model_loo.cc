// The noise models side by side on leave-one-view-out
// (tools/calib/noise_model_loo.h).
#include "tools/calib/noise_model_loo.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "tools/calib/leave_one_out.h"
#include "tools/calib/chain_evaluation.h"

namespace handeye {

namespace {

// The robot model robot_noise auto would try (refine/refinement.h): joints
// when every used sample with corners has joints and the dataset a robot,
// else pose; none when refine_robot leaves no pose model.
RobotNoise RobotCandidate(const Dataset& used, const RefineOptions& base) {
  bool joints = used.robot.has_value() && used.robot->NumJoints() > 0;
  for (const Sample& s : used.samples) {
    joints &= s.joints.has_value() && !s.corners.empty();
  }
  if (joints) return RobotNoise::kJoints;
  return base.refine_robot ? RobotNoise::kNone : RobotNoise::kPose;
}

// The geometric mean and the smallest std / jackknife over the
// covariance's rows that the jackknife names (X and Y's 12).
void StdOverJackknife(const CovarianceReport& covariance,
                      const std::map<std::string, double>& jackknife,
                      NoiseModelLoo* row) {
  double log_sum = 0.0, smallest = 0.0;
  int n = 0;
  for (const ParameterUncertainty& p : covariance.parameters) {
    const auto it = jackknife.find(p.name);
    if (it == jackknife.end() || !(it->second > 0.0) || !(p.std > 0.0)) {
      continue;
    }
    const double ratio = p.std / it->second;
    log_sum += std::log(ratio);
    smallest = n == 0 ? ratio : std::min(smallest, ratio);
    ++n;
  }
  if (n == 0) return;
  row->std_over_jackknife = std::exp(log_sum / n);
  row->min_std_over_jackknife = smallest;
}

}  // namespace

std::vector<NoiseModelLoo> CompareNoiseModels(
    const Dataset& dataset, const std::vector<ViewRecord>& records,
    const std::vector<std::string>& held_out, const RefineOptions& base) {
  const Dataset used = UsedSamples(dataset, records);
  std::vector<RobotNoise> models = {RobotNoise::kAuto, RobotNoise::kNone};
  const RobotNoise robot = RobotCandidate(used, base);
  if (robot != RobotNoise::kNone) models.push_back(robot);

  std::vector<NoiseModelLoo> rows;
  const std::vector<ClosedFormRun> seeds =
      RunClosedForms(dataset.setup, records, ClosedFormMethod::kDqTwoStep);
  if (seeds.empty() || !seeds.front().ok) return rows;
  for (RobotNoise model : models) {
    NoiseModelLoo row;
    row.model = RobotNoiseName(model);
    RefineOptions full = base;
    full.robot_noise = model;
    full.compute_covariance = true;
    full.leave_one_out_steps = false;
    RefineResult result;
    RefineSummary summary;
    if (!Refine(used, {seeds.front().robot_side, seeds.front().world_side},
                full, &result, &summary)) {
      rows.push_back(row);
      continue;
    }
    row.chosen = RobotNoiseName(summary.noise_model);
    row.fit_rms_px = summary.final_rms_px;
    RefineOptions fold_options = full;
    fold_options.compute_covariance = false;
    const FoldSolver solve = [&](const Dataset& fold_used,
                                 const std::vector<ViewRecord>& fold) {
      FoldEstimate e;
      e.method = row.model;
      const std::vector<ClosedFormRun> runs =
          RunClosedForms(dataset.setup, fold, ClosedFormMethod::kDqTwoStep);
      if (!runs.empty() && runs.front().ok) {
        RefineResult r;
        RefineSummary s;
        e.ok = Refine(fold_used,
                      {runs.front().robot_side, runs.front().world_side},
                      fold_options, &r, &s);
        if (e.ok) e.estimate = EstimateOf(r);
      }
      return std::vector<FoldEstimate>{e};
    };
    const LeaveOneOutFigures figures =
        LeaveOneViewOut(dataset, records, held_out, solve);
    const auto answered = figures.answered_folds.find(row.model);
    row.folds = answered != figures.answered_folds.end() ? answered->second
                                                         : 0;
    const auto pooled = figures.pooled_rms_px.find(row.model);
    if (pooled != figures.pooled_rms_px.end() &&
        row.folds == static_cast<int>(figures.folds.size())) {
      row.loo_rms_px = pooled->second;
    }
    std::vector<ChainEstimate> folds;
    for (const LeaveOneOutFold& f : figures.folds) {
      const auto it = f.estimates.find(row.model);
      if (it != f.estimates.end()) folds.push_back(it->second);
    }
    if (result.covariance.ok() && folds.size() == figures.folds.size()) {
      StdOverJackknife(result.covariance,
                       JackknifeStd(dataset.setup, EstimateOf(result), folds),
                       &row);
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace handeye
