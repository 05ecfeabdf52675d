// The stage a command is in ("reading the dataset", "calibrating", ...),
// named when the command boundary (handeye_main.cc) turns an allocation
// failure into exit code 2 instead of an abort.
#ifndef HANDEYE_TOOLS_CLI_STAGE_H_
#define HANDEYE_TOOLS_CLI_STAGE_H_

namespace handeye {

// `stage` must outlive the command (a string literal).
void SetStage(const char* stage);
const char* CurrentStage();

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_STAGE_H_
