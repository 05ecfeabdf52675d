// libFuzzer target for the image decoder (io/vision/image_file.h) through
// its dispatch on the first bytes: any input, every format
// (tests/fuzz/image_fuzz.h). The per-format targets (tiff_fuzzer,
// webp_fuzzer, bmp_fuzzer, pnm_fuzzer) keep to one decoder.
//   bash scripts/fuzz.sh 600      # ten minutes per target
#include "tests/fuzz/image_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  handeye::fuzzing::DecodeBothWays(data, size);
  return 0;
}
