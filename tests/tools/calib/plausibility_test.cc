// tools/calib/plausibility.h: each guard fails on the value a convention
// mistake gives and passes on a plausible one, with the cause "the data's
// conventions"; the robot sentence is only said for a plausible robot
// component.
#include "tools/calib/plausibility.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/sim/synthetic_scene.h"
#include "io/report/report_html.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/qa_verdict.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

CalibrationResult WithRobotNoise(double deg, double mm) {
  CalibrationResult r;
  r.setup = Setup::kEyeInHand;
  r.residuals.rms_px = 0.3;
  r.residuals.samples = {{"a", 0.3, 20, "used", ""}};
  NoiseModelInfo noise;
  noise.model = "pose";
  noise.components = {{"pixel", 0.3, 0.01, "px", true},
                      {"robot.rotation", deg, 0.01, "deg", true},
                      {"robot.translation", mm, 0.1, "mm", true}};
  r.noise = noise;
  return r;
}

const QaCheck* Find(const QaVerdict& qa, const std::string& name) {
  for (const QaCheck& c : qa.checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

TEST(PlausibilityTest, RobotNoiseAboveAnyRobot) {
  // The case: 0.33 deg / 60 mm of "robot error".
  CalibrationResult bad = WithRobotNoise(0.33, 60.0);
  bad.report = ReportData();
  bad.report->qa = EvaluateQa(bad, QaLimits());
  const QaCheck* c = Find(bad.report->qa, kPlausibleRobotNoiseCheck);
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->pass);
  EXPECT_DOUBLE_EQ(c->value, 60.0);
  EXPECT_THAT(bad.report->qa.summary, HasSubstr("the data's conventions"));
  EXPECT_THAT(RobotErrorSentence(bad), Not(HasSubstr("limits this")));
  EXPECT_THAT(RobotErrorSentence(bad), HasSubstr("conventions"));

  CalibrationResult good = WithRobotNoise(0.3, 3.0);
  good.report = ReportData();
  good.report->qa = EvaluateQa(good, QaLimits());
  c = Find(good.report->qa, kPlausibleRobotNoiseCheck);
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->pass);
  EXPECT_THAT(RobotErrorSentence(good), HasSubstr("limits this calibration"));
  // A component in radians is converted: 0.03 rad = 1.7 deg fails.
  CalibrationResult rad = WithRobotNoise(0.03, 3.0);
  rad.noise->components[1].unit = "rad";
  EXPECT_FALSE(Find(EvaluateQa(rad, QaLimits()), kPlausibleRobotNoiseCheck)
                   ->pass);
}

TEST(PlausibilityTest, FactsOfAConventionMistake) {
  const CalibrationResult r = WithRobotNoise(0.1, 1.0);
  PlausibilityFacts facts;
  facts.available = true;
  facts.flange_turn_rad = 60.0 * M_PI / 180.0;
  facts.flange_travel_m = 0.4;
  facts.pnp_distance_ratio = 1.01;
  facts.farthest_m = 1.2;
  facts.farthest = "the camera";
  QaVerdict qa = EvaluateQa(r, QaLimits(), &facts);
  for (const char* name :
       {"plausible flange motion", "plausible camera-target distance",
        "plausible distance from the base", kPlausibleRobotNoiseCheck}) {
    ASSERT_NE(Find(qa, name), nullptr) << name;
    EXPECT_TRUE(Find(qa, name)->pass) << name;
  }
  EXPECT_THAT(qa.summary, Not(HasSubstr("conventions")));
  PlausibilityFacts turn = facts;
  turn.flange_travel_m = 0.4e-3;  // m read as mm
  qa = EvaluateQa(r, QaLimits(), &turn);
  EXPECT_FALSE(Find(qa, "plausible flange motion")->pass);
  EXPECT_THAT(qa.summary, HasSubstr("the data's conventions"));
  EXPECT_THAT(qa.summary, HasSubstr("plausible flange motion 0.4 mm"));
  PlausibilityFacts distance = facts;
  distance.pnp_distance_ratio = 1e-3;
  EXPECT_FALSE(Find(EvaluateQa(r, QaLimits(), &distance),
                    "plausible camera-target distance")->pass);
  distance.pnp_distance_ratio = 1e3;
  EXPECT_FALSE(Find(EvaluateQa(r, QaLimits(), &distance),
                    "plausible camera-target distance")->pass);
  PlausibilityFacts far = facts;
  far.farthest_m = 800.0;
  EXPECT_FALSE(Find(EvaluateQa(r, QaLimits(), &far),
                    "plausible distance from the base")->pass);
}

// The facts of a simulated scene under its true answer, against values
// computed here from the truth.
TEST(PlausibilityTest, FactsOfASimulatedScene) {
  SceneOptions options;
  options.setup = Setup::kEyeToHand;
  options.views = 12;
  options.use_joints = false;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(options, &dataset, &truth, &error)) << error;
  std::vector<ViewRecord> records;
  ComputeViewPoses(dataset, &records);
  const Rigid3d& robot_side = dataset.ground_truth->robot_side;
  const Rigid3d& world_side = dataset.ground_truth->world_side;
  const PlausibilityFacts f =
      ComputePlausibilityFacts(dataset, records, robot_side, world_side);
  EXPECT_NEAR(f.pnp_distance_ratio, 1.0, 0.01);
  double farthest = world_side.translation.norm();  // the camera
  double travel = 0.0;
  for (const Sample& s : dataset.samples) {
    farthest = std::max(
        farthest, (*s.base_from_flange * robot_side).translation.norm());
    travel = std::max(travel, (s.base_from_flange->translation -
                               dataset.samples[0].base_from_flange->translation)
                                  .norm());
  }
  EXPECT_NEAR(f.farthest_m, farthest, 1e-9);
  EXPECT_NEAR(f.flange_travel_m, travel, 1e-9);
}

}  // namespace
}  // namespace handeye
