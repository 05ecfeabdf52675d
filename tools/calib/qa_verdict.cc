#include "tools/calib/qa_verdict.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "io/report/report_html.h"
#include "tools/calib/plausibility.h"

namespace handeye {
namespace {

struct UnitScale {
  const char* unit;
  double to_report;  // factor to the report's unit (deg, mm)
};
constexpr UnitScale kAngleUnits[] = {{"deg", 1.0}, {"rad", 180.0 / M_PI}};
constexpr UnitScale kLengthUnits[] = {{"mm", 1.0}, {"m", 1e3}};

// The largest std among the <frame>.<suffix> rows of the uncertainty, in
// the report's unit. *found: some row matched; *bad_unit: the name of a
// matching row whose unit is none of `units` (then the value is not used).
double LargestStd(const Uncertainty& u, const std::vector<std::string>& frames,
                  const char* const (&suffixes)[3],
                  const UnitScale (&units)[2], bool* found,
                  std::string* bad_unit) {
  double largest = 0.0;
  *found = false;
  for (const ResultParameter& p : u.parameters) {
    for (const std::string& frame : frames) {
      for (const char* suffix : suffixes) {
        if (p.name != frame + "." + suffix) continue;
        const UnitScale* scale = nullptr;
        for (const UnitScale& s : units) {
          if (p.unit == s.unit) scale = &s;
        }
        if (scale == nullptr) {
          if (bad_unit->empty()) *bad_unit = p.name + " in '" + p.unit + "'";
          continue;
        }
        largest = std::max(largest, p.stddev * scale->to_report);
        *found = true;
      }
    }
  }
  return largest;
}

std::string FormatLimit(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  return buffer;
}

constexpr char kSigmaRatioCheck[] = "sigma vs leave-one-out scatter";

// The smallest std / jackknife_std over the rx .. tz rows of `frames`.
QaCheck SigmaRatioCheck(const CalibrationResult& result,
                        const std::vector<std::string>& frames,
                        double min_ratio) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  QaCheck check{kSigmaRatioCheck, nan, min_ratio, "ratio", true, ""};
  const char* const axes[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  double smallest = std::numeric_limits<double>::infinity();
  std::string worst;
  int found = 0;
  if (result.uncertainty.has_value()) {
    for (const ResultParameter& p : result.uncertainty->parameters) {
      bool component = false;
      for (const std::string& frame : frames) {
        for (const char* axis : axes) component |= p.name == frame + "." + axis;
      }
      if (!component || !p.jackknife_std.has_value()) continue;
      ++found;
      if (!(*p.jackknife_std > 0.0)) continue;  // no scatter: nothing to miss
      // A held parameter (result.yaml `fixed:`) is not uncertain.
      bool held = false;
      for (const ResultHeldValue& f : result.fixed) held |= f.name == p.name;
      if (held) continue;
      const double ratio = p.stddev / *p.jackknife_std;
      if (ratio < smallest) {
        smallest = ratio;
        worst = p.name;
      }
    }
  }
  if (found < 6 * static_cast<int>(frames.size())) {
    check.applies = false;
    check.note = !result.uncertainty.has_value()
                     ? "no covariance to compare"
                     : "leave-one-out did not run (or a fold failed): no "
                       "jackknife scatter";
    return check;
  }
  if (worst.empty()) {
    check.applies = false;
    check.note = "the leave-one-out solutions do not scatter";
    return check;
  }
  check.value = smallest;
  check.pass = smallest >= min_ratio;
  check.note = "smallest at " + worst;
  return check;
}

// RMS over the used pose-only samples of their rotation and translation
// residual; n/a without such samples.
void AddPoseChecks(const CalibrationResult& result, const QaLimits& limits,
                   std::vector<QaCheck>* checks) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double rot = 0.0, trans = 0.0;
  int n = 0;
  for (const ResultSampleResidual& s : result.residuals.samples) {
    if (!s.pose || s.status != "used") continue;
    rot += s.rot_deg * s.rot_deg;
    trans += s.trans_mm * s.trans_mm;
    ++n;
  }
  QaCheck r{"pose residual rotation RMS", nan, limits.max_pose_rotation_deg,
            "deg", true, ""};
  QaCheck t{"pose residual translation RMS", nan,
            limits.max_pose_translation_mm, "mm", true, ""};
  for (QaCheck* c : {&r, &t}) {
    if (n == 0) {
      c->applies = false;
      c->note = "no pose-only samples";
    }
  }
  if (n > 0) {
    r.value = std::sqrt(rot / n);
    t.value = std::sqrt(trans / n);
    r.pass = r.value <= r.limit;
    t.pass = t.value <= t.limit;
  }
  checks->push_back(r);
  checks->push_back(t);
}

// The estimated robot error against its limits, each component read in
// its own unit (deg or rad, mm or m; another unit makes the check "not
// available", never a pass); n/a without an estimated robot component
// (none, or fixed by a flag). The joint check takes the largest sigma of
// the revolute joints robot.joint1 .. N (a prismatic joint's mm is not an
// angle and is not compared).
void AddRobotChecks(const CalibrationResult& result, const QaLimits& limits,
                    std::vector<QaCheck>* checks) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const struct {
    const char* component;  // a name, or a prefix ending in "joint"
    const char* name;
    double limit;
    const char* unit;
  } specs[3] = {{"robot.rotation", "robot error rotation",
                 limits.max_robot_rotation_deg, "deg"},
                {"robot.translation", "robot error translation",
                 limits.max_robot_translation_mm, "mm"},
                {"robot.joint", "robot error joints",
                 limits.max_robot_joint_deg, "deg"}};
  const bool joints =
      result.noise.has_value() && result.noise->model == "joints";
  for (const auto& spec : specs) {
    const std::string component = spec.component;
    const bool joint_spec = component == "robot.joint";
    if (joint_spec != joints) continue;  // the checks of the model in use
    const bool angle = std::string(spec.unit) == "deg";
    QaCheck c{spec.name, nan, spec.limit, spec.unit, true, ""};
    bool found = false;
    std::string bad_unit;
    double largest = 0.0;
    if (result.noise.has_value()) {
      for (const ResultNoiseComponent& n : result.noise->components) {
        if (!n.estimated) continue;
        const bool match =
            joint_spec ? n.name.rfind(component, 0) == 0 &&
                             n.name.size() > component.size() &&
                             std::isdigit(static_cast<unsigned char>(
                                 n.name[component.size()]))
                       : n.name == component;
        if (!match) continue;
        if (joint_spec && (n.unit == "mm" || n.unit == "m")) continue;
        const UnitScale* scale = nullptr;
        for (const UnitScale& u : angle ? kAngleUnits : kLengthUnits) {
          if (n.unit == u.unit) scale = &u;
        }
        if (scale == nullptr) {
          if (bad_unit.empty()) bad_unit = n.name + " in '" + n.unit + "'";
          continue;
        }
        largest = std::max(largest, n.sigma * scale->to_report);
        found = true;
      }
    }
    if (!bad_unit.empty()) {
      c.pass = false;
      c.note = "unknown unit: " + bad_unit;
    } else if (!found) {
      c.applies = false;
      c.note = "no estimated robot component";
    } else {
      c.value = largest;
      c.pass = c.value <= c.limit;
    }
    checks->push_back(c);
  }
}

// What a failing check says about the cause. With a camera model that
// has no lens distortion (CameraModelSuspect), the estimated robot error
// and a sigma below the jackknife scatter point at the camera model first.
const char* CauseOf(const QaCheck& c, bool camera_suspect,
                    bool conventions_fit) {
  const std::string& n = c.name;
  if (IsPlausibilityCheck(n)) {
    return conventions_fit ? kConventionsClearedCause : kConventionsCause;
  }
  if (camera_suspect &&
      (n.rfind("robot error", 0) == 0 || n == kSigmaRatioCheck)) {
    return "camera model (no lens distortion)";
  }
  if (n.rfind("robot error", 0) == 0) return "robot";
  if (n.rfind("reprojection RMS", 0) == 0 ||
      n.rfind("pose residual", 0) == 0) {
    return "camera";
  }
  return "data";
}

// The frames whose rows the std and sigma checks read: the two unknowns,
// or for a refined camera rig every camera's unknown, the shared one and
// every derived camera-to-camera transform.
std::vector<std::string> CheckedFrames(const CalibrationResult& result) {
  if (result.rig.has_value() && !result.rig->refined.empty()) {
    std::vector<std::string> frames;
    for (const NamedTransform& t : result.rig->refined) {
      frames.push_back(t.name);
    }
    for (const NamedTransform& t : result.rig->derived) {
      frames.push_back(t.name);
    }
    return frames;
  }
  return {RobotSideName(result.setup), WorldSideName(result.setup)};
}

// A camera rig: the reprojection RMS of each camera over its used views
// (rows "<sample>/<camera id>"), pooled over their corners.
void AddRigReprojectionChecks(const CalibrationResult& result,
                              const QaLimits& limits,
                              std::vector<QaCheck>* checks) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<NamedTransform>& unknowns =
      result.rig->refined.empty() ? result.rig->closed_form
                                  : result.rig->refined;
  for (size_t k = 0; k + 1 < unknowns.size(); ++k) {
    const std::string& name = unknowns[k].name;
    const size_t at = name.find("_from_");
    const std::string id =
        at == std::string::npos ? name : name.substr(at + 6);
    double sum = 0.0;
    int corners = 0;
    for (const ResultSampleResidual& s : result.residuals.samples) {
      const size_t slash = s.id.rfind('/');
      if (slash == std::string::npos || s.id.substr(slash + 1) != id ||
          s.status != "used") {
        continue;
      }
      sum += s.rms_px * s.rms_px * s.corners;
      corners += s.corners;
    }
    QaCheck c{"reprojection RMS (camera " + id + ")", nan, limits.max_rms_px,
              "px", true, ""};
    if (corners == 0) {
      c.applies = false;
      c.note = "no corners: the views give target poses only";
    } else {
      c.value = std::sqrt(sum / corners);
      c.pass = c.value <= c.limit;
    }
    checks->push_back(c);
  }
}

}  // namespace

QaVerdict EvaluateQa(const CalibrationResult& result, const QaLimits& limits,
                     const PlausibilityFacts* facts) {
  QaVerdict qa;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (result.rig.has_value()) {
    AddRigReprojectionChecks(result, limits, &qa.checks);
  } else {
    QaCheck rms{"reprojection RMS", result.residuals.rms_px,
                limits.max_rms_px, "px",
                result.residuals.rms_px <= limits.max_rms_px, ""};
    int corners = 0;
    for (const ResultSampleResidual& s : result.residuals.samples) {
      corners += s.corners;
    }
    if (corners == 0) {
      rms.value = nan;
      rms.pass = true;
      rms.applies = false;
      rms.note = "no corners: the samples give target poses only";
    }
    qa.checks.push_back(rms);
  }
  const std::vector<std::string> frames = CheckedFrames(result);
  const char* const rotations[3] = {"rx", "ry", "rz"};
  const char* const translations[3] = {"tx", "ty", "tz"};
  const struct {
    const char* name;
    const char* const (&suffixes)[3];
    const UnitScale (&units)[2];
    double limit;
    const char* unit;
  } std_checks[2] = {{"largest rotation std", rotations, kAngleUnits,
                      limits.max_rotation_std_deg, "deg"},
                     {"largest translation std", translations, kLengthUnits,
                      limits.max_translation_std_mm, "mm"}};
  for (const auto& spec : std_checks) {
    QaCheck check{spec.name, nan, spec.limit, spec.unit, false, ""};
    bool found = false;
    std::string bad_unit;
    if (result.uncertainty.has_value()) {
      check.value = LargestStd(*result.uncertainty, frames, spec.suffixes,
                               spec.units, &found, &bad_unit);
    }
    if (!bad_unit.empty()) {
      check.value = nan;
      check.note = "unknown unit: " + bad_unit;
    } else if (!found) {
      check.value = nan;
      check.note = !result.refined.has_value()
                       ? "no covariance: refinement off"
                       : "no covariance: the refinement could not compute it";
    } else {
      check.pass = check.value <= spec.limit;
    }
    qa.checks.push_back(check);
  }
  qa.checks.push_back(SigmaRatioCheck(result, frames, limits.min_sigma_ratio));
  AddPoseChecks(result, limits, &qa.checks);
  AddRobotChecks(result, limits, &qa.checks);
  AddPlausibilityChecks(result, facts, limits, &qa.checks);
  int passed = 0;
  int not_applicable = 0;
  std::string failures;
  std::vector<std::string> causes;
  const bool camera_suspect =
      result.noise.has_value() && result.noise->model != "none" &&
      CameraModelSuspect(result);
  for (const QaCheck& c : qa.checks) {
    if (!c.applies) {
      ++not_applicable;
      continue;
    }
    if (c.pass) {
      ++passed;
      continue;
    }
    const char* cause =
        CauseOf(c, camera_suspect, facts != nullptr && facts->conventions_fit);
    if (std::find(causes.begin(), causes.end(), cause) == causes.end()) {
      causes.push_back(cause);
    }
    char buffer[160];
    if (c.name == kSigmaRatioCheck) {
      std::snprintf(buffer, sizeof(buffer), "%s %.3g < %s, %s",
                    c.name.c_str(), c.value, FormatLimit(c.limit).c_str(),
                    c.note.c_str());
    } else if (IsPlausibilityCheck(c.name) && c.note.empty()) {
      std::snprintf(buffer, sizeof(buffer), "%s %.3g %s (limit %s %s)",
                    c.name.c_str(), c.value, c.unit.c_str(),
                    FormatLimit(c.limit).c_str(), c.unit.c_str());
    } else if (!c.note.empty()) {
      std::snprintf(buffer, sizeof(buffer), "%s not available (%s)",
                    c.name.c_str(), c.note.c_str());
    } else {
      std::snprintf(buffer, sizeof(buffer), "%s %.3g %s > %s %s",
                    c.name.c_str(), c.value, c.unit.c_str(),
                    FormatLimit(c.limit).c_str(), c.unit.c_str());
    }
    failures += (failures.empty() ? "" : "; ") + std::string(buffer);
  }
  const int applicable = static_cast<int>(qa.checks.size()) - not_applicable;
  qa.pass = passed == applicable;
  qa.summary = (qa.pass ? "PASS: " : "FAIL: ") + std::to_string(passed) +
               " of " + std::to_string(applicable) + " checks pass" +
               (not_applicable > 0
                    ? ", " + std::to_string(not_applicable) + " n/a"
                    : std::string()) +
               (failures.empty() ? "" : " (" + failures + ")");
  if (!causes.empty()) {
    std::string list;
    for (size_t i = 0; i < causes.size(); ++i) {
      list += (i == 0 ? "" : i + 1 == causes.size() ? " and " : ", ") +
              std::string("the ") + causes[i];
    }
    qa.summary += "; cause: " + list;
  }
  return qa;
}

}  // namespace handeye
