// libFuzzer target for the OpenCV FileStorage reader (`import
// --from=opencv_pairs`): the input is the pairs file.
//   TARGETS=opencv_pairs bash scripts/fuzz.sh 600
#include "tests/fuzz/importer_fuzzer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return handeye::fuzz::FuzzImporter("opencv_pairs", {"pairs.yml"}, {},
                                     "pairs.yml", data, size);
}
