#include "tools/calib/calibrate_conventions.h"

#include <cstdio>

#include "core/rotation.h"
#include "tools/calib/plausibility.h"

namespace handeye {

bool ConventionsHold(const std::string& dataset_path, const Dataset& dataset,
                     const std::vector<ViewRecord>& records,
                     const ClosedFormRun& chosen, DatasetDiagnosis* diagnosis,
                     std::string* refusal) {
  *diagnosis = DatasetDiagnosis();
  const bool inconsistent =
      chosen.summary.status == ClosedFormStatus::kInconsistent;
  if (!chosen.ok && !inconsistent) return true;  // degenerate: its own words
  DiagnoseOptions options;
  options.dataset_path = dataset_path;
  *diagnosis = DiagnoseViews(options, dataset, records);
  const Diagnosis& d = diagnosis->file.diagnosis;
  if (d.ranked.empty()) return !inconsistent;
  const InterpretationFit& as_given = d.ranked[d.as_given_index];
  const bool other_wins =
      d.as_given_index != 0 && d.Best().consistent &&
      (!as_given.consistent || !as_given.implausible.empty());
  if (!inconsistent && !other_wins) return true;
  char residual[160];
  std::snprintf(residual, sizeof(residual),
                "rotation %.3g deg, translation %.4g mm",
                as_given.rotation_rms * kRadToDeg,
                as_given.translation_rms * 1e3);
  const std::string head =
      inconsistent
          ? "the closed forms are inconsistent (" +
                std::string(ClosedFormMethodName(chosen.method)) +
                ": the residuals of the file as given, " + residual +
                ", are far above the noise)"
          : as_given.consistent
                ? "the file as given fits, but " + as_given.implausible +
                      "; another reading of its conventions fits as well "
                      "with plausible lengths"
                : "the data fit another reading of the file's conventions "
                  "far better than the file as given (" +
                      std::string(residual) + ")";
  *refusal = head + "; handeye diagnose: " + diagnosis->file.fix;
  return false;
}

bool AsGivenFitsBest(const DatasetDiagnosis& diagnosis) {
  const Diagnosis& d = diagnosis.file.diagnosis;
  return !d.ranked.empty() && d.as_given_index == 0;
}

std::string ConventionsFix(const QaVerdict& qa,
                           const DatasetDiagnosis& diagnosis) {
  std::string failed;
  for (const QaCheck& c : qa.checks) {
    if (IsPlausibilityCheck(c.name) && c.applies && !c.pass &&
        failed.empty()) {
      failed = c.name;
    }
  }
  if (failed.empty() || AsGivenFitsBest(diagnosis) ||
      diagnosis.file.diagnosis.ranked.empty()) {
    return "";
  }
  return "the check '" + failed + "' failed; handeye diagnose: " +
         diagnosis.file.fix;
}

}  // namespace handeye
