// The PNG, JPEG, TIFF, WebP, BMP and PNM codecs behind io/vision/image_file.h. Internal to
// io/vision/image_*.cc.
#ifndef HANDEYE_IO_VISION_INTERNAL_IMAGE_CODECS_H_
#define HANDEYE_IO_VISION_INTERNAL_IMAGE_CODECS_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace handeye {
namespace image_codecs {

// True (and *error says so) when width x height is above the 2^28 pixels
// read.
bool TooLarge(std::uint64_t width, std::uint64_t height, std::string* error);

// The EXIF orientation (1 to 8; 1, upright, when absent or invalid) in a
// TIFF structure (a JPEG's APP1 after "Exif\0\0", a PNG's eXIf chunk).
int ExifOrientation(const unsigned char* tiff, size_t size);

// Turns a decoded image upright for its EXIF orientation as cv::imread
// does (flips, a transpose for 5 to 8).
void ApplyExifOrientation(int orientation, cv::Mat* image);

// The grey of `width` 8-bit RGB pixels (R first): libpng's 0.299 / 0.587 /
// 0.114 weights in 15 bits, truncated (what cv::imread gives for an RGB
// PNG); a grey pixel (R = G = B) keeps its value. Every decoder's RGB to
// grey but JPEG's (libjpeg's own luma).
void LumaRow(const unsigned char* rgb, unsigned char* gray,
             std::uint32_t width);

// The 8-bit value of 16-bit samples: the samples' significant bits are
// taken as the bit length of `max_sample` (the largest in the image, or a
// declared maximum), at least 8, and the range 0 .. 2^bits - 1 is mapped to
// 0 .. 255 with rounding: v * 255 / (2^bits - 1), to nearest. Full 16-bit
// data is so divided by 257 (an 8-bit image stored as v * 257 comes back
// exactly), 12-bit data in 16-bit samples (max <= 4095) by 4095 / 255.
class SixteenToEight {
 public:
  explicit SixteenToEight(std::uint32_t max_sample);
  unsigned char operator()(std::uint32_t v) const {
    return static_cast<unsigned char>((v * 255u + half_) / range_);
  }

 private:
  std::uint32_t range_, half_;
};

// DecodeImage (image_file.h) of bytes known to start with the format's
// signature; `gray` for CV_8UC1, else CV_8UC3 BGR. *error is the reason,
// prefixed "PNG: ", "JPEG: ", "TIFF: ", "WebP: ", "BMP: " or "PNM: ".
bool DecodePng(const std::string& bytes, bool gray, cv::Mat* image,
               std::string* error);
bool DecodeJpeg(const std::string& bytes, bool gray, cv::Mat* image,
                std::string* error);
bool DecodeTiff(const std::string& bytes, bool gray, cv::Mat* image,
                std::string* error);
bool DecodeWebp(const std::string& bytes, bool gray, cv::Mat* image,
                std::string* error);
bool DecodeBmp(const std::string& bytes, bool gray, cv::Mat* image,
               std::string* error);
bool DecodePnm(const std::string& bytes, bool gray, cv::Mat* image,
               std::string* error);

}  // namespace image_codecs
}  // namespace handeye

#endif  // HANDEYE_IO_VISION_INTERNAL_IMAGE_CODECS_H_
