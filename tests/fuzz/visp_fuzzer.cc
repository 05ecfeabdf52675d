// libFuzzer target for the ViSP importer (`import --from=visp`): the parts
// of one input are a camera .xml, two robot poses, a camera_from_target pose
// and the chessboard text (tests/fuzz/fuzz_files.h); two images exist.
//   bash scripts/fuzz.sh 600      # ten minutes per target
#include "tests/fuzz/importer_fuzzer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return handeye::fuzz::FuzzImporter(
      "visp",
      {"camera.xml", "pose_rPe_1.yaml", "pose_rPe_2.yaml", "pose_cPo_1.yaml",
       "chessboard-data.txt"},
      {"image-1.png", "image-2.png"}, "", data, size);
}
