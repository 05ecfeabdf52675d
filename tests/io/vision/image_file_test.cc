// io/vision/image_file: PNG and JPEG files written here with libpng and
// libjpeg directly (every PNG colour type, 16 bits, interlaced; baseline and
// progressive JPEG), read back against the pixels written and the ITU-R 601
// luma 0.299 R + 0.587 G + 0.114 B; the PNG writer against a libpng read of
// its bytes; broken files refused with their path.
#include "io/vision/image_file.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>

#include "tests/io/vision/image_writers.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using testing::LibpngGrey;
using testing::PngFile;
using testing::WritePng;

constexpr int kWidth = 67, kHeight = 43;

// A pattern whose three channels differ everywhere (a swap of R and B, or a
// wrong weight, moves the luma by many grey levels).
int Red(int x, int y) { return (x * 7 + y * 3) % 256; }
int Green(int x, int y) { return (x * 2 + y * 11 + 40) % 256; }
int Blue(int x, int y) { return 255 - (x * 5 + y) % 256; }
double Luma(double r, double g, double b) {
  return 0.299 * r + 0.587 * g + 0.114 * b;
}


// A smooth pattern (JPEG keeps it within a few grey levels at quality 95).
int Smooth(int x, int y, int phase) {
  return static_cast<int>(std::lround(
      128 + 90 * std::sin((x + phase) / 9.0) * std::cos((y - phase) / 7.0)));
}

cv::Mat Decode(const std::string& bytes, ImageChannels channels) {
  cv::Mat image;
  std::string error;
  EXPECT_TRUE(DecodeImage(bytes, channels, &image, &error)) << error;
  return image;
}

// The least and largest decoded - expected(x, y) over the image.
struct Span {
  double lo = 1e9, hi = -1e9;
  double Worst() const { return std::max(std::abs(lo), std::abs(hi)); }
};
template <typename Expected>
Span Differences(const cv::Mat& gray, Expected expected) {
  Span span;
  if (gray.rows != kHeight || gray.cols != kWidth || gray.type() != CV_8UC1) {
    ADD_FAILURE() << "a " << gray.cols << " x " << gray.rows << " image";
    return span;
  }
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double d = double(gray.at<uchar>(y, x)) - double(expected(x, y));
      span.lo = std::min(span.lo, d);
      span.hi = std::max(span.hi, d);
    }
  }
  return span;
}
template <typename Expected>
double MaxError(const cv::Mat& gray, Expected expected) {
  return Differences(gray, expected).Worst();
}

// cv::imread's grey of an RGB PNG is libpng's: the luma with the weights in
// 15 bits (0.29901, 0.58701, 0.11398), truncated. So decoded - luma lies in
// (-1, 0] up to the weights' rounding (< 0.01 of a level).
void ExpectTruncatedLuma(const Span& span) {
  EXPECT_GT(span.lo, -1.01);
  EXPECT_LT(span.hi, 0.01);
}

PngFile Sized() {
  PngFile file;
  file.width = kWidth;
  file.height = kHeight;
  return file;
}

PngFile RgbFile(int bit_depth, bool alpha, bool interlaced) {
  PngFile file = Sized();
  file.color_type = alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB;
  file.bit_depth = bit_depth;
  file.interlaced = interlaced;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      // 16 bits: the 8-bit pattern in the high byte, something else below.
      const int low = bit_depth == 16 ? (x * 31 + y * 17) % 256 : -1;
      for (int v : {Red(x, y), Green(x, y), Blue(x, y)}) {
        file.samples.push_back(low < 0 ? v : v * 256 + low);
      }
      if (alpha) file.samples.push_back((x * 40) % 256);
    }
  }
  return file;
}

double RgbLuma16(const PngFile& file, int x, int y, int channels) {
  const int* s = file.samples.data() + (y * kWidth + x) * channels;
  const double scale = file.bit_depth == 16 ? 256.0 : 1.0;
  return Luma(s[0] / scale, s[1] / scale, s[2] / scale);
}

TEST(ImageFile, RgbPngsOfEveryFormReadAsTheirLuma) {
  struct Case {
    const char* name;
    int bit_depth;
    bool alpha, interlaced;
  };
  for (const Case& c : {Case{"RGB 8", 8, false, false},
                        Case{"RGBA 8", 8, true, false},
                        Case{"RGB 16", 16, false, false},
                        Case{"RGBA 16 interlaced", 16, true, true},
                        Case{"RGB 8 interlaced", 8, false, true}}) {
    SCOPED_TRACE(c.name);
    const PngFile file = RgbFile(c.bit_depth, c.alpha, c.interlaced);
    const std::string bytes = WritePng(file);
    ASSERT_FALSE(bytes.empty());
    const int channels = c.alpha ? 4 : 3;
    ExpectTruncatedLuma(Differences(
        Decode(bytes, ImageChannels::kGray),
        [&](int x, int y) { return RgbLuma16(file, x, y, channels); }));
    // BGR: the high bytes, in OpenCV's channel order.
    const cv::Mat bgr = Decode(bytes, ImageChannels::kBgr);
    ASSERT_EQ(bgr.type(), CV_8UC3);
    int wrong = 0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
        wrong += p[0] != Blue(x, y) || p[1] != Green(x, y) || p[2] != Red(x, y);
      }
    }
    EXPECT_EQ(wrong, 0);
  }
}


// The grey of a plain 8-bit RGB PNG is computed here, not by libpng (a
// quarter of its time): it must be libpng's to the pixel, as main's
// cv::imread gave. 65536 colours spread over the cube; HANDEYE_LONG_TESTS=1:
// all 2^24.
TEST(ImageFile, RgbPngGreyIsLibpngsOnEveryColourTried) {
  const bool all = handeye::testing::LongTests();
  PngFile file = Sized();
  file.width = file.height = all ? 4096 : 256;
  const std::uint32_t n = static_cast<std::uint32_t>(file.width) * file.height;
  for (std::uint32_t i = 0; i < n; ++i) {
    // all: every colour once; else an odd multiple walks the whole cube.
    const std::uint32_t c = all ? i : (i * 0x9E3779u + 12345u) & 0xFFFFFFu;
    for (int shift : {16, 8, 0}) file.samples.push_back((c >> shift) & 0xFF);
  }
  const std::string bytes = WritePng(file);
  const std::vector<unsigned char> expected = LibpngGrey(bytes);
  ASSERT_EQ(expected.size(), n);
  cv::Mat grey;
  std::string error;
  ASSERT_TRUE(DecodeImage(bytes, ImageChannels::kGray, &grey, &error)) << error;
  ASSERT_EQ(grey.total(), size_t{n});
  ASSERT_TRUE(grey.isContinuous());
  size_t differ = 0;
  for (std::uint32_t i = 0; i < n; ++i) differ += grey.data[i] != expected[i];
  EXPECT_EQ(differ, 0u) << "of " << n;
}

TEST(ImageFile, PalettePngReadsAsTheLumaOfItsColours) {
  PngFile file = Sized();
  file.color_type = PNG_COLOR_TYPE_PALETTE;
  for (int i = 0; i < 256; ++i) {
    file.palette.push_back({static_cast<png_byte>(Red(i, 5)),
                            static_cast<png_byte>(Green(i, 5)),
                            static_cast<png_byte>(Blue(i, 5))});
  }
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) file.samples.push_back((x * 3 + y) % 256);
  }
  const cv::Mat gray = Decode(WritePng(file), ImageChannels::kGray);
  ExpectTruncatedLuma(Differences(gray, [&](int x, int y) {
    const png_color& p = file.palette[(x * 3 + y) % 256];
    return Luma(p.red, p.green, p.blue);
  }));
}

TEST(ImageFile, GreyPngsOfEveryDepthReadExactly) {
  struct Case {
    int color_type, bit_depth;
  };
  for (const Case& c : {Case{PNG_COLOR_TYPE_GRAY, 8}, Case{PNG_COLOR_TYPE_GRAY, 4},
                        Case{PNG_COLOR_TYPE_GRAY, 1}, Case{PNG_COLOR_TYPE_GRAY, 16},
                        Case{PNG_COLOR_TYPE_GRAY_ALPHA, 8}}) {
    SCOPED_TRACE(std::to_string(c.color_type) + "/" + std::to_string(c.bit_depth));
    PngFile file = Sized();
    file.color_type = c.color_type;
    file.bit_depth = c.bit_depth;
    const int levels = (1 << c.bit_depth) - 1;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        file.samples.push_back((x * 977 + y * 131) % (levels + 1));
        if (c.color_type == PNG_COLOR_TYPE_GRAY_ALPHA) file.samples.push_back(x);
      }
    }
    const int stride = c.color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2 : 1;
    // Low depths scale up to 0..255 exactly; 16 bits keep their high byte.
    EXPECT_EQ(MaxError(Decode(WritePng(file), ImageChannels::kGray),
                       [&](int x, int y) {
                         const int v = file.samples[(y * kWidth + x) * stride];
                         return c.bit_depth == 16 ? v >> 8 : v * 255 / levels;
                       }),
              0.0);
  }
}

TEST(ImageFile, PngRoundTripsGreyAndBgrExactly) {
  cv::Mat gray(kHeight, kWidth, CV_8UC1), bgr(kHeight, kWidth, CV_8UC3);
  cv::randu(gray, 0, 256);
  cv::randu(bgr, 0, 256);
  std::string png;
  std::string error;
  ASSERT_TRUE(EncodePng(gray, &png, &error)) << error;
  EXPECT_EQ(cv::norm(Decode(png, ImageChannels::kGray), gray, cv::NORM_INF), 0.0);
  ASSERT_TRUE(EncodePng(bgr, &png, &error)) << error;
  EXPECT_EQ(cv::norm(Decode(png, ImageChannels::kBgr), bgr, cv::NORM_INF), 0.0);
  // The file holds RGB: libpng's own reader sees channel 2 of BGR as red.
  png_image read;
  std::memset(&read, 0, sizeof(read));
  read.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_memory(&read, png.data(), png.size()));
  read.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(read));
  ASSERT_TRUE(png_image_finish_read(&read, nullptr, rgb.data(), 0, nullptr));
  int wrong = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      const unsigned char* q = &rgb[(y * kWidth + x) * 3];
      wrong += q[0] != p[2] || q[1] != p[1] || q[2] != p[0];
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_FALSE(EncodePng(cv::Mat(4, 4, CV_16UC1), &png, &error));
  EXPECT_FALSE(EncodePng(cv::Mat(), &png, &error));
}

TEST(ImageFile, JpegsDecodeWithinJpegTolerance) {
  std::vector<unsigned char> gray, rgb;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      gray.push_back(Smooth(x, y, 0));
      for (int phase : {0, 20, 40}) rgb.push_back(Smooth(x, y, phase));
    }
  }
  for (bool progressive : {false, true}) {
    SCOPED_TRACE(progressive ? "progressive" : "baseline");
    EXPECT_LE(MaxError(Decode(testing::WriteJpeg(gray, kWidth, kHeight, 1, progressive),
                              ImageChannels::kGray),
                       [&](int x, int y) { return gray[y * kWidth + x]; }),
              4.0);
    EXPECT_LE(MaxError(Decode(testing::WriteJpeg(rgb, kWidth, kHeight, 3, progressive),
                              ImageChannels::kGray),
                       [&](int x, int y) {
                         const unsigned char* p = &rgb[(y * kWidth + x) * 3];
                         return Luma(p[0], p[1], p[2]);
                       }),
              4.0);
    const cv::Mat bgr =
        Decode(testing::WriteJpeg(rgb, kWidth, kHeight, 3, progressive), ImageChannels::kBgr);
    ASSERT_EQ(bgr.type(), CV_8UC3);
    double worst = 0.0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const unsigned char* p = &rgb[(y * kWidth + x) * 3];
        for (int c = 0; c < 3; ++c) {
          worst = std::max(worst, std::abs(double(bgr.at<cv::Vec3b>(y, x)[c]) -
                                           p[2 - c]));
        }
      }
    }
    EXPECT_LE(worst, 8.0);
  }
}

// The largest |got(r, c) - expected(r, c)| of a rows x cols grey image.
template <typename Expected>
double WorstOf(const cv::Mat& got, int rows, int cols, Expected expected) {
  if (got.rows != rows || got.cols != cols || got.type() != CV_8UC1) {
    ADD_FAILURE() << "a " << got.cols << " x " << got.rows << " image, not "
                  << cols << " x " << rows;
    return 1e9;
  }
  double worst = 0.0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      worst = std::max(worst, std::abs(double(got.at<uchar>(r, c)) -
                                       double(expected(r, c))));
    }
  }
  return worst;
}

// EXIF orientation (as cv::imread applies it): the stored image is turned
// so that its displayed form comes out; 6 is a quarter turn clockwise, 8
// anticlockwise, 3 a half turn, 2 a mirror about the vertical; 1 and an
// invalid 9 leave it. Both byte orders of the TIFF structure.
TEST(ImageFile, ExifOrientationTurnsTheImageUpright) {
  std::vector<unsigned char> smooth;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) smooth.push_back(Smooth(x, y, 0));
  }
  auto at = [&](int y, int x) { return smooth[y * kWidth + x]; };
  using testing::ExifOrientationTiff;
  auto jpeg = [&](int orientation, bool little_endian) {
    return Decode(testing::WriteJpeg(smooth, kWidth, kHeight, 1, false,
                                     ExifOrientationTiff(orientation,
                                                         little_endian)),
                  ImageChannels::kGray);
  };
  EXPECT_LE(WorstOf(jpeg(6, true), kWidth, kHeight,
                    [&](int r, int c) { return at(kHeight - 1 - c, r); }),
            4.0);
  EXPECT_LE(WorstOf(jpeg(8, false), kWidth, kHeight,
                    [&](int r, int c) { return at(c, kWidth - 1 - r); }),
            4.0);
  EXPECT_LE(WorstOf(jpeg(9, true), kHeight, kWidth, at), 4.0);
  auto png = [&](int orientation, bool little_endian) {
    PngFile file = Sized();
    file.color_type = PNG_COLOR_TYPE_GRAY;
    file.samples.assign(smooth.begin(), smooth.end());
    file.exif = ExifOrientationTiff(orientation, little_endian);
    return Decode(WritePng(file), ImageChannels::kGray);
  };
  EXPECT_EQ(WorstOf(png(3, false), kHeight, kWidth,
                    [&](int r, int c) {
                      return at(kHeight - 1 - r, kWidth - 1 - c);
                    }),
            0.0);
  EXPECT_EQ(WorstOf(png(2, true), kHeight, kWidth,
                    [&](int r, int c) { return at(r, kWidth - 1 - c); }),
            0.0);
  EXPECT_EQ(WorstOf(png(1, true), kHeight, kWidth, at), 0.0);
}

class ImageFileOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("handeye_image_file_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Put(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  // The error of reading `bytes` from a file `name`.
  std::string Refusal(const std::string& name, const std::string& bytes) const {
    const std::string path = Put(name, bytes);
    cv::Mat image;
    std::string error;
    EXPECT_FALSE(ReadImageFile(path, ImageChannels::kGray, &image, &error));
    EXPECT_NE(error.find("'" + path + "'"), std::string::npos) << error;
    return error;
  }
  fs::path dir_;
};

std::string SomePng() {
  cv::Mat gray(kHeight, kWidth, CV_8UC1);
  cv::randu(gray, 0, 256);
  std::string png, error;
  EXPECT_TRUE(EncodePng(gray, &png, &error)) << error;
  return png;
}

std::string SomeJpeg() {
  std::vector<unsigned char> gray;
  for (int i = 0; i < kWidth * kHeight; ++i) gray.push_back(Smooth(i % kWidth, i / kWidth, 0));
  return testing::WriteJpeg(gray, kWidth, kHeight, 1, false);
}

// A progressive JPEG's start reads the whole file into coefficient
// buffers of the declared size: a header declaring a huge image is refused
// before they are made, by the pixel limit or by libjpeg's memory bound.
std::string WithFrameSize(std::string jpeg, int width, int height) {
  const size_t sof = jpeg.find("\xff\xc2");  // progressive frame header
  EXPECT_NE(sof, std::string::npos);
  jpeg[sof + 5] = static_cast<char>(height >> 8);
  jpeg[sof + 6] = static_cast<char>(height & 0xff);
  jpeg[sof + 7] = static_cast<char>(width >> 8);
  jpeg[sof + 8] = static_cast<char>(width & 0xff);
  return jpeg;
}

TEST(ImageFile, AJpegDeclaringAHugeImageIsRefusedBeforeItsBuffers) {
  std::vector<unsigned char> rgb(16 * 16 * 3, 128);
  const std::string jpeg = testing::WriteJpeg(rgb, 16, 16, 3, true);
  cv::Mat image;
  std::string error;
  // 4.3 G pixels: above the 2^28 pixels read.
  EXPECT_FALSE(DecodeImage(WithFrameSize(jpeg, 65466, 65279),
                           ImageChannels::kGray, &image, &error));
  EXPECT_NE(error.find("65466 x 65279 pixels"), std::string::npos) << error;
  // 2.6e8 pixels, under the limit, but 768 MB of coefficients (4:2:0).
  error.clear();
  EXPECT_FALSE(DecodeImage(WithFrameSize(jpeg, 16000, 16000),
                           ImageChannels::kBgr, &image, &error));
  EXPECT_NE(error.find("16000 x 16000 progressive image needs more than"),
            std::string::npos)
      << error;
  // 64 x 64 declared, 16 x 16 coded: the scans end early.
  error.clear();
  EXPECT_FALSE(DecodeImage(WithFrameSize(jpeg, 64, 64), ImageChannels::kGray,
                           &image, &error));
  EXPECT_NE(error.find("premature end of data segment"), std::string::npos)
      << error;
}

// A PNG named .jpg decodes to its exact pixels, a JPEG named .png to its
// pixels within JPEG's tolerance: each was decoded as what it is.
TEST_F(ImageFileOnDisk, TheFormatIsToldByContentNotName) {
  cv::Mat gray(kHeight, kWidth, CV_8UC1);
  cv::randu(gray, 0, 256);
  std::string png, error;
  ASSERT_TRUE(EncodePng(gray, &png, &error)) << error;
  cv::Mat image;
  ASSERT_TRUE(ReadImageFile(Put("a.jpg", png), ImageChannels::kGray, &image,
                            &error))
      << error;
  EXPECT_EQ(MaxError(image, [&](int x, int y) { return gray.at<uchar>(y, x); }),
            0.0);
  ASSERT_TRUE(ReadImageFile(Put("b.png", SomeJpeg()), ImageChannels::kGray,
                            &image, &error))
      << error;
  EXPECT_LE(MaxError(image, [](int x, int y) { return Smooth(x, y, 0); }),
            4.0);
}

TEST_F(ImageFileOnDisk, BrokenFilesAreRefusedWithTheirPath) {
  const std::string png = SomePng(), jpeg = SomeJpeg();
  EXPECT_NE(Refusal("cut.png", png.substr(0, png.size() / 2))
                .find("PNG: file truncated"),
            std::string::npos);
  EXPECT_NE(Refusal("cut.jpg", jpeg.substr(0, jpeg.size() / 2))
                .find("Premature end of JPEG file"),
            std::string::npos);
  EXPECT_NE(Refusal("header.jpg", jpeg.substr(0, 3)).find("JPEG"),
            std::string::npos);
  std::string flipped = png;
  flipped[flipped.size() / 2] ^= 0x40;  // inside IDAT: its CRC fails
  EXPECT_NE(Refusal("flipped.png", flipped).find("PNG"), std::string::npos);
  // A BMP signature without a BMP header: refused by the BMP reader.
  const std::string bmp = Refusal("a.bmp", std::string("BM\x36\x10\0\0", 6) +
                                                std::string(64, '\0'));
  EXPECT_NE(bmp.find("BMP: an unknown header of 0 bytes"), std::string::npos)
      << bmp;
  EXPECT_NE(Refusal("empty.png", "").find("empty file"), std::string::npos);
  EXPECT_NE(Refusal("text.png", "hello")
                .find("the formats read are PNG, JPEG, TIFF, WebP, BMP and PNM"),
            std::string::npos);
}

TEST_F(ImageFileOnDisk, WritePngFileWritesWhatReadsBack) {
  cv::Mat bgr(kHeight, kWidth, CV_8UC3);
  cv::randu(bgr, 0, 256);
  const std::string path = (dir_ / "w.png").string();
  std::string error;
  ASSERT_TRUE(WritePngFile(path, bgr, &error)) << error;
  cv::Mat back;
  ASSERT_TRUE(ReadImageFile(path, ImageChannels::kBgr, &back, &error)) << error;
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0);
  EXPECT_FALSE(WritePngFile((dir_ / "no" / "w.png").string(), bgr, &error));
  EXPECT_NE(error.find("w.png"), std::string::npos) << error;
}

}  // namespace
}  // namespace handeye
