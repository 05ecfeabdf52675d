// handeye <command> [--flags]: robot-world hand-eye calibration.
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "tools/cli/command_flags.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/stage.h"

namespace handeye {

void PrintError(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "handeye %s: %s\n", command.c_str(), message.c_str());
}

namespace {

std::vector<const Command*> AllCommands() {
  return {&CalibrateCommand(), &SimulateCommand(), &DetectCommand(), &ImportCommand(),
          &ReportCommand(), &BenchCommand(), &PlanCommand(),
          &DiagnoseCommand(), &VerifyCommand()};
}

void PrintUsage(FILE* out) {
  std::fprintf(out, "usage: handeye <command> [--flags]\n\ncommands:\n");
  for (const Command* command : AllCommands()) {
    std::fprintf(out, "  %-10s %s\n", command->name, command->summary);
  }
  std::fprintf(out, "\n'handeye <command> --help' lists a command's flags.\n");
}

}  // namespace
}  // namespace handeye

int main(int argc, char** argv) {
  using namespace handeye;
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 2;  // the command prints what the user needs
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    PrintUsage(argc < 2 ? stderr : stdout);
    return argc < 2 ? kExitBadInput : kExitOk;
  }
  const std::string name = argv[1];
  for (const Command* command : AllCommands()) {
    if (name != command->name) continue;
    bool help = false;
    std::string error;
    if (!ParseCommandFlags(argc, argv, 2, command->flags, &help, &error)) {
      PrintError(name, error + " (see 'handeye " + name + " --help')");
      return kExitBadInput;
    }
    if (help) {
      std::printf("usage: handeye %s [--flags]\n%s\n\nflags:\n%s", command->name,
                  command->summary, DescribeFlags(command->flags).c_str());
      return kExitOk;
    }
    // An allocation that fails anywhere in the command is unusable input
    // (a size no bound caught), never an abort.
    try {
      SetStage("starting");
      return command->run();
    } catch (const std::bad_alloc&) {
      PrintError(name, std::string("out of memory while ") + CurrentStage() +
                           ": the input is too large for this machine");
      return kExitBadInput;
    }
  }
  std::fprintf(stderr, "handeye: unknown command '%s'\n", name.c_str());
  PrintUsage(stderr);
  return kExitBadInput;
}
