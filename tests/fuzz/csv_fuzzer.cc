// libFuzzer target for the CSV importer (`import --from=csv`): the input is
// the poses file; images/1.png and images/2.png exist next to it.
//   bash scripts/fuzz.sh 600      # ten minutes per target
#include "tests/fuzz/importer_fuzzer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return handeye::fuzz::FuzzImporter("csv", {"poses.csv"},
                                     {"images/1.png", "images/2.png"},
                                     "poses.csv", data, size);
}
