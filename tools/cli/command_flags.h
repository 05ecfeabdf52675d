// Strict command-line parsing for the handeye subcommands. gflags holds the
// values; this parser accepts only the flags a subcommand declares, so that a
// flag of another command or a typo is refused with one line and exit code 2
// instead of being ignored (gflags' own parser would exit with code 1).
#ifndef HANDEYE_TOOLS_CLI_COMMAND_FLAGS_H_
#define HANDEYE_TOOLS_CLI_COMMAND_FLAGS_H_

#include <string>
#include <vector>

namespace handeye {

// Parses argv[first..argc) as --name=value, --name value (non-bool flags),
// --name / --noname (bool flags). Every name must be in `allowed` (gflags
// flags defined somewhere in the binary). Returns false with `error` naming
// the flag and what is wrong. Sets *help when --help is given.
bool ParseCommandFlags(int argc, char** argv, int first,
                       const std::vector<std::string>& allowed, bool* help,
                       std::string* error);

// One line per allowed flag: --name (default): description.
std::string DescribeFlags(const std::vector<std::string>& allowed);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_COMMAND_FLAGS_H_
