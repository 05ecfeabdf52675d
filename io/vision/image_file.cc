#include "io/vision/image_file.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/formats/atomic_file.h"
#include "io/vision/internal/image_codecs.h"

namespace handeye {
namespace image_codecs {

constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;

bool TooLarge(std::uint64_t width, std::uint64_t height, std::string* error) {
  if (width * height <= kMaxPixels) return false;
  *error = std::to_string(width) + " x " + std::to_string(height) +
           " pixels, more than the " + std::to_string(kMaxPixels) + " read";
  return true;
}

// libpng's grey of 8-bit RGB without gamma (png_do_rgb_to_gray after
// png_set_rgb_to_gray(png, 1, 0.299, 0.587)): the weights in 15 bits,
// truncated as png_set_rgb_to_gray_fixed does (29900 * 32768 / 100000 =
// 9797, 19234, blue the rest), the sum shifted down without rounding.
// Equal to libpng's on all 2^24 colours; in a loop the compiler vectorises.
void LumaRow(const unsigned char* rgb, unsigned char* gray,
             std::uint32_t width) {
  for (std::uint32_t x = 0; x < width; ++x, rgb += 3) {
    gray[x] = static_cast<unsigned char>(
        (9797u * rgb[0] + 19234u * rgb[1] + 3737u * rgb[2]) >> 15);
  }
}

SixteenToEight::SixteenToEight(std::uint32_t max_sample) {
  int bits = 8;
  while (bits < 16 && (max_sample >> bits) != 0) ++bits;
  range_ = (std::uint32_t{1} << bits) - 1;
  half_ = range_ / 2;
}

int ExifOrientation(const unsigned char* tiff, size_t size) {
  if (size < 8) return 1;
  const bool intel = std::memcmp(tiff, "II*\0", 4) == 0;
  if (!intel && std::memcmp(tiff, "MM\0*", 4) != 0) return 1;
  auto u16 = [&](size_t at) -> unsigned {
    return intel ? tiff[at] | tiff[at + 1] << 8 : tiff[at] << 8 | tiff[at + 1];
  };
  auto u32 = [&](size_t at) -> std::uint32_t {
    return intel ? u16(at) | std::uint32_t{u16(at + 2)} << 16
                 : std::uint32_t{u16(at)} << 16 | u16(at + 2);
  };
  const std::uint32_t ifd = u32(4);
  if (ifd > size - 2) return 1;
  const unsigned entries = u16(ifd);
  for (unsigned k = 0; k < entries; ++k) {
    const size_t at = ifd + 2 + size_t{12} * k;
    if (at + 12 > size) break;
    // Tag 0x0112, one SHORT (type 3) held in the entry itself.
    if (u16(at) == 0x0112 && u16(at + 2) == 3 && u32(at + 4) == 1) {
      const unsigned value = u16(at + 8);
      return value >= 1 && value <= 8 ? static_cast<int>(value) : 1;
    }
  }
  return 1;
}

void ApplyExifOrientation(int orientation, cv::Mat* image) {
  if (orientation >= 5) cv::transpose(*image, *image);
  switch (orientation) {
    case 2: case 6: cv::flip(*image, *image, 1); break;   // about the vertical
    case 3: case 7: cv::flip(*image, *image, -1); break;  // half turn
    case 4: case 8: cv::flip(*image, *image, 0); break;   // about the horizontal
    default: break;
  }
}

}  // namespace image_codecs

namespace {

bool StartsWith(const std::string& bytes, const char* magic, size_t n,
                size_t at = 0) {
  return bytes.size() >= at + n &&
         std::memcmp(bytes.data() + at, magic, n) == 0;
}

// The formats read, for the refusal of any other.
constexpr const char* kFormatsRead =
    "the formats read are PNG, JPEG, TIFF, WebP, BMP and PNM (PBM/PGM/PPM)";

// The reason for a file of no format read here, naming the format when
// its first bytes are those of a common one.
std::string UnsupportedFormat(const std::string& bytes) {
  const char* name = "not an image format read here";
  if (StartsWith(bytes, "GIF8", 4)) {
    name = "a GIF file";
  } else if (StartsWith(bytes, "P7", 2)) {
    name = "a PAM (P7) file";
  } else if (StartsWith(bytes, "\0\0\0\x0cjP  ", 8) ||
             StartsWith(bytes, "\xff\x4f\xff\x51", 4)) {
    name = "a JPEG 2000 file";
  } else if (StartsWith(bytes, "ftyp", 4, 4)) {
    name = "an ISO media file (HEIF/AVIF?)";
  } else if (StartsWith(bytes, "RIFF", 4)) {
    name = "a RIFF file that is not WebP";
  }
  return std::string(name) + "; " + kFormatsRead;
}

// A netpbm file: P1 .. P6 then white space.
bool IsPnm(const std::string& bytes) {
  return bytes.size() >= 3 && bytes[0] == 'P' && bytes[1] >= '1' &&
         bytes[1] <= '6' &&
         std::strchr(" \t\r\n#", bytes[2]) != nullptr && bytes[2] != '\0';
}

}  // namespace

bool DecodeImage(const std::string& bytes, ImageChannels channels,
                 cv::Mat* image, std::string* error) {
  const bool gray = channels == ImageChannels::kGray;
  if (bytes.empty()) {
    *error = "empty file";
    return false;
  }
  if (StartsWith(bytes, "\x89PNG\r\n\x1a\n", 8)) {
    return image_codecs::DecodePng(bytes, gray, image, error);
  }
  if (StartsWith(bytes, "\xff\xd8\xff", 3)) {
    return image_codecs::DecodeJpeg(bytes, gray, image, error);
  }
  // Classic and BigTIFF, either byte order.
  if (StartsWith(bytes, "II*\0", 4) || StartsWith(bytes, "MM\0*", 4) ||
      StartsWith(bytes, "II+\0", 4) || StartsWith(bytes, "MM\0+", 4)) {
    return image_codecs::DecodeTiff(bytes, gray, image, error);
  }
  if (StartsWith(bytes, "RIFF", 4) && StartsWith(bytes, "WEBP", 4, 8)) {
    return image_codecs::DecodeWebp(bytes, gray, image, error);
  }
  if (StartsWith(bytes, "BM", 2)) {
    return image_codecs::DecodeBmp(bytes, gray, image, error);
  }
  if (IsPnm(bytes)) return image_codecs::DecodePnm(bytes, gray, image, error);
  *error = UnsupportedFormat(bytes);
  return false;
}

bool ReadImageFile(const std::string& path, ImageChannels channels,
                   cv::Mat* image, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *error = "cannot read image '" + path + "': " +
             (std::filesystem::exists(path, ec) ? "not a regular file"
                                                : "no such file");
    return false;
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in.good()) {
    *error = "cannot read image '" + path + "': cannot open the file";
    return false;
  }
  const std::streamoff size = in.tellg();
  if (size < 0) {
    *error = "cannot read image '" + path + "': cannot tell its size";
    return false;
  }
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in.good() || in.gcount() != static_cast<std::streamsize>(bytes.size())) {
    *error = "cannot read image '" + path + "': read error";
    return false;
  }
  std::string reason;
  if (!DecodeImage(bytes, channels, image, &reason)) {
    *error = "cannot decode image '" + path + "': " + reason;
    return false;
  }
  return true;
}

bool WritePngFile(const std::string& path, const cv::Mat& image,
                  std::string* error) {
  std::string png;
  if (!EncodePng(image, &png, error)) {
    *error = "cannot write '" + path + "': " + *error;
    return false;
  }
  return WriteFileAtomically(path, png, error);
}

}  // namespace handeye
