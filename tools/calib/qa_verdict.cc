#include "tools/calib/qa_verdict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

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

}  // namespace

QaVerdict EvaluateQa(const CalibrationResult& result, const QaLimits& limits) {
  QaVerdict qa;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  QaCheck rms{"reprojection RMS", result.residuals.rms_px, limits.max_rms_px,
              "px", result.residuals.rms_px <= limits.max_rms_px, ""};
  int corners = 0;
  for (const ResultSampleResidual& s : result.residuals.samples) {
    corners += s.corners;
  }
  if (corners == 0) {
    rms.value = nan;
    rms.pass = false;
    rms.note = "no corners: the samples give target poses only";
  }
  qa.checks.push_back(rms);
  const std::vector<std::string> frames = {RobotSideName(result.setup),
                                           WorldSideName(result.setup)};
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
  int passed = 0;
  std::string failures;
  for (const QaCheck& c : qa.checks) {
    if (c.pass) {
      ++passed;
      continue;
    }
    char buffer[160];
    if (!c.note.empty()) {
      std::snprintf(buffer, sizeof(buffer), "%s not available (%s)",
                    c.name.c_str(), c.note.c_str());
    } else {
      std::snprintf(buffer, sizeof(buffer), "%s %.3g %s > %s %s",
                    c.name.c_str(), c.value, c.unit.c_str(),
                    FormatLimit(c.limit).c_str(), c.unit.c_str());
    }
    failures += (failures.empty() ? "" : "; ") + std::string(buffer);
  }
  qa.pass = passed == static_cast<int>(qa.checks.size());
  qa.summary = (qa.pass ? "PASS: " : "FAIL: ") + std::to_string(passed) +
               " of " + std::to_string(qa.checks.size()) + " checks pass" +
               (failures.empty() ? "" : " (" + failures + ")");
  return qa;
}

}  // namespace handeye
