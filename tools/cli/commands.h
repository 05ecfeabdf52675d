// The handeye subcommands. Each returns an exit code (tools/cli/exit_codes.h)
// and prints user errors as one line on stderr.
#ifndef HANDEYE_TOOLS_CLI_COMMANDS_H_
#define HANDEYE_TOOLS_CLI_COMMANDS_H_

#include <filesystem>
#include <string>
#include <vector>

namespace handeye {

struct Command {
  const char* name;
  const char* summary;
  std::vector<std::string> flags;  // the flags it accepts
  int (*run)();
};

const Command& CalibrateCommand();
const Command& SimulateCommand();
const Command& ImportCommand();
const Command& DetectCommand();
const Command& BenchCommand();
const Command& ReportCommand();
const Command& PlanCommand();
const Command& DiagnoseCommand();
const Command& VerifyCommand();

// The image path of a sample of `dataset_path`, rewritten to be valid in
// a dataset written to `out_dir`: relative to it when both are on one tree,
// else absolute (tools/cli/command_detect.cc).
std::string RebaseImagePath(const std::string& dataset_path,
                            const std::string& image,
                            const std::filesystem::path& out_dir);

// One line "handeye <command>: <message>" on stderr.
void PrintError(const std::string& command, const std::string& message);

// "warning: <message>" lines on stderr, one per cause: messages differing
// only in their location and parenthesised numbers are printed once with
// "(and N more like it)" (print_warnings.cc).
void PrintWarnings(const std::vector<std::string>& warnings);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_COMMANDS_H_
