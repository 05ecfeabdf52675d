// Image files without OpenCV's imgcodecs: PNG (libpng), JPEG
// (libjpeg-turbo), TIFF (libtiff), WebP (libwebp), BMP (stb_image) and
// PBM / PGM / PPM (libnetpbm) read to 8-bit grey or BGR, 8-bit grey / BGR
// written as PNG. The format is told by the file's first bytes, never its
// name. Every reader checks the image's size from its header (at most
// 2^28 pixels) before allocating it, and turns an RGB image grey with the
// same weights (PNG's, below) but JPEG (libjpeg's luma); 16-bit samples of
// TIFF and PNM become 8 bits to nearest over their significant bits
// (image_codecs::SixteenToEight, PNM's maxval).
//
// Grey is what cv::imread(path, IMREAD_GRAYSCALE) gives for the same file:
// for PNG the same libpng transforms (16 bits stripped to 8, alpha dropped
// without compositing, palette expanded, RGB to grey with libpng's
// 0.299 / 0.587 / 0.114 weights), for JPEG libjpeg's own luma (the Y
// channel of a YCbCr file). An EXIF orientation (a JPEG's APP1, a PNG's
// eXIf chunk) turns the image upright, as cv::imread does. No function here
// throws or lets libpng's or
// libjpeg's error jumps cross a C++ frame.
#ifndef HANDEYE_IO_VISION_IMAGE_FILE_H_
#define HANDEYE_IO_VISION_IMAGE_FILE_H_

#include <string>

#include <opencv2/core.hpp>

namespace handeye {

enum class ImageChannels { kGray, kBgr };

// Decodes an image file held in memory (any format above) to CV_8UC1
// (kGray) or CV_8UC3 BGR (kBgr). Fails (false, *error = the reason, prefixed
// by the format's name, without a file name) for an empty buffer, any other
// format (the reason says which formats are read), a corrupt or truncated
// file, a CMYK JPEG, an animated WebP, an RLE BMP, or an image above 2^28
// pixels.
bool DecodeImage(const std::string& bytes, ImageChannels channels,
                 cv::Mat* image, std::string* error);

// DecodeImage on the file at `path`; *error names the file.
bool ReadImageFile(const std::string& path, ImageChannels channels,
                   cv::Mat* image, std::string* error);

// Encodes a CV_8UC1 (grey) or CV_8UC3 (BGR) image as PNG at zlib's fastest
// level with the Sub filter and the RLE strategy (cv::imencode's default
// settings). Fails for an empty image or another type.
bool EncodePng(const cv::Mat& image, std::string* png, std::string* error);

// EncodePng, then the bytes to `path` atomically (io/formats/atomic_file.h);
// *error names the file.
bool WritePngFile(const std::string& path, const cv::Mat& image,
                  std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_IMAGE_FILE_H_
