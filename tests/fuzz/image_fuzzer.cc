// libFuzzer target for the image decoder (io/vision/image_file.h): the
// input is an image file's bytes, decoded to grey and to BGR. A decoded
// image must be non-empty and of the type asked for; a refusal must say
// why.
//   bash scripts/fuzz.sh 600      # ten minutes per target
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "io/vision/image_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  for (const handeye::ImageChannels channels :
       {handeye::ImageChannels::kGray, handeye::ImageChannels::kBgr}) {
    cv::Mat image;
    std::string error;
    if (handeye::DecodeImage(bytes, channels, &image, &error)) {
      const int type =
          channels == handeye::ImageChannels::kGray ? CV_8UC1 : CV_8UC3;
      if (image.empty() || image.type() != type) __builtin_trap();
    } else if (error.empty()) {
      __builtin_trap();
    }
  }
  return 0;
}
