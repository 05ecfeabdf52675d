// libFuzzer target for the dataset reader: any bytes must give either a
// dataset or one error line, never a crash, a hang or a sanitizer report.
//   scripts/fuzz.sh 600      # ten minutes
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/formats/dataset_io.h"
#include "io/formats/result_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  handeye::Dataset dataset;
  std::vector<std::string> warnings;
  std::string error;
  // Image paths resolve against a directory that does not exist, so the
  // reader never touches real files.
  const bool ok = handeye::ParseDataset(text, "/nonexistent-fuzz-dir/dataset.yaml",
                                        &dataset, &warnings, &error);
  if (!ok && error.empty()) __builtin_trap();  // a refusal must say why
  if (ok) {
    // What was read must write and read back.
    const std::string again = handeye::DatasetToYaml(dataset);
    handeye::Dataset round_trip;
    if (!handeye::ParseDataset(again, "/nonexistent-fuzz-dir/dataset.yaml",
                               &round_trip, nullptr, &error) &&
        error.find("image") == std::string::npos) {
      __builtin_trap();
    }
  }
  handeye::CalibrationResult result;
  handeye::ParseResult(text, "/nonexistent-fuzz-dir/result.yaml", &result,
                       &warnings, &error);
  return 0;
}
