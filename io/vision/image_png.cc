// PNG reading and writing on libpng (io/vision/image_file.h).
#include <cstdio>
#include <cstring>
#include <vector>

#include <png.h>
#include <zlib.h>

#include "io/vision/image_file.h"
#include "io/vision/internal/image_codecs.h"

// libpng reports errors by longjmp. Every function below that calls setjmp
// holds only trivially destructible locals, and the callbacks libpng calls
// hold no C++ object across a jump: a jump lands in the function that set
// it, with no C++ frame in between. The images and row tables are allocated
// by the callers, between the jumping phases.

namespace handeye {
namespace {

// libpng's error message (the error pointer of a read or write struct).
struct PngErrorText {
  char message[256] = {0};
};

void PngError(png_structp png, png_const_charp message) {
  auto* text = static_cast<PngErrorText*>(png_get_error_ptr(png));
  std::snprintf(text->message, sizeof(text->message), "%s", message);
  png_longjmp(png, 1);
}

void PngWarning(png_structp, png_const_charp) {}

// A libpng read or write struct with its info and error text, freed at the
// end of the scope; info is null when libpng could not allocate them.
struct PngHandle {
  explicit PngHandle(bool writing) : write(writing) {
    png = write ? png_create_write_struct(PNG_LIBPNG_VER_STRING, &text,
                                          PngError, PngWarning)
                : png_create_read_struct(PNG_LIBPNG_VER_STRING, &text,
                                         PngError, PngWarning);
    info = png != nullptr ? png_create_info_struct(png) : nullptr;
  }
  ~PngHandle() {
    if (png == nullptr) return;
    if (write) {
      png_destroy_write_struct(&png, &info);
    } else {
      png_destroy_read_struct(&png, &info, nullptr);
    }
  }
  PngHandle(const PngHandle&) = delete;
  PngHandle& operator=(const PngHandle&) = delete;

  PngErrorText text;  // first: libpng is given its address
  bool write;
  png_structp png = nullptr;
  png_infop info = nullptr;
};

// ---- PNG reading ---------------------------------------------------------

struct PngSource {
  const unsigned char* data;
  size_t size;
  size_t at;
};

void PngRead(png_structp png, png_bytep out, png_size_t n) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (n > source->size - source->at) png_error(png, "file truncated");
  std::memcpy(out, source->data + source->at, n);
  source->at += n;
}

// Reads the header and sets cv::imread's transforms for 8-bit grey or BGR.
// On success *channels and *rowbytes are those of the rows libpng will give;
// *luma says that they are RGB rows for LumaRow (grey of a plain 8-bit RGB
// file: the same pixels as libpng's conversion, in a quarter of its time).
bool PngStart(png_structp png, png_infop info, bool gray, png_uint_32* width,
              png_uint_32* height, int* channels, size_t* rowbytes,
              bool* luma) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  int bit_depth = 0, color_type = 0, interlace = 0;
  png_get_IHDR(png, info, width, height, &bit_depth, &color_type, &interlace,
               nullptr, nullptr);
  // The data's integrity is the chunks' CRCs; zlib's Adler-32 of the same
  // bytes again would cost a tenth of the decoding.
  png_set_option(png, PNG_IGNORE_ADLER32, PNG_OPTION_ON);
  *luma = gray && color_type == PNG_COLOR_TYPE_RGB && bit_depth == 8 &&
          interlace == PNG_INTERLACE_NONE &&
          png_get_valid(png, info,
                        PNG_INFO_tRNS | PNG_INFO_gAMA | PNG_INFO_sRGB |
                            PNG_INFO_iCCP | PNG_INFO_cHRM) == 0;
  if (*luma) {
    png_read_update_info(png, info);
    *channels = png_get_channels(png, info);
    *rowbytes = png_get_rowbytes(png, info);
    return true;
  }
  if (bit_depth == 16) png_set_strip_16(png);
  png_set_strip_alpha(png);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0 && bit_depth < 8) {
    png_set_expand_gray_1_2_4_to_8(png);
  }
  if (gray) {
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  } else if (color_type & PNG_COLOR_MASK_COLOR) {
    png_set_bgr(png);
  } else {
    png_set_gray_to_rgb(png);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  *channels = png_get_channels(png, info);
  *rowbytes = png_get_rowbytes(png, info);
  return true;
}

bool PngFinish(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

// The rows of a *luma file (PngStart) one by one through `rgb`, each to
// its grey row.
bool PngFinishLuma(png_structp png, png_infop info, png_bytep rgb,
                   png_bytepp rows, png_uint_32 width, png_uint_32 height) {
  if (setjmp(png_jmpbuf(png))) return false;
  for (png_uint_32 y = 0; y < height; ++y) {
    png_read_row(png, rgb, nullptr);
    image_codecs::LumaRow(rgb, rows[y], width);
  }
  png_read_end(png, info);
  return true;
}

}  // namespace

namespace image_codecs {

bool DecodePng(const std::string& bytes, bool gray, cv::Mat* image,
               std::string* error) {
  PngSource source{reinterpret_cast<const unsigned char*>(bytes.data()),
                   bytes.size(), 0};
  PngHandle handle(false);
  png_structp png = handle.png;
  png_infop info = handle.info;
  if (info == nullptr) {
    *error = "PNG: out of memory";
    return false;
  }
  png_set_read_fn(png, &source, PngRead);
  png_uint_32 width = 0, height = 0;
  int channels = 0;
  size_t rowbytes = 0;
  bool luma = false;
  if (!PngStart(png, info, gray, &width, &height, &channels, &rowbytes,
                &luma)) {
    *error = std::string("PNG: ") + handle.text.message;
    return false;
  }
  if (TooLarge(width, height, error)) return false;
  const int want = gray && !luma ? 1 : 3;
  if (channels != want || rowbytes != static_cast<size_t>(width) * want) {
    *error = "PNG: unexpected row layout (" + std::to_string(channels) +
             " channels, " + std::to_string(rowbytes) + " bytes a row)";
    return false;
  }
  cv::Mat out(static_cast<int>(height), static_cast<int>(width),
              gray ? CV_8UC1 : CV_8UC3);
  std::vector<png_bytep> rows(height);
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = out.ptr<png_byte>(y);
  std::vector<png_byte> rgb(luma ? rowbytes : 0);
  if (luma ? !PngFinishLuma(png, info, rgb.data(), rows.data(), width, height)
           : !PngFinish(png, info, rows.data())) {
    *error = std::string("PNG: ") + handle.text.message;
    return false;
  }
  png_uint_32 exif_size = 0;
  png_bytep exif = nullptr;
  if (png_get_eXIf_1(png, info, &exif_size, &exif) != 0 && exif != nullptr) {
    ApplyExifOrientation(ExifOrientation(exif, exif_size), &out);
  }
  *image = out;
  return true;
}

}  // namespace image_codecs

namespace {

// ---- PNG writing ---------------------------------------------------------

struct PngSink {
  std::string* out;
};

void PngWrite(png_structp png, png_bytep data, png_size_t n) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  bool appended = true;
  try {
    sink->out->append(reinterpret_cast<const char*>(data), n);
  } catch (...) {
    appended = false;
  }
  if (!appended) png_error(png, "out of memory");
}

void PngFlush(png_structp) {}

bool PngEncodeRows(png_structp png, png_infop info, png_uint_32 width,
                   png_uint_32 height, bool gray, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, width, height, 8,
               gray ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE,
               PNG_FILTER_TYPE_BASE);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  png_write_info(png, info);
  if (!gray) png_set_bgr(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

}  // namespace

bool EncodePng(const cv::Mat& image, std::string* png, std::string* error) {
  if (image.empty() ||
      (image.type() != CV_8UC1 && image.type() != CV_8UC3)) {
    *error = "PNG encoding takes a non-empty 8-bit grey or BGR image";
    return false;
  }
  std::string bytes;
  PngSink sink{&bytes};
  PngHandle handle(true);
  png_structp write = handle.png;
  png_infop info = handle.info;
  if (info == nullptr) {
    *error = "PNG encoding: out of memory";
    return false;
  }
  png_set_write_fn(write, &sink, PngWrite, PngFlush);
  std::vector<png_bytep> rows(image.rows);
  for (int y = 0; y < image.rows; ++y) {
    rows[y] = const_cast<png_bytep>(image.ptr<png_byte>(y));
  }
  if (!PngEncodeRows(write, info, image.cols, image.rows,
                     image.channels() == 1, rows.data())) {
    *error = std::string("PNG encoding: ") + handle.text.message;
    return false;
  }
  *png = std::move(bytes);
  return true;
}

}  // namespace handeye
