// BMP reading on stb_image (Debian's libstb; io/vision/image_file.h):
// uncompressed 1-, 4-, 8-bit palette, 16-, 24- and 32-bit files and
// BI_BITFIELDS, bottom-up or top-down, alpha dropped without compositing,
// RGB to grey by LumaRow as for PNG. RLE and embedded JPEG / PNG are
// refused by name. stb_image reads missing bytes as zeros, so the file
// must hold every row the header declares (checked here first).
#include <stb/stb_image.h>

#include <climits>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/vision/internal/image_codecs.h"

namespace handeye {
namespace image_codecs {
namespace {

std::uint32_t U32(const std::string& b, size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1]))
             << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2]))
             << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3]))
             << 24;
}
unsigned U16(const std::string& b, size_t at) {
  return static_cast<unsigned char>(b[at]) |
         static_cast<unsigned>(static_cast<unsigned char>(b[at + 1])) << 8;
}

// The header's checks stb_image leaves out: compression named, the pixel
// data's extent within the file.
bool CheckHeader(const std::string& bytes, std::string* error) {
  if (bytes.size() < 26) {
    *error = "BMP: file truncated in its header";
    return false;
  }
  const std::uint32_t offset = U32(bytes, 10), header = U32(bytes, 14);
  std::uint64_t width = 0, height = 0, bits = 0;
  if (header == 12) {  // OS/2 BITMAPCOREHEADER
    width = U16(bytes, 18);
    height = U16(bytes, 20);
    bits = U16(bytes, 24);
  } else if (header >= 40 && bytes.size() >= 34) {
    width = static_cast<std::int32_t>(U32(bytes, 18));
    const auto h = static_cast<std::int32_t>(U32(bytes, 22));
    height = h < 0 ? -static_cast<std::int64_t>(h) : h;
    bits = U16(bytes, 28);
    const std::uint32_t compression = U32(bytes, 30);
    const char* named[] = {nullptr,
                           "RLE-compressed (BI_RLE8)",
                           "RLE-compressed (BI_RLE4)",
                           nullptr,
                           "JPEG-compressed (BI_JPEG)",
                           "PNG-compressed (BI_PNG)"};
    if (compression < 6 && named[compression] != nullptr) {
      *error = std::string("BMP: ") + named[compression] + ", not read";
      return false;
    }
    if (static_cast<std::int32_t>(U32(bytes, 18)) <= 0) {
      *error = "BMP: a width of " +
               std::to_string(static_cast<std::int32_t>(U32(bytes, 18)));
      return false;
    }
  } else {
    *error = "BMP: an unknown header of " + std::to_string(header) + " bytes";
    return false;
  }
  if (width == 0 || height == 0) {
    *error = "BMP: an image of " + std::to_string(width) + " x " +
             std::to_string(height) + " pixels";
    return false;
  }
  if (TooLarge(width, height, error)) {
    *error = "BMP: " + *error;
    return false;
  }
  if (bits == 0 || bits > 32) {
    *error = "BMP: " + std::to_string(bits) + " bits a pixel";
    return false;
  }
  const std::uint64_t row = (width * bits + 31) / 32 * 4;
  const std::uint64_t need = std::uint64_t{offset} + row * height;
  if (need > bytes.size()) {
    *error = "BMP: file truncated (" + std::to_string(bytes.size()) +
             " bytes, the header declares " + std::to_string(need) + ")";
    return false;
  }
  return true;
}

std::string Reason() {
  const char* reason = stbi_failure_reason();
  return std::string("BMP: ") + (reason != nullptr ? reason : "cannot decode");
}

}  // namespace

bool DecodeBmp(const std::string& bytes,
               bool gray,
               cv::Mat* image,
               std::string* error) {
  if (!CheckHeader(bytes, error)) return false;
  if (bytes.size() > static_cast<size_t>(INT_MAX)) {
    *error = "BMP: a file above 2 GiB";
    return false;
  }
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = static_cast<int>(bytes.size());
  // The size was checked by CheckHeader (stbi_info's height of a top-down
  // file is negative).
  int width = 0, height = 0, components = 0;
  struct Pixels {
    stbi_uc* rgb;
    ~Pixels() { stbi_image_free(rgb); }
  } pixels{stbi_load_from_memory(data, size, &width, &height, &components, 3)};
  if (pixels.rgb == nullptr) {
    *error = Reason();
    return false;
  }
  const cv::Mat rgb(height, width, CV_8UC3, pixels.rgb);
  cv::Mat out(height, width, gray ? CV_8UC1 : CV_8UC3);
  for (int y = 0; y < height; ++y) {
    const unsigned char* in = rgb.ptr<unsigned char>(y);
    unsigned char* to = out.ptr<unsigned char>(y);
    if (gray) {
      LumaRow(in, to, static_cast<std::uint32_t>(width));
    } else {
      for (int x = 0; x < width; ++x, in += 3, to += 3) {
        to[0] = in[2];
        to[1] = in[1];
        to[2] = in[0];
      }
    }
  }
  *image = out;
  return true;
}

}  // namespace image_codecs
}  // namespace handeye
