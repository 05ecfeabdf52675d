// WebP reading on libwebp (io/vision/image_file.h): lossy and lossless
// still images, alpha dropped without compositing, RGB to grey by LumaRow
// as for PNG. An animated file is refused.
#include <webp/decode.h>

#include <cstdint>

#include "io/vision/internal/image_codecs.h"

namespace handeye {
namespace image_codecs {
namespace {

const char* StatusText(VP8StatusCode status) {
  switch (status) {
    case VP8_STATUS_OUT_OF_MEMORY:
      return "out of memory";
    case VP8_STATUS_INVALID_PARAM:
      return "invalid parameter";
    case VP8_STATUS_BITSTREAM_ERROR:
      return "corrupt bitstream";
    case VP8_STATUS_UNSUPPORTED_FEATURE:
      return "a feature libwebp does not read";
    case VP8_STATUS_SUSPENDED:
      return "decoding suspended";
    case VP8_STATUS_USER_ABORT:
      return "decoding aborted";
    case VP8_STATUS_NOT_ENOUGH_DATA:
      return "file truncated";
    default:
      return "cannot decode";
  }
}

}  // namespace

bool DecodeWebp(const std::string& bytes,
                bool gray,
                cv::Mat* image,
                std::string* error) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  WebPDecoderConfig config;
  if (!WebPInitDecoderConfig(&config)) {
    *error = "WebP: libwebp version mismatch";
    return false;
  }
  const VP8StatusCode header =
      WebPGetFeatures(data, bytes.size(), &config.input);
  if (header != VP8_STATUS_OK) {
    *error = std::string("WebP: ") + StatusText(header);
    return false;
  }
  if (config.input.has_animation) {
    *error = "WebP: an animated file, not read (a still image is)";
    return false;
  }
  if (TooLarge(static_cast<std::uint64_t>(config.input.width),
               static_cast<std::uint64_t>(config.input.height),
               error)) {
    *error = "WebP: " + *error;
    return false;
  }
  // libwebp decodes into our buffer: RGB for the grey, BGR as it is.
  cv::Mat out(config.input.height, config.input.width, CV_8UC3);
  config.output.colorspace = gray ? MODE_RGB : MODE_BGR;
  config.output.is_external_memory = 1;
  config.output.u.RGBA.rgba = out.data;
  config.output.u.RGBA.stride = static_cast<int>(out.step[0]);
  config.output.u.RGBA.size = out.step[0] * static_cast<size_t>(out.rows);
  const VP8StatusCode status = WebPDecode(data, bytes.size(), &config);
  WebPFreeDecBuffer(&config.output);  // frees nothing of ours
  if (status != VP8_STATUS_OK) {
    *error = std::string("WebP: ") + StatusText(status);
    return false;
  }
  if (!gray) {
    *image = out;
    return true;
  }
  cv::Mat grey(out.rows, out.cols, CV_8UC1);
  for (int y = 0; y < out.rows; ++y) {
    LumaRow(out.ptr<unsigned char>(y),
            grey.ptr<unsigned char>(y),
            static_cast<std::uint32_t>(out.cols));
  }
  *image = grey;
  return true;
}

}  // namespace image_codecs
}  // namespace handeye
