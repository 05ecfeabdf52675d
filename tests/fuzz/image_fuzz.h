// The image fuzz targets' check (image_fuzzer.cc and the per-format
// targets): the input is an image file's bytes, decoded by
// io/vision/image_file.h's DecodeImage to grey and to BGR. A decoded image
// must be non-empty and of the type asked for; a refusal must say why.
#ifndef HANDEYE_TESTS_FUZZ_IMAGE_FUZZ_H_
#define HANDEYE_TESTS_FUZZ_IMAGE_FUZZ_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <opencv2/core.hpp>
#include <string>

#include "io/vision/image_file.h"

namespace handeye {
namespace fuzzing {

inline void DecodeBothWays(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  for (const ImageChannels channels :
       {ImageChannels::kGray, ImageChannels::kBgr}) {
    cv::Mat image;
    std::string error;
    if (DecodeImage(bytes, channels, &image, &error)) {
      const int type = channels == ImageChannels::kGray ? CV_8UC1 : CV_8UC3;
      if (image.empty() || image.type() != type) __builtin_trap();
    } else if (error.empty()) {
      __builtin_trap();
    }
  }
}

// For a per-format target: the input starts with one of the format's
// signatures (else it is skipped, so mutations stay in the decoder).
inline bool StartsWithAny(const uint8_t* data,
                          size_t size,
                          std::initializer_list<const char*> magics,
                          size_t n) {
  if (size < n) return false;
  for (const char* magic : magics) {
    if (std::memcmp(data, magic, n) == 0) return true;
  }
  return false;
}

}  // namespace fuzzing
}  // namespace handeye

#endif  // HANDEYE_TESTS_FUZZ_IMAGE_FUZZ_H_
