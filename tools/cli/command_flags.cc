#include "tools/cli/command_flags.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <gflags/gflags.h>

namespace handeye {

namespace {
// Flags that may be given more than once: their values are joined with ';'.
bool IsRepeatable(const std::string& name) { return name == "point_mm"; }

bool IsAllowed(const std::vector<std::string>& allowed,
               const std::string& name) {
  return std::find(allowed.begin(), allowed.end(), name) != allowed.end();
}
}  // namespace

bool ParseCommandFlags(int argc, char** argv, int first,
                       const std::vector<std::string>& allowed, bool* help,
                       std::string* error) {
  *help = false;
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h" || arg == "--helpfull") {
      *help = true;
      continue;
    }
    if (arg.rfind("--", 0) != 0 || arg.size() == 2) {
      *error = "unexpected argument '" + arg + "' (flags are --name=value)";
      return false;
    }
    arg = arg.substr(2);
    std::string name = arg, value;
    bool has_value = false;
    const size_t eq = arg.find('=');
    if (eq != std::string::npos) {
      name = arg.substr(0, eq);
      value = arg.substr(eq + 1);
      has_value = true;
    }
    gflags::CommandLineFlagInfo info;
    bool known = IsAllowed(allowed, name) &&
                 gflags::GetCommandLineFlagInfo(name.c_str(), &info);
    if (!known && !has_value && name.rfind("no", 0) == 0) {
      // --noflag for a bool flag.
      const std::string base = name.substr(2);
      if (IsAllowed(allowed, base) &&
          gflags::GetCommandLineFlagInfo(base.c_str(), &info) &&
          info.type == "bool") {
        name = base;
        value = "false";
        has_value = true;
        known = true;
      }
    }
    if (!known) {
      *error = "unknown flag --" + name;
      return false;
    }
    if (!has_value) {
      if (info.type == "bool") {
        value = "true";
      } else if (i + 1 < argc) {
        value = argv[++i];
      } else {
        *error = "flag --" + name + " needs a value";
        return false;
      }
    }
    std::string current;
    if (IsRepeatable(name) &&
        gflags::GetCommandLineOption(name.c_str(), &current) &&
        !current.empty()) {
      value = current + ";" + value;
    }
    if (gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
      *error = "invalid value '" + value + "' for flag --" + name + " (" +
               info.type + " expected)";
      return false;
    }
  }
  return true;
}

namespace {

// A double flag's default as it is written in the source (gflags prints
// 17 significant digits: 0.10000000000000001): the shortest of %.15g ..
// %.17g that reads back to the same double.
std::string DefaultText(const gflags::CommandLineFlagInfo& info) {
  if (info.default_value.empty()) return "\"\"";
  if (info.type != "double") return info.default_value;
  char* end = nullptr;
  const double v = std::strtod(info.default_value.c_str(), &end);
  if (end == info.default_value.c_str()) return info.default_value;
  for (int digits = 15; digits <= 17; ++digits) {
    char text[64];
    std::snprintf(text, sizeof(text), "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) return text;
  }
  return info.default_value;
}

}  // namespace

std::string DescribeFlags(const std::vector<std::string>& allowed) {
  std::ostringstream out;
  for (const std::string& name : allowed) {
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(name.c_str(), &info)) continue;
    out << "  --" << name << " (default: " << DefaultText(info)
        << ")\n      " << info.description << "\n";
  }
  return out.str();
}

}  // namespace handeye
