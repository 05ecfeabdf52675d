// libFuzzer target for the BMP (stb_image) decoder of io/vision/image_file.h:
// inputs with its signature, decoded to grey and to BGR
// (tests/fuzz/image_fuzz.h); seeds in tests/fuzz/seeds/bmp/.
#include "tests/fuzz/image_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (handeye::fuzzing::StartsWithAny(data, size, {"BM"}, 2)) {
    handeye::fuzzing::DecodeBothWays(data, size);
  }
  return 0;
}
