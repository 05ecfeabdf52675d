// libFuzzer target for the ROS-Industrial importer
// (`import --from=industrial_calibration`): the parts of one input are
// cal_data.yaml, two pose files and a separate camera_intr.yaml and
// target.yaml (tests/fuzz/fuzz_files.h); two images exist.
//   bash scripts/fuzz.sh 600      # ten minutes per target
#include "tests/fuzz/importer_fuzzer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return handeye::fuzz::FuzzImporter(
      "industrial_calibration",
      {"cal_data.yaml", "poses/0.yaml", "poses/1.yaml", "camera_intr.yaml",
       "target.yaml"},
      {"images/0.png", "images/1.png"}, "", data, size);
}
