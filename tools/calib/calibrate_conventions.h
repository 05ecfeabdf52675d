// calibrate's guard on the data's conventions: when the closed forms are
// inconsistent, or the file as given fits far worse than another
// interpretation of its conventions, the refusal names the fix the
// diagnosis (tools/calib/diagnose.h) finds, in the file's terms.
#ifndef HANDEYE_TOOLS_CALIB_CALIBRATE_CONVENTIONS_H_
#define HANDEYE_TOOLS_CALIB_CALIBRATE_CONVENTIONS_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "io/formats/report_data.h"
#include "tools/calib/diagnose.h"
#include "tools/calib/pipeline.h"

namespace handeye {

// True when the data fit the file's conventions: the chosen closed form is
// not inconsistent, and the diagnosis ranks the file as given first, or
// second to an interpretation that fits no better by the data alone and
// has the same plausibility. Otherwise false with *refusal: one line with
// the closed form's finding and the winning interpretation's fix (or that
// no interpretation fits, and the likely causes).
// *diagnosis gets the diagnosis (empty when the closed form is degenerate).
bool ConventionsHold(const std::string& dataset_path, const Dataset& dataset,
                     const std::vector<ViewRecord>& records,
                     const ClosedFormRun& chosen, DatasetDiagnosis* diagnosis,
                     std::string* refusal);

// True when the diagnosis ranks the file as given first.
bool AsGivenFitsBest(const DatasetDiagnosis& diagnosis);

// "" when no plausibility check of `qa` fails (tools/calib/plausibility.h)
// or the diagnosis ranks the file as given first (the conventions are not
// the cause then); else the check and the diagnosis's fix.
std::string ConventionsFix(const QaVerdict& qa,
                           const DatasetDiagnosis& diagnosis);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CALIBRATE_CONVENTIONS_H_
