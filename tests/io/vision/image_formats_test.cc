// io/vision/image_file beyond PNG and JPEG: TIFF, WebP, BMP and PNM files
// written with the libraries (image_format_writers.h) read back as written
// (BGR exactly, grey as libpng's grey of the same RGB); the 16-bit mappings
// against their formula; rendered boards in every format detected to the
// same corners as from PNG; broken files refused with their path.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/vision/detect.h"
#include "io/vision/image_file.h"
#include "io/vision/render.h"
#include "tests/io/vision/board_views.h"
#include "tests/io/vision/image_format_writers.h"
#include "tests/io/vision/image_writers.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using testing::Samples;

constexpr int kWidth = 67, kHeight = 43;

// Channels that differ everywhere (a swap of R and B moves the luma).
Samples Pattern(int channels, int scale = 1, int offset = 0) {
  Samples s;
  s.width = kWidth;
  s.height = kHeight;
  s.channels = channels;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int rgb[] = {(x * 7 + y * 3) % 256,
                         (x * 2 + y * 11 + 40) % 256,
                         255 - (x * 5 + y) % 256,
                         (x * 40) % 256};
      for (int c = 0; c < channels; ++c) s.v.push_back(rgb[c] * scale + offset);
    }
  }
  return s;
}

// The palette tests' colours: index i is (R, G, B) = (i, 255 - i, i / 2).
int PaletteColour(int i, int c) {
  return c == 0 ? i : c == 1 ? 255 - i : i / 2;
}
Samples PaletteImage(const Samples& index) {
  Samples rgb = Pattern(3);
  for (size_t k = 0; k < index.v.size(); ++k) {
    for (int c = 0; c < 3; ++c) rgb.v[3 * k + c] = PaletteColour(index.v[k], c);
  }
  return rgb;
}

cv::Mat Decode(const std::string& bytes, ImageChannels channels) {
  cv::Mat image;
  std::string error;
  EXPECT_TRUE(DecodeImage(bytes, channels, &image, &error)) << error;
  return image;
}

// The number of pixels of `bgr` that differ from samples (8-bit, mapped
// by `to8`), R first in the samples.
template <typename To8>
int WrongBgr(const cv::Mat& bgr, const Samples& s, To8 to8) {
  if (bgr.type() != CV_8UC3 || bgr.cols != s.width || bgr.rows != s.height) {
    ADD_FAILURE() << "a " << bgr.cols << " x " << bgr.rows << " image of type "
                  << bgr.type();
    return -1;
  }
  int wrong = 0;
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      const int c2 = s.channels >= 3 ? 2 : 0, c1 = s.channels >= 3 ? 1 : 0;
      wrong += p[2] != to8(s.at(x, y, 0)) || p[1] != to8(s.at(x, y, c1)) ||
               p[0] != to8(s.at(x, y, c2));
    }
  }
  return wrong;
}
int WrongBgr(const cv::Mat& bgr, const Samples& s) {
  return WrongBgr(bgr, s, [](int v) { return v; });
}

// libpng's grey of the 8-bit samples (the PNG reader's, equal to libpng's
// own conversion by image_file_test).
cv::Mat PngGrey(const Samples& s8) {
  testing::PngFile file;
  file.width = s8.width;
  file.height = s8.height;
  file.color_type = s8.channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB;
  for (int y = 0; y < s8.height; ++y) {
    for (int x = 0; x < s8.width; ++x) {
      for (int c = 0; c < std::min(s8.channels, 3); ++c)
        file.samples.push_back(s8.at(x, y, c));
    }
  }
  return Decode(testing::WritePng(file), ImageChannels::kGray);
}

double Worst(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return 1e9;
  return cv::norm(a, b, cv::NORM_INF);
}

TEST(ImageFormats, TiffsOfEveryLayoutReadExactly) {
  struct Case {
    const char* name;
    int channels, compression;
    bool predictor;
    int tile;
    bool big_endian;
  };
  for (const Case& c :
       {Case{"grey", 1, COMPRESSION_NONE, false, 0, false},
        Case{"RGB LZW", 3, COMPRESSION_LZW, false, 0, false},
        Case{"RGB LZW predictor", 3, COMPRESSION_LZW, true, 0, true},
        Case{"RGB deflate", 3, COMPRESSION_ADOBE_DEFLATE, false, 0, false},
        Case{
            "grey deflate tiles", 1, COMPRESSION_ADOBE_DEFLATE, true, 16, true},
        Case{"RGBA PackBits", 4, COMPRESSION_PACKBITS, false, 0, false},
        Case{"RGB tiles", 3, COMPRESSION_NONE, false, 32, false}}) {
    SCOPED_TRACE(c.name);
    const Samples s = Pattern(c.channels);
    testing::TiffOptions o;
    o.compression = c.compression;
    o.predictor = c.predictor;
    o.tile = c.tile;
    o.big_endian = c.big_endian;
    const std::string tiff = testing::WriteTiff(s, o);
    ASSERT_FALSE(tiff.empty());
    EXPECT_EQ(WrongBgr(Decode(tiff, ImageChannels::kBgr), s), 0);
    EXPECT_EQ(Worst(Decode(tiff, ImageChannels::kGray), PngGrey(s)), 0.0);
  }
}

// A layout the sample-by-sample path leaves to libtiff's RGBA conversion:
// an 8-bit palette (16-bit entries v * 257) reads as its colours.
TEST(ImageFormats, PaletteTiffReadsAsItsColours) {
  const Samples index = Pattern(1);
  testing::TiffOptions o;
  o.compression = COMPRESSION_LZW;
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 256; ++i)
      o.colormap.push_back(PaletteColour(i, c) * 257);
  }
  const Samples expected = PaletteImage(index);
  const std::string tiff = testing::WriteTiff(index, o);
  ASSERT_FALSE(tiff.empty());
  EXPECT_EQ(WrongBgr(Decode(tiff, ImageChannels::kBgr), expected), 0);
  EXPECT_EQ(Worst(Decode(tiff, ImageChannels::kGray), PngGrey(expected)), 0.0);
}

// 16 bits: full-range samples v * 257 + low come back as v (rounding by
// 257); 12-bit samples (the largest 4095) scale by 255 / 4095 to nearest.
TEST(ImageFormats, SixteenBitTiffsMapToEightBitsByTheirSignificantBits) {
  for (int channels : {1, 3}) {
    SCOPED_TRACE(channels);
    testing::TiffOptions o;
    o.bits = 16;
    o.compression = COMPRESSION_LZW;
    const Samples full = Pattern(channels, 257);
    const std::string tiff = testing::WriteTiff(full, o);
    EXPECT_EQ(WrongBgr(Decode(tiff, ImageChannels::kBgr),
                       full,
                       [](int v) { return v / 257; }),
              0);
    EXPECT_EQ(
        Worst(Decode(tiff, ImageChannels::kGray), PngGrey(Pattern(channels))),
        0.0);
    // +-100 around v * 257 still rounds to v.
    Samples noisy = full;
    for (size_t i = 0; i < noisy.v.size(); ++i) {
      noisy.v[i] =
          std::clamp(noisy.v[i] + static_cast<int>(i % 201) - 100, 0, 65535);
    }
    noisy.v[0] = 65535;
    EXPECT_EQ(
        WrongBgr(
            Decode(testing::WriteTiff(noisy, o), ImageChannels::kBgr),
            noisy,
            [](int v) { return static_cast<int>(std::lround(v / 257.0)); }),
        0);
    Samples twelve = Pattern(channels, 16, 3);  // 3 .. 4083
    twelve.v[0] = 4095;
    EXPECT_EQ(
        WrongBgr(Decode(testing::WriteTiff(twelve, o), ImageChannels::kBgr),
                 twelve,
                 [](int v) {
                   return static_cast<int>(std::lround(v * 255.0 / 4095.0));
                 }),
        0);
  }
}

// Orientation 6 (the stored image's top row is the displayed right
// column): turned a quarter clockwise, as for EXIF.
TEST(ImageFormats, TiffOrientationTurnsTheImageUpright) {
  const Samples s = Pattern(1);
  testing::TiffOptions o;
  o.orientation = ORIENTATION_RIGHTTOP;
  const cv::Mat gray = Decode(testing::WriteTiff(s, o), ImageChannels::kGray);
  ASSERT_EQ(gray.rows, kWidth);
  ASSERT_EQ(gray.cols, kHeight);
  int wrong = 0;
  for (int r = 0; r < kWidth; ++r) {
    for (int c = 0; c < kHeight; ++c)
      wrong += gray.at<uchar>(r, c) != s.at(r, kHeight - 1 - c, 0);
  }
  EXPECT_EQ(wrong, 0);
}

TEST(ImageFormats, WebpLosslessReadsExactlyAndLossyClosely) {
  const Samples s = Pattern(3);
  const std::string lossless = testing::WriteWebp(s, true);
  ASSERT_FALSE(lossless.empty());
  EXPECT_EQ(WrongBgr(Decode(lossless, ImageChannels::kBgr), s), 0);
  EXPECT_EQ(Worst(Decode(lossless, ImageChannels::kGray), PngGrey(s)), 0.0);
  // Lossy at quality 95 on this sharp pattern: within JPEG-like levels.
  const std::string lossy = testing::WriteWebp(s, false, 95);
  const cv::Mat grey = Decode(lossy, ImageChannels::kGray);
  ASSERT_EQ(grey.size(), cv::Size(kWidth, kHeight));
  cv::Mat diff;
  cv::absdiff(grey, PngGrey(s), diff);
  EXPECT_LT(cv::mean(diff)[0], 6.0);
}

TEST(ImageFormats, BmpsOfEveryLayoutReadExactly) {
  const Samples rgb = Pattern(3), grey = Pattern(1);
  EXPECT_EQ(
      WrongBgr(Decode(testing::WriteStbBmp(rgb), ImageChannels::kBgr), rgb), 0);
  for (bool top_down : {false, true}) {
    SCOPED_TRACE(top_down ? "top-down" : "bottom-up");
    for (int bits : {24, 32}) {
      const std::string bmp = testing::WriteBmp(rgb, bits, top_down);
      EXPECT_EQ(WrongBgr(Decode(bmp, ImageChannels::kBgr), rgb), 0) << bits;
      EXPECT_EQ(Worst(Decode(bmp, ImageChannels::kGray), PngGrey(rgb)), 0.0)
          << bits;
    }
    const std::string palette = testing::WriteBmp(grey, 8, top_down);
    EXPECT_EQ(Worst(Decode(palette, ImageChannels::kGray), PngGrey(grey)), 0.0);
  }
  // A colour palette.
  std::vector<std::uint32_t> colours;  // B, G, R, 0
  for (int i = 0; i < 256; ++i) {
    colours.push_back(PaletteColour(i, 2) | PaletteColour(i, 1) << 8 | i << 16);
  }
  const Samples expected = PaletteImage(grey);
  EXPECT_EQ(WrongBgr(Decode(testing::WriteBmp(grey, 8, false, 0, colours),
                            ImageChannels::kBgr),
                     expected),
            0);
}

TEST(ImageFormats, PnmsOfEveryKindReadExactly) {
  for (bool plain : {false, true}) {
    SCOPED_TRACE(plain ? "plain" : "binary");
    const Samples grey = Pattern(1), rgb = Pattern(3);
    const std::string pgm = testing::WritePnm(grey, 255, plain);
    EXPECT_EQ(pgm.substr(0, 2), plain ? "P2" : "P5");
    EXPECT_EQ(Worst(Decode(pgm, ImageChannels::kGray), PngGrey(grey)), 0.0);
    const std::string ppm = testing::WritePnm(rgb, 255, plain);
    EXPECT_EQ(WrongBgr(Decode(ppm, ImageChannels::kBgr), rgb), 0);
    EXPECT_EQ(Worst(Decode(ppm, ImageChannels::kGray), PngGrey(rgb)), 0.0);
    // 16 bits (maxval 65535): v * 257 comes back as v; maxval 1023 scales
    // by 255 / 1023 to nearest.
    const Samples wide = Pattern(3, 257);
    EXPECT_EQ(WrongBgr(Decode(testing::WritePnm(wide, 65535, plain),
                              ImageChannels::kBgr),
                       rgb),
              0);
    Samples ten = Pattern(1, 4, 3);
    EXPECT_EQ(
        WrongBgr(
            Decode(testing::WritePnm(ten, 1023, plain), ImageChannels::kBgr),
            ten,
            [](int v) {
              return static_cast<int>(std::lround(v * 255.0 / 1023.0));
            }),
        0);
    // PBM: 0 black, 1 white.
    Samples bits = grey;
    for (int& v : bits.v) v = v > 127;
    EXPECT_EQ(
        WrongBgr(Decode(testing::WritePnm(bits, 1, plain), ImageChannels::kBgr),
                 bits,
                 [](int v) { return v * 255; }),
        0);
  }
}

// ---- The same rendered views in every format -------------------------------

struct Format {
  const char* name;
  std::string (*write)(const Samples& grey);
};

Samples FromMat(const cv::Mat& gray, int channels, int scale = 1) {
  Samples s;
  s.width = gray.cols;
  s.height = gray.rows;
  s.channels = channels;
  for (int y = 0; y < gray.rows; ++y) {
    for (int x = 0; x < gray.cols; ++x) {
      for (int c = 0; c < channels; ++c)
        s.v.push_back(gray.at<uchar>(y, x) * scale);
    }
  }
  return s;
}

std::string Tiff(const Samples& s, int bits, int compression) {
  testing::TiffOptions o;
  o.bits = bits;
  o.compression = compression;
  o.rows_per_strip = 16;
  return testing::WriteTiff(s, o);
}

// Every lossless format, each from the 8-bit grey view (grey, or R = G =
// B, or 16-bit v * 257).
std::vector<std::pair<std::string, std::string>> LosslessFiles(
    const cv::Mat& gray) {
  const Samples g = FromMat(gray, 1), rgb = FromMat(gray, 3),
                wide = FromMat(gray, 1, 257);
  std::string png, error;
  EXPECT_TRUE(EncodePng(gray, &png, &error)) << error;
  return {{"png", png},
          {"bmp 8-bit", testing::WriteBmp(g, 8, false)},
          {"bmp 24-bit", testing::WriteStbBmp(rgb)},
          {"tiff 8-bit", Tiff(g, 8, COMPRESSION_NONE)},
          {"tiff 16-bit", Tiff(wide, 16, COMPRESSION_NONE)},
          {"tiff LZW", Tiff(rgb, 8, COMPRESSION_LZW)},
          {"tiff deflate", Tiff(g, 8, COMPRESSION_ADOBE_DEFLATE)},
          {"pgm", testing::WritePnm(g, 255, false)},
          {"ppm", testing::WritePnm(rgb, 255, false)},
          {"webp lossless", testing::WriteWebp(rgb, true)}};
}

class ImageFormatsOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("handeye_image_formats_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Put(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  std::string Refusal(const std::string& name, const std::string& bytes) const {
    const std::string path = Put(name, bytes);
    cv::Mat image;
    std::string error;
    EXPECT_FALSE(ReadImageFile(path, ImageChannels::kGray, &image, &error))
        << name;
    EXPECT_NE(error.find("'" + path + "'"), std::string::npos) << error;
    return error;
  }
  fs::path dir_;
};

// Rendered chessboard and ChArUco views (realistic blur, noise, light)
// saved in every lossless format read back to the PNG's pixels and give
// its corners to 1e-6 px; as JPEG (quality 95) every view is still found
// with every corner, within 0.1 px RMS of the truth.
TEST_F(ImageFormatsOnDisk, EveryFormatGivesTheSameCorners) {
  const CameraModel camera = testing::TestCamera();
  TargetSpec charuco;
  charuco.type = TargetType::kCharuco;
  charuco.cols = 5;
  charuco.rows = 7;
  charuco.square = 0.03;
  charuco.marker = 0.022;
  charuco.dictionary = "DICT_6X6_250";
  int views = 0;
  for (const TargetSpec& target :
       {testing::TestTarget(TargetType::kChessboard), charuco}) {
    for (const auto& [tilt, roll] :
         {std::pair{0.3, 0.2}, {0.5, -0.6}, {0.15, 1.2}}) {
      SCOPED_TRACE(std::string(TargetTypeName(target.type)) + " tilt " +
                   std::to_string(tilt));
      const Rigid3d pose = testing::ViewPose(target, tilt, roll);
      cv::Mat view;
      std::string error;
      ASSERT_TRUE(RenderTarget(
          camera, target, pose, testing::Realistic(views + 5), &view, &error))
          << error;
      ++views;
      std::vector<CornerObservation> reference;
      for (const auto& [name, bytes] : LosslessFiles(view)) {
        SCOPED_TRACE(name);
        ASSERT_FALSE(bytes.empty());
        cv::Mat gray;
        ASSERT_TRUE(ReadImageFile(
            Put("view", bytes), ImageChannels::kGray, &gray, &error))
            << error;
        EXPECT_EQ(Worst(gray, view), 0.0);
        std::vector<CornerObservation> corners;
        ASSERT_TRUE(
            DetectTarget(gray, target, DetectOptions(), &corners, &error))
            << error;
        if (reference.empty()) {
          reference = corners;
          ASSERT_GE(reference.size(), 20u);
          continue;
        }
        ASSERT_EQ(corners.size(), reference.size());
        double worst = 0.0;
        for (size_t i = 0; i < corners.size(); ++i) {
          EXPECT_EQ(corners[i].id, reference[i].id);
          worst = std::max(worst, (corners[i].uv - reference[i].uv).norm());
        }
        EXPECT_LE(worst, 1e-6);
      }
      // JPEG: every view found, every corner, close to the truth.
      const std::vector<unsigned char> grey(view.datastart, view.dataend);
      cv::Mat gray;
      ASSERT_TRUE(ReadImageFile(
          Put("view.jpg",
              testing::WriteJpeg(grey, view.cols, view.rows, 1, false)),
          ImageChannels::kGray,
          &gray,
          &error))
          << error;
      std::vector<CornerObservation> corners;
      ASSERT_TRUE(DetectTarget(gray, target, DetectOptions(), &corners, &error))
          << error;
      EXPECT_EQ(corners.size(), reference.size());
      EXPECT_LT(testing::RmsError(corners,
                                  testing::TrueCorners(camera, target, pose),
                                  testing::IdentityIds(target)),
                0.1);
    }
  }
}

TEST_F(ImageFormatsOnDisk, BrokenFilesAreRefusedWithTheirPath) {
  const Samples rgb = Pattern(3), grey = Pattern(1);
  auto refused = [&](const std::string& name,
                     const std::string& bytes,
                     const std::string& why) {
    const std::string error = Refusal(name, bytes);
    EXPECT_NE(error.find(why), std::string::npos) << name << ": " << error;
  };
  const std::string tiff = testing::WriteTiff(rgb, testing::TiffOptions());
  refused("cut.tif", tiff.substr(0, tiff.size() / 2), "TIFF: ");
  refused("header.tif", tiff.substr(0, 6), "TIFF: ");
  testing::TiffOptions lzw;
  lzw.compression = COMPRESSION_LZW;
  const std::string packed = testing::WriteTiff(rgb, lzw);
  std::string scrambled = packed;
  for (size_t i = 8; i < scrambled.size() / 2; ++i)
    scrambled[i] = static_cast<char>(i * 37);
  refused("scrambled.tif", scrambled, "TIFF: ");
  const std::string webp = testing::WriteWebp(rgb, true);
  refused("cut.webp", webp.substr(0, webp.size() / 2), "WebP: ");
  // A VP8X header whose flags say animation (bit 1).
  std::string animated =
      std::string("RIFF\x16\0\0\0WEBPVP8X\x0a\0\0\0\x02\0\0\0", 24);
  animated += std::string("\x0f\0\0\x0f\0\0", 6);
  refused("anim.webp", animated, "WebP: an animated file");
  const std::string bmp = testing::WriteBmp(rgb, 24, false);
  refused("cut.bmp", bmp.substr(0, bmp.size() - 10), "BMP: file truncated");
  Samples none =
      rgb;  // 67 x 0 (a fuzzer's find: stb_image gave an empty image)
  none.height = 0;
  refused("empty.bmp",
          testing::WriteBmp(none, 24, false),
          "BMP: an image of 67 x 0 pixels");
  refused("rle.bmp",
          testing::WriteBmp(grey, 8, false, 1),
          "BMP: RLE-compressed (BI_RLE8)");
  refused("rle4.bmp",
          testing::WriteBmp(grey, 8, false, 2),
          "BMP: RLE-compressed (BI_RLE4)");
  const std::string pgm = testing::WritePnm(grey, 255, false);
  refused("cut.pgm", pgm.substr(0, pgm.size() - 1), "PNM: file truncated");
  const std::string plain = testing::WritePnm(grey, 255, true);
  refused("cut_plain.pgm", plain.substr(0, plain.size() / 2), "PNM: ");
  refused("bad.pgm", "P5\n3 2\n0\n\0\0\0\0\0\0", "PNM: ");
  refused(
      "huge.pgm", "P5\n100000 100000\n255\n", "PNM: 100000 x 100000 pixels");
  refused("anim.gif",
          "GIF89a\x01\0\x01\0",
          "a GIF file; the formats read are PNG, JPEG, TIFF");
}

}  // namespace
}  // namespace handeye
