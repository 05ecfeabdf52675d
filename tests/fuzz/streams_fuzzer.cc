// libFuzzer target for the time-stamped stream importer (`import
// --from=streams`): the input is robot.csv and camera.csv, split at a
// "\n--8<--\n" line (tests/fuzz/fuzz_files.h). Each input is imported twice:
// with the clock offset estimated, and with it fixed (the pairing path).
//   TARGETS=streams bash scripts/fuzz.sh 600
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/import/import_streams.h"
#include "tests/fuzz/fuzz_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;  // NOLINT
  static fuzz::ScratchDir* dir = new fuzz::ScratchDir();
  dir->Reset(std::string(reinterpret_cast<const char*>(data), size),
             {"robot.csv", "camera.csv"}, {});
  const std::string robot = (dir->path() / "robot.csv").string();
  const std::string camera = (dir->path() / "camera.csv").string();
  for (int fixed = 0; fixed < 2; ++fixed) {
    StreamImportOptions options;
    options.max_samples = 20;
    if (fixed) options.time_offset_s = 0.01;
    Dataset dataset;
    StreamImportSummary summary;
    std::vector<std::string> notes;
    std::string error;
    const bool ok = ImportStreams(robot, camera, options, &dataset, &summary,
                                  &notes, &error);
    if (!ok && error.empty()) __builtin_trap();  // a refusal must say why
    if (ok && dataset.samples.empty()) __builtin_trap();
  }
  return 0;
}
