// The QA verdict's default limits (tools/calib/qa_verdict.h) and the
// plausibility guards' (tools/calib/plausibility.h), each probed on both
// sides at a factor 1.4 of the documented default (README, `--qa_*`): a
// default moved by a factor 2 either way turns one of the two verdicts.
// The defaults are written out here, not read from QaLimits.
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "tools/calib/plausibility.h"
#include "tools/calib/qa_verdict.h"

namespace handeye {
namespace {

constexpr double kBelow = 0.7, kAbove = 1.4;

// An eye-in-hand result that passes every check: 0.5 px over two views,
// every std row at 0.01 deg / 0.1 mm, no leave-one-out, no robot component.
CalibrationResult Base() {
  CalibrationResult r;
  r.setup = Setup::kEyeInHand;
  r.residuals.rms_px = 0.5;
  r.residuals.samples = {{"a", 0.5, 20, "used", ""},
                         {"b", 0.5, 20, "used", ""}};
  r.refined = RefinedSolution();
  Uncertainty u;
  for (const char* frame : {"flange_from_camera", "base_from_target"}) {
    for (const char* axis : {"x", "y", "z"}) {
      u.parameters.push_back(
          {std::string(frame) + ".r" + axis, 0.0, 0.01, "deg"});
      u.parameters.push_back(
          {std::string(frame) + ".t" + axis, 0.0, 0.1, "mm"});
    }
  }
  r.uncertainty = u;
  return r;
}

PlausibilityFacts GoodFacts() {
  PlausibilityFacts f;
  f.available = true;
  f.flange_turn_rad = 60.0 * M_PI / 180.0;
  f.flange_travel_m = 0.4;
  f.pnp_distance_ratio = 1.0;
  f.farthest_m = 1.2;
  f.farthest = "the camera";
  return f;
}

// The named check of the verdict of `r` under the default limits; absent
// (a plausibility check that does not apply): applies false.
QaCheck Evaluate(const CalibrationResult& r, const std::string& name,
                 const PlausibilityFacts* facts = nullptr) {
  const QaVerdict qa = EvaluateQa(r, QaLimits(), facts);
  for (const QaCheck& c : qa.checks) {
    if (c.name == name) return c;
  }
  QaCheck absent;
  absent.applies = false;
  return absent;
}

struct Probe {
  const char* check;
  double limit;       // the documented default
  bool upper;         // true: a value above the limit fails
  // Puts `value` into a passing result.
  std::function<void(double, CalibrationResult*, PlausibilityFacts*)> set;
};

void RobotNoise(const std::string& model, const std::string& name,
                const std::string& unit, double sigma, CalibrationResult* r) {
  NoiseModelInfo noise;
  noise.model = model;
  noise.chosen_by = "test";
  noise.components = {{"pixel", 0.3, 0.01, "px", true},
                      {name, sigma, 0.1 * sigma, unit, true}};
  r->noise = noise;
}

void PoseSamples(double rot_deg, double trans_mm, CalibrationResult* r) {
  r->residuals.samples.clear();
  for (int i = 0; i < 2; ++i) {
    ResultSampleResidual s;
    s.id = "p" + std::to_string(i);
    s.pose = true;
    s.rot_deg = rot_deg;
    s.trans_mm = trans_mm;
    r->residuals.samples.push_back(s);
  }
}

std::vector<Probe> Probes() {
  using R = CalibrationResult;
  using F = PlausibilityFacts;
  return {
      {"reprojection RMS", 1.0, true,
       [](double v, R* r, F*) {
         r->residuals.rms_px = v;
         for (auto& s : r->residuals.samples) s.rms_px = v;
       }},
      {"largest rotation std", 0.1, true,
       [](double v, R* r, F*) { r->uncertainty->parameters[4].stddev = v; }},
      {"largest translation std", 1.0, true,
       [](double v, R* r, F*) { r->uncertainty->parameters[7].stddev = v; }},
      {"sigma vs leave-one-out scatter", 0.5, false,
       [](double v, R* r, F*) {
         for (ResultParameter& p : r->uncertainty->parameters) {
           p.jackknife_std = p.stddev;
         }
         ResultParameter& p = r->uncertainty->parameters[3];
         p.jackknife_std = p.stddev / v;
       }},
      {"pose residual rotation RMS", 0.5, true,
       [](double v, R* r, F*) { PoseSamples(v, 1.0, r); }},
      {"pose residual translation RMS", 5.0, true,
       [](double v, R* r, F*) { PoseSamples(0.1, v, r); }},
      {"robot error rotation", 0.5, true,
       [](double v, R* r, F*) {
         RobotNoise("pose", "robot.rotation", "deg", v, r);
       }},
      {"robot error translation", 5.0, true,
       [](double v, R* r, F*) {
         RobotNoise("pose", "robot.translation", "mm", v, r);
       }},
      {"robot error joints", 0.1, true,
       [](double v, R* r, F*) {
         RobotNoise("joints", "robot.joint3", "deg", v, r);
       }},
      // The plausible robot noise: above any robot's, in deg and in mm.
      {"plausible robot noise", 1.0, true,
       [](double v, R* r, F*) {
         RobotNoise("pose", "robot.rotation", "deg", v, r);
       }},
      {"plausible robot noise", 10.0, true,
       [](double v, R* r, F*) {
         RobotNoise("pose", "robot.translation", "mm", v, r);
       }},
      {"plausible flange motion", 3.0, false,
       [](double v, R*, F* f) { f->flange_travel_m = 1e-3 * v; }},
      {"plausible camera-target distance", 2.0, true,
       [](double v, R*, F* f) { f->pnp_distance_ratio = v; }},
      // Symmetric: a ratio below 1 / 2 fails too (the value probed is
      // 1 / ratio).
      {"plausible camera-target distance", 2.0, true,
       [](double v, R*, F* f) { f->pnp_distance_ratio = 1.0 / v; }},
      {"plausible distance from the base", 20e3, true,
       [](double v, R*, F* f) { f->farthest_m = 1e-3 * v; }},
  };
}

TEST(DecisionLimitsTest, EachDefaultLimitDecidesBetweenItsTwoSides) {
  for (const Probe& p : Probes()) {
    SCOPED_TRACE(std::string(p.check) + " at limit " +
                 std::to_string(p.limit));
    for (const double factor : {kBelow, kAbove}) {
      CalibrationResult r = Base();
      PlausibilityFacts f = GoodFacts();
      p.set(factor * p.limit, &r, &f);
      const QaCheck c = Evaluate(r, p.check, &f);
      ASSERT_TRUE(c.applies) << factor;
      EXPECT_EQ(c.pass, (factor < 1.0) == p.upper)
          << factor << " x the limit: value " << c.value;
    }
  }
}

// The flange check applies once the flange turns 20 deg: 14 deg is too
// little motion to judge, 28 deg is enough (with 1 mm of travel it fails).
TEST(DecisionLimitsTest, FlangeCheckAppliesFromTwentyDegrees) {
  for (const double factor : {kBelow, kAbove}) {
    PlausibilityFacts f = GoodFacts();
    f.flange_turn_rad = factor * 20.0 * M_PI / 180.0;
    f.flange_travel_m = 1e-3;
    const QaCheck c = Evaluate(Base(), "plausible flange motion", &f);
    EXPECT_EQ(c.applies, factor > 1.0) << factor;
    if (c.applies) EXPECT_FALSE(c.pass);
  }
}

}  // namespace
}  // namespace handeye
