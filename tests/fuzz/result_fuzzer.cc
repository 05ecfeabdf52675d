// libFuzzer target for the result.yaml reader: any bytes must give either a
// result or one error line, never a crash, a hang or a sanitizer report.
//   bash scripts/fuzz.sh 600      # ten minutes per target
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/formats/result_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  handeye::CalibrationResult result;
  std::vector<std::string> warnings;
  std::string error;
  const bool ok = handeye::ParseResult(
      text, "/nonexistent-fuzz-dir/result.yaml", &result, &warnings, &error);
  if (!ok && error.empty()) __builtin_trap();  // a refusal must say why
  return 0;
}
