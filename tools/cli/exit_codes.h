// Exit codes of the handeye command (io/formats/FORMATS.md).
#ifndef HANDEYE_TOOLS_CLI_EXIT_CODES_H_
#define HANDEYE_TOOLS_CLI_EXIT_CODES_H_

namespace handeye {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;       // anything else
inline constexpr int kExitBadInput = 2;      // unusable input or flags
inline constexpr int kExitUndetermined = 3;  // the data cannot determine it
inline constexpr int kExitQaFailed = 4;      // --qa_strict and the verdict failed
inline constexpr int kExitMoved = 4;  // verify: the camera (or target) moved

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_EXIT_CODES_H_
