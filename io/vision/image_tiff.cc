// TIFF reading on libtiff (io/vision/image_file.h), from memory.
//
// 8- and 16-bit grey and RGB(A) with interleaved samples, in strips or
// tiles, under any compression libtiff decodes (none, LZW, deflate,
// PackBits, ...), are read sample by sample: 16-bit samples to 8 bits by
// image_codecs::SixteenToEight (their significant bits taken from the
// image's largest sample), alpha dropped without compositing, RGB to grey
// by LumaRow as for PNG. Every other layout (palette, YCbCr / JPEG-in-TIFF,
// 1-, 2- and 4-bit, separate planes, CMYK, ...) goes through libtiff's own
// RGBA conversion. The Orientation tag turns the image upright as an EXIF
// one does. libtiff's errors and warnings go to the message, never to
// stderr.
#include <algorithm>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <vector>

#include "io/vision/internal/image_codecs.h"

// After OpenCV's headers: tiffio.h deprecates the int64 / uint64 names
// that they use.
#include <tiffio.h>

namespace handeye {
namespace image_codecs {
namespace {

// The most libtiff may allocate at once (a strip or tile buffer, a tag).
constexpr tmsize_t kMaxTiffAllocation = tmsize_t{1} << 29;

struct TiffSource {
  const unsigned char* data;
  toff_t size;
  toff_t at;
  char message[512];
};

tmsize_t TiffRead(thandle_t handle, void* out, tmsize_t n) {
  auto* source = static_cast<TiffSource*>(handle);
  if (n < 0) return -1;
  const toff_t left = source->at < source->size ? source->size - source->at : 0;
  const toff_t take = std::min<toff_t>(static_cast<toff_t>(n), left);
  if (take == 0) return 0;
  std::memcpy(out, source->data + source->at, static_cast<size_t>(take));
  source->at += take;
  return static_cast<tmsize_t>(take);
}

tmsize_t TiffWrite(thandle_t, void*, tmsize_t) { return -1; }

toff_t TiffSeek(thandle_t handle, toff_t offset, int whence) {
  auto* source = static_cast<TiffSource*>(handle);
  toff_t base = 0;
  if (whence == SEEK_CUR) base = source->at;
  if (whence == SEEK_END) base = source->size;
  // Offsets past the end are allowed (reads there give nothing), as for
  // a file; an overflow is not.
  if (offset > ~toff_t{0} - base) return static_cast<toff_t>(-1);
  source->at = base + offset;
  return source->at;
}

int TiffClose(thandle_t) { return 0; }

toff_t TiffSize(thandle_t handle) {
  return static_cast<TiffSource*>(handle)->size;
}

// The bytes are already in memory: libtiff reads strips from them directly.
int TiffMap(thandle_t handle, void** base, toff_t* size) {
  auto* source = static_cast<TiffSource*>(handle);
  *base = const_cast<unsigned char*>(source->data);
  *size = source->size;
  return 1;
}

void TiffUnmap(thandle_t, void*, toff_t) {}

// libtiff's error for this file: the first one is kept (later ones are
// usually its consequences).
int TiffError(TIFF*,
              void* user_data,
              const char* module,
              const char* format,
              va_list args) {
  auto* source = static_cast<TiffSource*>(user_data);
  if (source->message[0] == '\0') {
    char text[448];
    std::vsnprintf(text, sizeof(text), format, args);
    std::snprintf(source->message,
                  sizeof(source->message),
                  "%s%s%s",
                  module != nullptr ? module : "",
                  module != nullptr ? ": " : "",
                  text);
  }
  return 1;  // handled: libtiff's global handler (stderr) is not called
}

int TiffWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

// libtiff's process-wide handlers, used by the few calls that do not go
// through a file's own, print to stderr: silenced once.
void SilenceGlobalHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    TIFFSetErrorHandler(nullptr);
    TIFFSetWarningHandler(nullptr);
  });
}

struct TiffHandle {
  TIFF* tif = nullptr;
  ~TiffHandle() {
    if (tif != nullptr) TIFFClose(tif);
  }
};

// The layout read sample by sample (the file's header says which).
struct Layout {
  std::uint32_t width = 0, height = 0;
  std::uint16_t bits = 0, samples = 0, photometric = 0, planar = 0,
                format = SAMPLEFORMAT_UINT;
  int keep = 0;  // channels kept: 1 grey, 3 RGB; 0 for libtiff's RGBA path
};

// The samples of a strip or tile: `rows` rows of `cols` pixels at
// (x0, y0), `stride` samples a row, into out (CV_8UC(keep) or
// CV_16UC(keep)).
template <typename T>
void CopyBlock(const Layout& l,
               const T* block,
               std::uint32_t x0,
               std::uint32_t y0,
               std::uint32_t cols,
               std::uint32_t rows,
               size_t stride,
               cv::Mat* out) {
  for (std::uint32_t r = 0; r < rows; ++r) {
    const T* in = block + r * stride;
    T* to = out->ptr<T>(static_cast<int>(y0 + r)) + size_t{x0} * l.keep;
    for (std::uint32_t c = 0; c < cols; ++c, in += l.samples) {
      for (int k = 0; k < l.keep; ++k) *to++ = in[k];
    }
  }
}

// Every strip or tile decoded into out. False with libtiff's message in
// source->message (or one of its own) on a decoding error.
template <typename T>
bool ReadSamples(TIFF* tif, const Layout& l, TiffSource* source, cv::Mat* out) {
  const size_t pixel_bytes = size_t{l.samples} * sizeof(T);
  std::vector<T> buffer;
  if (TIFFIsTiled(tif)) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(tif, TIFFTAG_TILELENGTH, &th);
    const tmsize_t size = TIFFTileSize(tif);
    if (tw == 0 || th == 0 || size > kMaxTiffAllocation ||
        size != static_cast<tmsize_t>(size_t{tw} * th * pixel_bytes)) {
      std::snprintf(source->message,
                    sizeof(source->message),
                    "unexpected tile layout (%u x %u, %lld bytes)",
                    tw,
                    th,
                    static_cast<long long>(size));
      return false;
    }
    buffer.resize(static_cast<size_t>(size) / sizeof(T));
    for (std::uint32_t y = 0; y < l.height; y += th) {
      for (std::uint32_t x = 0; x < l.width; x += tw) {
        if (TIFFReadTile(tif, buffer.data(), x, y, 0, 0) < 0) return false;
        CopyBlock(l,
                  buffer.data(),
                  x,
                  y,
                  std::min(tw, l.width - x),
                  std::min(th, l.height - y),
                  size_t{tw} * l.samples,
                  out);
      }
    }
    return true;
  }
  // Strips row by row (libtiff decodes each strip as it goes): one row of
  // memory whatever the strips' size.
  buffer.resize(size_t{l.width} * l.samples);
  const tmsize_t row_bytes = TIFFScanlineSize(tif);
  if (row_bytes != static_cast<tmsize_t>(size_t{l.width} * pixel_bytes)) {
    std::snprintf(source->message,
                  sizeof(source->message),
                  "unexpected row layout (%lld bytes a row)",
                  static_cast<long long>(row_bytes));
    return false;
  }
  for (std::uint32_t y = 0; y < l.height; ++y) {
    if (TIFFReadScanline(tif, buffer.data(), y, 0) < 0) return false;
    CopyBlock(l, buffer.data(), 0, y, l.width, 1, 0, out);
  }
  return true;
}

// 8-bit grey or RGB samples (CV_8UC1 / CV_8UC3, R first) to the output.
void ToOutput(const cv::Mat& samples, bool gray, cv::Mat* out) {
  if (samples.channels() == 1) {
    if (gray) {
      *out = samples;
    } else {
      cv::merge(std::vector<cv::Mat>{samples, samples, samples}, *out);
    }
    return;
  }
  if (!gray) {
    cv::Mat bgr(samples.rows, samples.cols, CV_8UC3);
    const int from_to[] = {0, 2, 1, 1, 2, 0};
    cv::mixChannels(&samples, 1, &bgr, 1, from_to, 3);
    *out = bgr;
    return;
  }
  cv::Mat grey(samples.rows, samples.cols, CV_8UC1);
  for (int y = 0; y < samples.rows; ++y) {
    LumaRow(samples.ptr<unsigned char>(y),
            grey.ptr<unsigned char>(y),
            static_cast<std::uint32_t>(samples.cols));
  }
  *out = grey;
}

// The sample-by-sample path (Layout::keep > 0).
bool ReadDirect(
    TIFF* tif, const Layout& l, bool gray, TiffSource* source, cv::Mat* out) {
  const bool sixteen = l.bits == 16;
  cv::Mat samples(static_cast<int>(l.height),
                  static_cast<int>(l.width),
                  CV_MAKETYPE(sixteen ? CV_16U : CV_8U, l.keep));
  if (!(sixteen ? ReadSamples<std::uint16_t>(tif, l, source, &samples)
                : ReadSamples<std::uint8_t>(tif, l, source, &samples))) {
    return false;
  }
  if (l.photometric == PHOTOMETRIC_MINISWHITE) {
    cv::bitwise_not(samples, samples);
  }
  if (sixteen) {
    double max = 0.0;
    cv::minMaxIdx(samples.reshape(1), nullptr, &max);
    const SixteenToEight to8(static_cast<std::uint32_t>(max));
    cv::Mat eight(samples.rows, samples.cols, CV_8UC(l.keep));
    for (int y = 0; y < samples.rows; ++y) {
      const std::uint16_t* in = samples.ptr<std::uint16_t>(y);
      unsigned char* to = eight.ptr<unsigned char>(y);
      for (int i = 0; i < samples.cols * l.keep; ++i) to[i] = to8(in[i]);
    }
    samples = eight;
  }
  ToOutput(samples, gray, out);
  return true;
}

// libtiff's RGBA conversion (any layout it knows), in the file's stored
// row order (the orientation is applied by the caller).
bool ReadRgba(TIFF* tif,
              const Layout& l,
              std::uint16_t orientation,
              bool gray,
              TiffSource* source,
              cv::Mat* out) {
  char message[1024] = {0};
  TIFFRGBAImage img;
  if (!TIFFRGBAImageOK(tif, message) ||
      !TIFFRGBAImageBegin(&img, tif, 1, message)) {
    if (source->message[0] == '\0') {
      std::snprintf(source->message, sizeof(source->message), "%s", message);
    }
    return false;
  }
  img.req_orientation = orientation;
  cv::Mat raster(
      static_cast<int>(l.height), static_cast<int>(l.width), CV_32SC1);
  const int ok = TIFFRGBAImageGet(
      &img, reinterpret_cast<std::uint32_t*>(raster.data), l.width, l.height);
  TIFFRGBAImageEnd(&img);
  if (!ok) return false;
  cv::Mat rgb(raster.rows, raster.cols, CV_8UC3);
  for (int y = 0; y < raster.rows; ++y) {
    const std::uint32_t* in = raster.ptr<std::uint32_t>(y);
    unsigned char* to = rgb.ptr<unsigned char>(y);
    for (int x = 0; x < raster.cols; ++x) {
      *to++ = static_cast<unsigned char>(TIFFGetR(in[x]));
      *to++ = static_cast<unsigned char>(TIFFGetG(in[x]));
      *to++ = static_cast<unsigned char>(TIFFGetB(in[x]));
    }
  }
  ToOutput(rgb, gray, out);
  return true;
}

Layout ReadLayout(TIFF* tif) {
  Layout l;
  TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &l.width);
  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &l.height);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &l.bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &l.samples);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &l.planar);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &l.format);
  if (!TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &l.photometric)) {
    l.photometric = l.samples >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK;
  }
  // Up to 8 samples a pixel (grey or RGB, alpha and extra samples).
  const bool depth = (l.bits == 8 || l.bits == 16) && l.samples <= 8 &&
                     l.format == SAMPLEFORMAT_UINT &&
                     (l.planar == PLANARCONFIG_CONTIG || l.samples == 1);
  if (depth && l.samples >= 1 &&
      (l.photometric == PHOTOMETRIC_MINISBLACK ||
       l.photometric == PHOTOMETRIC_MINISWHITE)) {
    l.keep = 1;
  } else if (depth && l.samples >= 3 && l.photometric == PHOTOMETRIC_RGB) {
    l.keep = 3;
  }
  return l;
}

}  // namespace

bool DecodeTiff(const std::string& bytes,
                bool gray,
                cv::Mat* image,
                std::string* error) {
  SilenceGlobalHandlers();
  TiffSource source{reinterpret_cast<const unsigned char*>(bytes.data()),
                    static_cast<toff_t>(bytes.size()),
                    0,
                    {0}};
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  if (options == nullptr) {
    *error = "TIFF: out of memory";
    return false;
  }
  TIFFOpenOptionsSetMaxSingleMemAlloc(options, kMaxTiffAllocation);
  TIFFOpenOptionsSetErrorHandlerExtR(options, TiffError, &source);
  TIFFOpenOptionsSetWarningHandlerExtR(options, TiffWarning, &source);
  TiffHandle handle;
  handle.tif = TIFFClientOpenExt("image",
                                 "r",
                                 &source,
                                 TiffRead,
                                 TiffWrite,
                                 TiffSeek,
                                 TiffClose,
                                 TiffSize,
                                 TiffMap,
                                 TiffUnmap,
                                 options);
  TIFFOpenOptionsFree(options);
  auto fail = [&](const char* fallback) {
    *error = std::string("TIFF: ") +
             (source.message[0] != '\0' ? source.message : fallback);
    return false;
  };
  if (handle.tif == nullptr) return fail("cannot read the header");
  const Layout layout = ReadLayout(handle.tif);
  if (layout.width == 0 || layout.height == 0) {
    return fail("no image size in the first directory");
  }
  if (TooLarge(layout.width, layout.height, error)) {
    *error = "TIFF: " + *error;
    return false;
  }
  std::uint16_t orientation = ORIENTATION_TOPLEFT;
  TIFFGetFieldDefaulted(handle.tif, TIFFTAG_ORIENTATION, &orientation);
  if (orientation < 1 || orientation > 8) orientation = ORIENTATION_TOPLEFT;
  cv::Mat out;
  const bool read =
      layout.keep > 0
          ? ReadDirect(handle.tif, layout, gray, &source, &out)
          : ReadRgba(handle.tif, layout, orientation, gray, &source, &out);
  if (!read) return fail("cannot decode the image data");
  ApplyExifOrientation(orientation, &out);
  *image = out;
  return true;
}

}  // namespace image_codecs
}  // namespace handeye
