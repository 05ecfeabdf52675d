// Test image files written and read with libpng and libjpeg directly,
// independently of io/vision/image_file: a PNG of any colour type, depth
// and interlace, a baseline or progressive JPEG, and libpng's own grey
// conversion (what cv::imread(IMREAD_GRAYSCALE) does to an 8-bit RGB PNG).
#ifndef HANDEYE_TESTS_IO_VISION_IMAGE_WRITERS_H_
#define HANDEYE_TESTS_IO_VISION_IMAGE_WRITERS_H_

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <jpeglib.h>
#include <png.h>

namespace handeye {
namespace testing {

// ---- A PNG writer on libpng: any colour type, depth, interlace ----------

struct PngFile {
  int width = 0, height = 0;
  int color_type = PNG_COLOR_TYPE_RGB;
  int bit_depth = 8;
  bool interlaced = false;
  std::vector<png_color> palette;  // PNG_COLOR_TYPE_PALETTE
  // Samples row by row, channel by channel, of the colour type's channels;
  // 16-bit samples as values up to 65535.
  std::vector<int> samples;
  std::string exif;  // an eXIf chunk's TIFF bytes, when not empty
};

inline void AppendBytes(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), n);
}

// One row of `file` in the file's packed form.
inline std::vector<png_byte> PackRow(const PngFile& file, int channels, int y) {
  std::vector<png_byte> row;
  const int width = file.width;
  const int* s = file.samples.data() + static_cast<size_t>(y) * width * channels;
  if (file.bit_depth == 16) {
    for (int i = 0; i < width * channels; ++i) {
      row.push_back(static_cast<png_byte>(s[i] >> 8));
      row.push_back(static_cast<png_byte>(s[i] & 0xff));
    }
  } else if (file.bit_depth == 8) {
    for (int i = 0; i < width * channels; ++i) row.push_back(s[i]);
  } else {  // 1, 2 or 4 bits of one channel, most significant first
    const int per_byte = 8 / file.bit_depth;
    row.assign((width + per_byte - 1) / per_byte, 0);
    for (int x = 0; x < width; ++x) {
      const int shift = 8 - file.bit_depth * (x % per_byte + 1);
      row[x / per_byte] |= static_cast<png_byte>(s[x] << shift);
    }
  }
  return row;
}

inline std::string WritePng(const PngFile& file) {
  std::string bytes;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  const int channels = file.color_type == PNG_COLOR_TYPE_RGB         ? 3
                       : file.color_type == PNG_COLOR_TYPE_RGB_ALPHA  ? 4
                       : file.color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                                                                      : 1;
  std::vector<std::vector<png_byte>> rows;
  for (int y = 0; y < file.height; ++y) {
    rows.push_back(PackRow(file, channels, y));
  }
  std::vector<png_bytep> pointers;
  for (auto& row : rows) pointers.push_back(row.data());
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_set_write_fn(png, &bytes, AppendBytes, nullptr);
    png_set_IHDR(png, info, file.width, file.height, file.bit_depth,
                 file.color_type,
                 file.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    if (!file.palette.empty()) {
      png_set_PLTE(png, info, file.palette.data(),
                   static_cast<int>(file.palette.size()));
    }
    if (!file.exif.empty()) {
      png_set_eXIf_1(png, info, static_cast<png_uint_32>(file.exif.size()),
                     reinterpret_cast<png_bytep>(
                         const_cast<char*>(file.exif.data())));
    }
    png_write_info(png, info);
    png_write_image(png, pointers.data());
    png_write_end(png, info);
  } else {
    bytes.clear();
  }
  png_destroy_write_struct(&png, &info);
  return bytes;
}

// ---- A JPEG writer on libjpeg --------------------------------------------

// `exif`, when not empty: TIFF bytes written as the APP1 "Exif" marker.
inline std::string WriteJpeg(const std::vector<unsigned char>& samples,
                             int width, int height, int components,
                             bool progressive, const std::string& exif = "") {
  jpeg_compress_struct cinfo;
  jpeg_error_mgr errors;
  cinfo.err = jpeg_std_error(&errors);
  jpeg_create_compress(&cinfo);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &out, &size);
  cinfo.image_width = width;
  cinfo.image_height = height;
  cinfo.input_components = components;
  cinfo.in_color_space = components == 3 ? JCS_RGB : JCS_GRAYSCALE;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, 95, TRUE);
  if (progressive) jpeg_simple_progression(&cinfo);
  jpeg_start_compress(&cinfo, TRUE);
  if (!exif.empty()) {
    const std::string app1 = std::string("Exif\0\0", 6) + exif;
    jpeg_write_marker(&cinfo, JPEG_APP0 + 1,
                      reinterpret_cast<const JOCTET*>(app1.data()),
                      static_cast<unsigned>(app1.size()));
  }
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<unsigned char*>(samples.data()) +
                   static_cast<size_t>(cinfo.next_scanline) * width * components;
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  std::string bytes(reinterpret_cast<const char*>(out), size);
  std::free(out);
  return bytes;
}

// A TIFF structure with one IFD holding the EXIF orientation tag (0x0112,
// one SHORT), little-endian ("II") or big-endian ("MM"), after an unrelated
// tag so that the reader must walk the entries.
inline std::string ExifOrientationTiff(int orientation, bool little_endian) {
  std::string t;
  auto u16 = [&](unsigned v) {
    const char lo = static_cast<char>(v & 0xff), hi = static_cast<char>(v >> 8);
    t += little_endian ? std::string{lo, hi} : std::string{hi, lo};
  };
  auto u32 = [&](unsigned v) {
    u16(little_endian ? v & 0xffff : v >> 16);
    u16(little_endian ? v >> 16 : v & 0xffff);
  };
  t += little_endian ? "II" : "MM";
  u16(42);
  u32(8);  // IFD0 at 8
  u16(2);  // two entries
  u16(0x010f);  // Make, 4 ASCII bytes held in the entry
  u16(2);
  u32(4);
  t += "ACME";
  u16(0x0112);  // Orientation, one SHORT
  u16(3);
  u32(1);
  u16(orientation);
  u16(0);
  u32(0);  // no next IFD
  return t;
}

// ---- libpng's grey -------------------------------------------------------

struct Reader {
  const std::string* bytes;
  size_t at;
};

inline void ReadBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* reader = static_cast<Reader*>(png_get_io_ptr(png));
  std::memcpy(out, reader->bytes->data() + reader->at, n);
  reader->at += n;
}

// What cv::imread(IMREAD_GRAYSCALE) does to an 8-bit RGB PNG: libpng's own
// conversion, png_set_rgb_to_gray(1, 0.299, 0.587).
inline std::vector<unsigned char> LibpngGrey(const std::string& bytes) {
  std::vector<unsigned char> grey;
  Reader reader{&bytes, 0};
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_set_read_fn(png, &reader, ReadBytes);
    png_read_info(png, info);
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);
    png_read_update_info(png, info);
    const png_uint_32 width = png_get_image_width(png, info);
    grey.resize(static_cast<size_t>(width) * png_get_image_height(png, info));
    for (size_t at = 0; at < grey.size(); at += width) {
      png_read_row(png, grey.data() + at, nullptr);
    }
  } else {
    grey.clear();
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return grey;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_IO_VISION_IMAGE_WRITERS_H_
