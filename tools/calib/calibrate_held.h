// Held parameters in the pipeline: the `--fix` list, the sentences the
// console and the report give for a direction the data do not determine
// and for a held value the data disagree with, and their result.yaml
// entries (`unobservable:`, `fixed:`).
#ifndef HANDEYE_TOOLS_CALIB_CALIBRATE_HELD_H_
#define HANDEYE_TOOLS_CALIB_CALIBRATE_HELD_H_

#include <string>
#include <vector>

#include "io/formats/result_io.h"
#include "refine/refinement.h"

namespace handeye {

// "NAME=VALUE[,NAME=VALUE...]" (values in the console's units: mm, deg,
// px). False with one line naming the entry when it is not of that form,
// the value is not a finite number, or a name repeats. Empty text: none.
bool ParseHeldValues(const std::string& text, std::vector<HeldValue>* out,
                     std::string* error);

// One sentence: what is not determined, which value was used and how to
// measure it, e.g. "Not determined by the data: flange_from_camera.tz -
// base_from_target.tz (the rotations all turn about one axis);
// flange_from_camera.tz was held at 71.20 mm (--fix); to set it, measure
// the camera's offset from the flange along that axis and give
// --fix=flange_from_camera.tz=<mm>."
std::string UnobservableSentence(const UnobservableDirection& direction);

// One sentence when the data disagree with the user's held values (empty
// when they agree or nothing was checked).
std::string HeldCheckSentence(const RefineSummary& summary);

// result.yaml's `unobservable:` and `fixed:` from the refinement.
void AddHeldToResult(const RefineSummary& summary, CalibrationResult* result);

// `options` with the values chosen for undetermined directions added as
// held values, and robot_noise auto's choice of model and answer, so that
// the leave-one-view-out refits hold what the full solve chose.
RefineOptions WithChosenValuesHeld(const RefineOptions& options,
                                   const RefineSummary& summary);

// The report's and the console's advice: the sentences above replace the
// motion advice (turning about another axis is not what such a robot can
// do; a measured value is).
void AddHeldAdvice(const RefineSummary& summary, ReportData* report);

// Whether `name` is held in `result` (its std is then 0 by construction).
bool IsHeldInResult(const CalibrationResult& result, const std::string& name);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CALIBRATE_HELD_H_
