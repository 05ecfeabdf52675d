// The one leave-one-view-out (tools/calib/leave_one_out.h): a fold
// recomputed by hand (drop the view, solve, score the held-out view), the
// pooled figure against one computed from the hand-made folds, and the fold
// mechanics with a solver that records what it was given.
#include "tools/calib/leave_one_out.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/tools/calib/calib_test_util.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/chain_evaluation.h"

namespace handeye {
namespace {

using testing::HandSumSquares;
using testing::SimulatedDataset;

// Fold k by hand: the dataset without sample k, the dq_two_step closed form
// on the rest, the refinement seeded by it (covariance off, Huber loss, as
// the report's folds), and the held-out view's corners through it.
struct HandFold {
  double closed_sum = 0.0;
  double refined_sum = 0.0;
  int corners = 0;
};
HandFold FoldByHand(const Dataset& dataset,
                    const std::vector<ViewRecord>& records, size_t k) {
  std::vector<ViewRecord> rest = records;
  rest[k].used = false;
  Dataset without = dataset;
  without.samples.erase(without.samples.begin() + k);
  const std::vector<ClosedFormRun> runs = RunClosedForms(
      dataset.setup, rest, ClosedFormMethod::kDqTwoStep);
  HandFold fold;
  EXPECT_TRUE(runs.front().ok);
  fold.closed_sum =
      HandSumSquares(dataset, dataset.samples[k], runs.front().robot_side,
                     runs.front().world_side, &fold.corners);
  RefineOptions options;
  options.compute_covariance = false;
  options.loss = LossType::kHuber;
  RefineResult refined;
  RefineSummary summary;
  EXPECT_TRUE(Refine(without,
                     RefineInput{runs.front().robot_side,
                                 runs.front().world_side},
                     options, &refined, &summary))
      << summary.message;
  int n = 0;
  fold.refined_sum = HandSumSquares(dataset, dataset.samples[k],
                                    refined.robot_side, refined.world_side, &n);
  return fold;
}

TEST(LeaveOneOut, ReportFoldsAndPooledFigureMatchFoldsDoneByHand) {
  const Dataset dataset = SimulatedDataset(8, 0.4, 21);
  CalibrateOptions options;
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
  const ReportData& report = *out.result.report;
  ASSERT_EQ(report.leave_one_out.size(), dataset.samples.size());
  double closed_sum = 0.0, refined_sum = 0.0;
  int corners = 0;
  for (size_t k = 0; k < dataset.samples.size(); ++k) {
    const HandFold fold = FoldByHand(out.dataset, out.records, k);
    const LeaveOneOutRow& row = report.leave_one_out[k];
    EXPECT_EQ(row.id, dataset.samples[k].id);
    // Residuals are rounded to 1e-4 px per axis before the RMS.
    EXPECT_NEAR(row.closed_form_rms_px,
                std::sqrt(fold.closed_sum / fold.corners), 1e-3);
    EXPECT_NEAR(row.refined_rms_px,
                std::sqrt(fold.refined_sum / fold.corners), 1e-3);
    closed_sum += fold.closed_sum;
    refined_sum += fold.refined_sum;
    corners += fold.corners;
  }
  // The held-out figure of each method: pooled over every held-out corner.
  for (const MethodComparison& m : report.methods) {
    if (m.method == "dq_two_step") {
      EXPECT_NEAR(m.loo_rms_px, std::sqrt(closed_sum / corners), 1e-3);
    }
    if (m.method == "refined") {
      EXPECT_NEAR(m.loo_rms_px, std::sqrt(refined_sum / corners), 1e-3);
      // Out of sample the error is larger than in sample.
      EXPECT_GT(m.loo_rms_px, m.rms_px);
    }
  }
}

// Views with 54 and with 6 corners: the pooled RMS weighs each corner once,
// so it differs from the mean of the per-view RMS.
TEST(LeaveOneOut, FoldsHoldOutOneViewAndPoolOverCorners) {
  Dataset dataset = SimulatedDataset(6, 0.5, 22);
  dataset.samples[1].corners.resize(6);
  std::vector<ViewRecord> records(dataset.samples.size());
  for (size_t i = 0; i < records.size(); ++i) {
    records[i].id = dataset.samples[i].id;
    records[i].used = true;
  }
  records[4].used = false;  // set aside: neither held out nor solved on
  const GroundTruth truth = *dataset.ground_truth;
  int calls = 0;
  const FoldSolver solve = [&](const Dataset& used,
                               const std::vector<ViewRecord>& fold) {
    ++calls;
    // The fold's samples: the used ones but the held-out one, in order.
    std::vector<std::string> ids;
    for (const Sample& s : used.samples) ids.push_back(s.id);
    std::vector<std::string> expected;
    for (size_t i = 0; i < fold.size(); ++i) {
      if (fold[i].used) expected.push_back(dataset.samples[i].id);
    }
    EXPECT_EQ(ids, expected);
    EXPECT_EQ(ids.size(), 4u);
    FoldEstimate good{"truth", true, EstimateOf(truth.robot_side,
                                                truth.world_side)};
    // Fails on the fold that holds out the third view.
    FoldEstimate flaky{"flaky", fold[2].used, good.estimate};
    return std::vector<FoldEstimate>{good, flaky};
  };
  std::vector<int> progress;
  const std::vector<std::string> held_out = {"001", "002", "003", "004",
                                             "005", "006"};
  const LeaveOneOutFigures figures = LeaveOneViewOut(
      dataset, records, held_out, solve,
      [&](int done, int total, double) {
        EXPECT_EQ(total, 5);
        progress.push_back(done);
      });
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(progress, (std::vector<int>{1, 2, 3, 4, 5}));
  ASSERT_EQ(figures.folds.size(), 5u);
  double sum = 0.0, mean = 0.0;
  int corners = 0;
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    if (i == 4) continue;
    int n = 0;
    const double s = HandSumSquares(dataset, dataset.samples[i],
                                    truth.robot_side, truth.world_side, &n);
    sum += s;
    corners += n;
    mean += std::sqrt(s / n) / 5.0;
  }
  ASSERT_EQ(figures.pooled_rms_px.count("truth"), 1u);
  EXPECT_NEAR(figures.pooled_rms_px.at("truth"), std::sqrt(sum / corners),
              1e-3);
  EXPECT_GT(std::abs(figures.pooled_rms_px.at("truth") - mean), 1e-3);
  EXPECT_EQ(figures.answered_folds.at("truth"), 5);
  EXPECT_EQ(figures.answered_folds.at("flaky"), 4);
  EXPECT_EQ(figures.folds[2].rms_px.at("flaky"), -1.0);
}

// Further estimators (the bench's OpenCV solvers) through the report's
// leave-one-out: solved on every fold and scored as the closed forms, by
// their own names; one that fails on a fold keeps its count of answered
// folds but no pooled figure.
TEST(LeaveOneOut, FurtherEstimatorsAreScoredOnEveryFold) {
  const Dataset dataset = SimulatedDataset(6, 0.5, 23);
  std::vector<ViewRecord> records;
  ComputeViewPoses(dataset, &records);
  const GroundTruth truth = *dataset.ground_truth;
  std::vector<std::string> held_out;
  for (const Sample& s : dataset.samples) held_out.push_back(s.id);
  int calls = 0;
  const FoldSolver more = [&](const Dataset& used,
                              const std::vector<ViewRecord>& fold) {
    ++calls;
    EXPECT_EQ(used.samples.size(), 5u);
    FoldEstimate good{"truth", true, EstimateOf(truth.robot_side,
                                                truth.world_side)};
    FoldEstimate flaky{"flaky", fold[2].used, good.estimate};
    return std::vector<FoldEstimate>{good, flaky};
  };
  const LeaveOneOutResult result =
      RunLeaveOneOut(dataset, records, held_out, ClosedFormMethod::kDqTwoStep,
                     nullptr, {}, nullptr, &more);
  EXPECT_EQ(calls, 6);
  ASSERT_EQ(result.rows.size(), 6u);
  double sum = 0.0;
  int corners = 0;
  for (const Sample& s : dataset.samples) {
    int n = 0;
    sum += HandSumSquares(dataset, s, truth.robot_side, truth.world_side, &n);
    corners += n;
  }
  ASSERT_EQ(result.pooled_rms_px.count("truth"), 1u);
  EXPECT_NEAR(result.pooled_rms_px.at("truth"), std::sqrt(sum / corners),
              1e-3);
  EXPECT_EQ(result.pooled_rms_px.count("flaky"), 0u);
  EXPECT_EQ(result.answered_folds.at("truth"), 6);
  EXPECT_EQ(result.answered_folds.at("flaky"), 5);
  EXPECT_EQ(result.answered_folds.at("dq_two_step"), 6);
  EXPECT_EQ(result.answered_folds.count("refined"), 0u);
}

// The jackknife on folds made by hand: each fold is the full solution moved
// by a known right-perturbation, so the scatter follows from the numbers.
// rx of the robot side: +a, -a, +a, -a (mean 0) -> sqrt(3/4 * 4 a^2) =
// sqrt(3) a; tx of the world side: 0, 0, 0, 4 mm (mean 1) -> sqrt(3/4 *
// (1 + 1 + 1 + 9)) = 3 mm; every other component 0.
TEST(LeaveOneOut, JackknifeScatterOfHandMadeFolds) {
  ChainEstimate full;
  full.robot_side = Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(
                                0.7, Eigen::Vector3d(1, 2, 3).normalized())),
                            Eigen::Vector3d(0.05, -0.02, 0.1));
  full.world_side = Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(
                                -1.2, Eigen::Vector3d(0, 1, 1).normalized())),
                            Eigen::Vector3d(0.5, 0.3, -0.8));
  const double a = 1e-3;  // rad
  std::vector<ChainEstimate> folds;
  for (int i = 0; i < 4; ++i) {
    ChainEstimate f = full;
    // About the transform's own x axis: R <- R Exp([+-a, 0, 0]).
    f.robot_side.rotation =
        full.robot_side.rotation *
        Eigen::Quaterniond(Eigen::AngleAxisd(i % 2 == 0 ? a : -a,
                                             Eigen::Vector3d::UnitX()));
    if (i == 3) f.world_side.translation.x() += 4e-3;
    folds.push_back(f);
  }
  const std::map<std::string, double> jk =
      JackknifeStd(Setup::kEyeInHand, full, folds);
  ASSERT_EQ(jk.size(), 12u);
  EXPECT_NEAR(jk.at("flange_from_camera.rx"), std::sqrt(3.0) * a * 180 / M_PI,
              1e-9);
  EXPECT_NEAR(jk.at("base_from_target.tx"), 3.0, 1e-9);
  for (const auto& [name, value] : jk) {
    if (name == "flange_from_camera.rx" || name == "base_from_target.tx") {
      continue;
    }
    EXPECT_NEAR(value, 0.0, 1e-9) << name;
  }
  // Fewer than two folds: no scatter.
  EXPECT_TRUE(JackknifeStd(Setup::kEyeInHand, full, {folds[0]}).empty());

  // Applied to the uncertainty rows of the same unit only.
  Uncertainty u;
  u.parameters = {{"flange_from_camera.rx", 0.0, 0.1, "deg"},
                  {"base_from_target.tx", 0.0, 2.0, "mm"},
                  {"base_from_target.ty", 0.0, 2.0, "m"},
                  {"robot.joint2.theta", 0.0, 0.1, "deg"}};
  ApplyJackknife(jk, &u);
  ASSERT_TRUE(u.parameters[0].jackknife_std.has_value());
  EXPECT_NEAR(*u.parameters[0].jackknife_std, jk.at("flange_from_camera.rx"),
              1e-15);
  ASSERT_TRUE(u.parameters[1].jackknife_std.has_value());
  EXPECT_NEAR(*u.parameters[1].jackknife_std, 3.0, 1e-9);
  EXPECT_FALSE(u.parameters[2].jackknife_std.has_value());
  EXPECT_FALSE(u.parameters[3].jackknife_std.has_value());
}

// The one-step folds (refine/refinement.h, LeaveOneOutStep) against full
// refits, the independent derivation: a seeded 20-view scene whose view 8
// has its corners shifted by 0.25 px (kept by the rejection, but pulling
// the answer: influential), so that view is refitted and most other folds
// are one-step estimates; the per-fold and pooled figures and the
// jackknife scatter agree within 1 %.
TEST(LeaveOneOut, OneStepFoldsMatchFullRefitsAndRefitTheInfluentialView) {
  Dataset dataset = SimulatedDataset(20, 0.3, 31);
  for (CornerObservation& c : dataset.samples[7].corners) c.uv.x() += 0.25;
  std::vector<ViewRecord> records;
  ComputeViewPoses(dataset, &records);
  const std::vector<ClosedFormRun> runs =
      RunClosedForms(dataset.setup, records, ClosedFormMethod::kDqTwoStep);
  ASSERT_TRUE(runs.front().ok);
  const Dataset used = UsedSamples(dataset, records);
  RefineOptions options;
  options.leave_one_out_steps = true;
  options.compute_covariance = false;
  RefineResult full;
  RefineSummary summary;
  ASSERT_TRUE(Refine(used,
                     RefineInput{runs.front().robot_side,
                                 runs.front().world_side},
                     options, &full, &summary))
      << summary.message;
  std::vector<std::string> held_out;
  for (const SampleResidual& s : summary.samples) {
    if (s.used) held_out.push_back(s.sample_id);
  }
  ASSERT_EQ(held_out.size(), 20u);
  ASSERT_EQ(full.leave_one_out.size(), 20u);
  const LeaveOneOutResult refits =
      RunLeaveOneOut(dataset, records, held_out, ClosedFormMethod::kDqTwoStep,
                     &options);
  const LeaveOneOutResult steps =
      RunLeaveOneOut(dataset, records, held_out, ClosedFormMethod::kDqTwoStep,
                     &options, {}, &full.leave_one_out);
  EXPECT_EQ(refits.refitted.size(), 20u);
  // The shifted view is refitted, with at most a few others the criterion
  // marks; the rest are one-step folds.
  EXPECT_NE(std::find(steps.refitted.begin(), steps.refitted.end(),
                      dataset.samples[7].id),
            steps.refitted.end());
  EXPECT_LE(steps.refitted.size(), 4u);
  EXPECT_EQ(steps.one_step + static_cast<int>(steps.refitted.size()), 20);
  ASSERT_EQ(steps.rows.size(), refits.rows.size());
  for (size_t i = 0; i < steps.rows.size(); ++i) {
    EXPECT_EQ(steps.rows[i].id, refits.rows[i].id);
    EXPECT_NEAR(steps.rows[i].refined_rms_px, refits.rows[i].refined_rms_px,
                0.01 * refits.rows[i].refined_rms_px)
        << steps.rows[i].id;
  }
  EXPECT_NEAR(steps.pooled_rms_px.at("refined"),
              refits.pooled_rms_px.at("refined"),
              0.01 * refits.pooled_rms_px.at("refined"));
  const ChainEstimate estimate = EstimateOf(full);
  const std::map<std::string, double> jk_steps =
      JackknifeStd(dataset.setup, estimate, steps.refined_folds);
  const std::map<std::string, double> jk_refits =
      JackknifeStd(dataset.setup, estimate, refits.refined_folds);
  ASSERT_EQ(jk_steps.size(), 12u);
  for (const auto& [name, value] : jk_refits) {
    EXPECT_NEAR(jk_steps.at(name), value, 0.01 * value) << name;
  }
}

}  // namespace
}  // namespace handeye
