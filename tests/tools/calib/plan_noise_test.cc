// The plan on the answer's own noise model (tools/calib/plan.h,
// refine/view_information.h): with robot error in the data, the per-view
// information with the view's robot correction marginalised sums to the
// refinement's covariance (pose and joints models), and the std the plan
// predicts after adding views is the one a refit with those views, simulated,
// reports.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/synthetic_scene.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/plan.h"

namespace handeye {
namespace {

// Robot error well above what the corners resolve: 0.3 px at 1400 px focal
// length and 0.3-1 m is 0.06-0.2 mm, against 1 mm / 0.1 deg of pose noise.
constexpr double kPoseNoiseDeg = 0.1;
constexpr double kPoseNoiseMm = 1.0;

Dataset Scene(int views, uint64_t seed, bool joints,
              const std::string& prefix) {
  SceneOptions options;
  options.views = views;
  options.seed = seed;
  options.pixel_noise = 0.3;
  if (joints) {
    options.joint_noise = 0.03 * M_PI / 180.0;
  } else {
    options.use_joints = false;
    options.pose_noise_rotation = kPoseNoiseDeg * M_PI / 180.0;
    options.pose_noise_translation = kPoseNoiseMm * 1e-3;
  }
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &dataset, nullptr, &error)) << error;
  for (Sample& s : dataset.samples) s.id = prefix + s.id;
  return dataset;
}

CalibrateOutput CalibrateDefault(const Dataset& dataset) {
  CalibrateOptions options;
  options.leave_one_out = false;
  CalibrateOutput out;
  std::string error;
  EXPECT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
  return out;
}

// The largest rotation (deg) and translation (mm) std the QA verdict read
// from the refinement's covariance.
PlanSigmas ReportedSigmas(const CalibrateOutput& out) {
  PlanSigmas s;
  EXPECT_TRUE(out.result.report.has_value());
  for (const QaCheck& c : out.result.report->qa.checks) {
    if (c.name == "largest rotation std") s.max_rotation_std_deg = c.value;
    if (c.name == "largest translation std") s.max_translation_std_mm = c.value;
  }
  EXPECT_GT(s.max_rotation_std_deg, 0.0);
  EXPECT_GT(s.max_translation_std_mm, 0.0);
  return s;
}

// The information of the kept views summed under `noise`, as stds.
PlanSigmas SummedSigmas(const CalibrateOutput& out, const ViewNoise& noise) {
  PlanProblem from_covariance;
  std::string error;
  EXPECT_TRUE(PlanProblemOfCalibration(out.dataset, out.records,
                                       out.refine_result, out.refine_summary,
                                       &from_covariance, &error))
      << error;
  // The same views, estimate and robot, the information summed per view.
  Dataset used = UsedSamples(out.dataset, out.records);
  std::vector<Sample> kept;
  for (const Sample& s : used.samples) {
    bool rejected = false;
    for (const RejectedView& v : out.refine_summary.rejected_views) {
      rejected |= v.sample_id == s.id;
    }
    if (!rejected) kept.push_back(s);
  }
  used.samples = kept;
  PlanProblem summed;
  EXPECT_TRUE(MakePlanProblem(used, out.refine_result.robot_side,
                              out.refine_result.world_side, noise, &summed,
                              &error))
      << error;
  return SigmasOfInformation(summed.information, PlanOptions());
}

void ExpectNear(const PlanSigmas& a, const PlanSigmas& b, double relative) {
  EXPECT_NEAR(a.max_rotation_std_deg, b.max_rotation_std_deg,
              relative * b.max_rotation_std_deg);
  EXPECT_NEAR(a.max_translation_std_mm, b.max_translation_std_mm,
              relative * b.max_translation_std_mm);
}

class PlanNoiseTest : public ::testing::TestWithParam<bool> {};

// The refinement's covariance marginalises every view's correction block
// (Ceres, over the whole problem); the plan does it view by view in closed
// form. The two agree to what the correction's fitted value (the refinement
// linearises at the corrected pose, the plan at the measured one) changes:
// measured 0.04% (pose) and 0.02% (joints); the window is 5%. The
// pixel-only model on the same views says the std is ~30x smaller, so the
// comparison can fail.
TEST_P(PlanNoiseTest, PerViewInformationSumsToTheCovariance) {
  const bool joints = GetParam();
  const CalibrateOutput out = CalibrateDefault(Scene(20, 3, joints, ""));
  ASSERT_TRUE(out.refined);
  ASSERT_EQ(out.refine_summary.noise_model,
            joints ? RobotNoise::kJoints : RobotNoise::kPose)
      << out.refine_summary.noise_reason;
  ViewNoise noise;
  std::string error;
  ASSERT_TRUE(ViewNoiseOfRefinement(out.refine_summary, &noise, &error))
      << error;
  const PlanSigmas reported = ReportedSigmas(out);
  ExpectNear(SummedSigmas(out, noise), reported, 0.05);

  ViewNoise pixel_only;
  pixel_only.pixel_sigma = noise.pixel_sigma;
  const PlanSigmas optimistic = SummedSigmas(out, pixel_only);
  EXPECT_LT(optimistic.max_translation_std_mm,
            0.5 * reported.max_translation_std_mm);

  // The plan starts from the answer's covariance: its "now" is calibrate's.
  PlanProblem problem;
  ASSERT_TRUE(PlanProblemOfCalibration(out.dataset, out.records,
                                       out.refine_result, out.refine_summary,
                                       &problem, &error))
      << error;
  EXPECT_EQ(problem.noise.robot, noise.robot);
  ExpectNear(SigmasOfInformation(problem.information, PlanOptions()),
             reported, 1e-6);
}

// The prediction against the truth of a refit: 5 views planned from 40
// candidates for a 20-view calibration, then those 5 views (simulated with
// the same noise at the candidates' poses) added and the whole calibrated
// again. The predicted std scales with the estimated sigmas, whose own
// relative std is 1 / sqrt(2 r): r ~ 6 per view for the robot component,
// ~100 here, 7%, and partly shared between the two fits; the window is 20%
// (3 such stds); measured: 3.1% / 4.2% (rotation / translation, pose) and
// 0.1% / 0.4% (joints). Without the robot component in the prediction it
// is off by ~20x.
TEST_P(PlanNoiseTest, PredictedStdMatchesARefitWithThePlannedViews) {
  const bool joints = GetParam();
  const Dataset base = Scene(20, 5, joints, "");
  const Dataset pool = Scene(40, 6, joints, "c");
  const CalibrateOutput out = CalibrateDefault(base);
  ASSERT_TRUE(out.refined);
  ASSERT_NE(out.refine_summary.noise_model, RobotNoise::kNone);
  PlanProblem problem;
  std::string error;
  ASSERT_TRUE(PlanProblemOfCalibration(out.dataset, out.records,
                                       out.refine_result, out.refine_summary,
                                       &problem, &error))
      << error;
  std::vector<Sample> candidates;
  std::map<std::string, const Sample*> by_id;
  for (const Sample& s : pool.samples) {
    Sample c;
    c.id = s.id;
    c.base_from_flange = s.base_from_flange;
    c.joints = s.joints;
    candidates.push_back(c);
    by_id[s.id] = &s;
  }
  PlanOptions options;
  PlanResult plan;
  ASSERT_TRUE(PlanNextViews(problem, candidates, options, &plan, &error))
      << error;
  ASSERT_EQ(plan.selected.size(), 5u);
  const PlanSigmas predicted = plan.selected.back().sigmas;

  Dataset refit = base;
  for (const PlannedView& v : plan.selected) {
    refit.samples.push_back(*by_id.at(v.id));
  }
  const CalibrateOutput after = CalibrateDefault(refit);
  ASSERT_TRUE(after.refined);
  const PlanSigmas measured = ReportedSigmas(after);
  SCOPED_TRACE("before: " + out.refine_summary.noise_reason + "; after: " +
               after.refine_summary.noise_reason);
  ExpectNear(predicted, measured, 0.2);

  // The pixel-only prediction of the same views.
  PlanProblem pixel_only = problem;
  pixel_only.noise = ViewNoise();
  pixel_only.noise.pixel_sigma = problem.noise.pixel_sigma;
  PlanResult optimistic;
  ASSERT_TRUE(PlanNextViews(pixel_only, candidates, options, &optimistic,
                            &error))
      << error;
  EXPECT_LT(optimistic.selected.back().sigmas.max_translation_std_mm,
            0.5 * measured.max_translation_std_mm);
}

INSTANTIATE_TEST_SUITE_P(PoseAndJoints, PlanNoiseTest,
                         ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? "joints" : "pose";
                         });

}  // namespace
}  // namespace handeye
