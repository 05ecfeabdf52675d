// The report's "next views" (tools/calib/report_builder.h): when the QA
// verdict fails on a standard deviation, the plan of tools/calib/plan.h
// over the neighbourhood of the dataset's own views, from the answer's own
// noise model and covariance (PlanProblemOfCalibration).
#include <cmath>
#include <string>
#include <vector>

#include "tools/calib/plan.h"
#include "tools/calib/report_builder.h"

namespace handeye {

bool QaFailsOnStd(const QaVerdict& qa) {
  for (const QaCheck& c : qa.checks) {
    const bool is_std = c.name == "largest rotation std" ||
                        c.name == "largest translation std";
    // A check that could not be evaluated (a note) is no sigma failure:
    // there is no covariance to plan from.
    if (is_std && !c.pass && c.note.empty() && std::isfinite(c.value)) {
      return true;
    }
  }
  return false;
}

NextViews SuggestNextViewsForReport(const Dataset& dataset,
                                    const std::vector<ViewRecord>& records,
                                    const RefineResult& refined,
                                    const RefineSummary& summary,
                                    const QaLimits& limits, int count) {
  NextViews next;
  next.present = true;
  PlanOptions options;
  options.count = count;
  options.max_rotation_std_deg = limits.max_rotation_std_deg;
  options.max_translation_std_mm = limits.max_translation_std_mm;
  // The answer's own state: its kept views, estimate, noise model and
  // covariance.
  PlanProblem problem;
  PlanResult plan;
  std::string error;
  if (!PlanProblemOfCalibration(dataset, records, refined, summary, &problem,
                                &error)) {
    next.notes.push_back("no suggestion: " + error);
    return next;
  }
  if (!SuggestNextViews(problem, options, /*seed=*/1, &plan, &error)) {
    next.notes.push_back("no suggestion: " + error);
    return next;
  }
  next.current_max_rotation_std_deg = plan.current.max_rotation_std_deg;
  next.current_max_translation_std_mm = plan.current.max_translation_std_mm;
  std::vector<std::string> notes = plan.notes;
  const std::string kCandidates = "candidates: ";
  if (!notes.empty() && notes.front().rfind(kCandidates, 0) == 0) {
    next.candidates = notes.front().substr(kCandidates.size());
    notes.erase(notes.begin());
  }
  next.notes = notes;
  for (const PlannedView& p : plan.selected) {
    SuggestedView v;
    v.id = p.id;
    v.base_from_flange = p.base_from_flange;
    if (p.joints.has_value()) v.joints = *p.joints;
    v.corners = p.corners;
    v.max_rotation_std_deg = p.sigmas.max_rotation_std_deg;
    v.max_translation_std_mm = p.sigmas.max_translation_std_mm;
    next.views.push_back(v);
  }
  return next;
}

}  // namespace handeye
