// Warnings on stderr, one line per cause: the reader warns once per key
// (a dataset of 40 poses written with 6 digits warns 40 times that a
// rotation was re-orthonormalised), so messages that differ only in their
// location and the numbers in parentheses are printed once, with a count.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "tools/cli/commands.h"

namespace handeye {

namespace {

// The message without its "file:line: key: " location and without
// parenthesised parts: what it says, not where or how much.
std::string CauseOf(const std::string& message) {
  const size_t paren = message.find('(');
  const size_t cut = message.rfind(": ", paren == std::string::npos
                                             ? std::string::npos
                                             : paren);
  std::string cause =
      cut == std::string::npos ? message : message.substr(cut + 2);
  std::string out;
  int depth = 0;
  for (char c : cause) {
    if (c == '(') ++depth;
    if (depth == 0) out += c;
    if (c == ')' && depth > 0) --depth;
  }
  return out;
}

}  // namespace

void PrintWarnings(const std::vector<std::string>& warnings) {
  std::map<std::string, int> count;
  for (const std::string& w : warnings) ++count[CauseOf(w)];
  std::map<std::string, bool> printed;
  for (const std::string& w : warnings) {
    const std::string cause = CauseOf(w);
    if (printed[cause]) continue;
    printed[cause] = true;
    const int n = count[cause];
    if (n == 1) {
      std::fprintf(stderr, "warning: %s\n", w.c_str());
    } else {
      std::fprintf(stderr, "warning: %s (and %d more like it)\n", w.c_str(),
                   n - 1);
    }
  }
}

}  // namespace handeye
