#include "tools/calib/calibrate_conventions.h"

#include "tools/calib/diagnose.h"
#include "tools/calib/plausibility.h"

namespace handeye {

bool ConventionsHold(const std::string& dataset_path, const Dataset& dataset,
                     const std::vector<ViewRecord>& records,
                     const ClosedFormRun& chosen, std::string* refusal) {
  const bool inconsistent =
      chosen.summary.status == ClosedFormStatus::kInconsistent;
  if (!chosen.ok && !inconsistent) return true;  // degenerate: its own words
  DiagnoseOptions options;
  options.dataset_path = dataset_path;
  const DatasetDiagnosis diagnosis = DiagnoseViews(options, dataset, records);
  const Diagnosis& d = diagnosis.file.diagnosis;
  if (d.ranked.empty()) return !inconsistent;
  const InterpretationFit& as_given = d.ranked[d.as_given_index];
  const bool other_wins =
      d.as_given_index != 0 && d.Best().consistent &&
      (!as_given.consistent || !as_given.implausible.empty());
  if (!inconsistent && !other_wins) return true;
  const std::string head =
      inconsistent
          ? "the closed forms are inconsistent (" +
                std::string(ClosedFormMethodName(chosen.method)) + ": " +
                chosen.summary.message + ")"
          : "the data fit another reading of the file's conventions far "
            "better than the file as given";
  *refusal = head + "; handeye diagnose: " + diagnosis.file.fix;
  return false;
}

std::string ConventionsFix(const QaVerdict& qa,
                           const std::string& dataset_path,
                           const Dataset& dataset,
                           const std::vector<ViewRecord>& records) {
  std::string failed;
  for (const QaCheck& c : qa.checks) {
    if (IsPlausibilityCheck(c.name) && c.applies && !c.pass &&
        failed.empty()) {
      failed = c.name;
    }
  }
  if (failed.empty()) return "";
  DiagnoseOptions options;
  options.dataset_path = dataset_path;
  const DatasetDiagnosis diagnosis = DiagnoseViews(options, dataset, records);
  const Diagnosis& d = diagnosis.file.diagnosis;
  if (d.ranked.empty() || d.as_given_index == 0 || !d.Best().consistent) {
    return "the check '" + failed + "' failed and no interpretation of the "
           "file's conventions fits better than the file as given: check "
           "the robot model, the target's size and the units";
  }
  return "the check '" + failed + "' failed; handeye diagnose: " +
         diagnosis.file.fix;
}

}  // namespace handeye
