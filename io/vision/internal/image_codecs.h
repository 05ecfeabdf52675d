// The PNG and JPEG codecs behind io/vision/image_file.h. Internal to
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

// DecodeImage (image_file.h) of bytes known to start with the PNG / JPEG
// signature; `gray` for CV_8UC1, else CV_8UC3 BGR. *error is the reason,
// prefixed "PNG: " / "JPEG: ".
bool DecodePng(const std::string& bytes, bool gray, cv::Mat* image,
               std::string* error);
bool DecodeJpeg(const std::string& bytes, bool gray, cv::Mat* image,
                std::string* error);

}  // namespace image_codecs
}  // namespace handeye

#endif  // HANDEYE_IO_VISION_INTERNAL_IMAGE_CODECS_H_
