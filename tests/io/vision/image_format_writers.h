// Test image files of the formats beyond PNG and JPEG, written with the
// libraries directly, independently of io/vision/image_file: TIFF
// (libtiff: 8 / 16 bits, grey / RGB / RGBA, any compression, strips or
// tiles, an orientation tag), WebP (libwebp, lossless or lossy), PNM
// (libnetpbm, binary or plain, any maxval), BMP (stb_image_write's 24-bit
// file, and by hand the layouts it does not write: 8-bit palette, 32-bit,
// top-down, RLE headers).
#ifndef HANDEYE_TESTS_IO_VISION_IMAGE_FORMAT_WRITERS_H_
#define HANDEYE_TESTS_IO_VISION_IMAGE_FORMAT_WRITERS_H_

#include <netpbm/pnm.h>
#include <stb/stb_image_write.h>
#include <tiffio.h>
#include <webp/encode.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace handeye {
namespace testing {

// An image's samples, row by row, channel by channel (R first), each
// 0 .. 255 for 8-bit files, 0 .. 65535 (or maxval) for 16-bit ones.
struct Samples {
  int width = 0, height = 0, channels = 1;
  std::vector<int> v;
  int at(int x, int y, int c) const {
    return v[(static_cast<size_t>(y) * width + x) * channels + c];
  }
};

// ---- TIFF on libtiff, written to memory -----------------------------------

struct TiffSink {
  std::string bytes;
  toff_t at = 0;
};

inline tmsize_t TiffSinkRead(thandle_t h, void* out, tmsize_t n) {
  auto* s = static_cast<TiffSink*>(h);
  const toff_t left = s->at < s->bytes.size() ? s->bytes.size() - s->at : 0;
  const toff_t take = std::min<toff_t>(n, left);
  std::memcpy(out, s->bytes.data() + s->at, take);
  s->at += take;
  return static_cast<tmsize_t>(take);
}
inline tmsize_t TiffSinkWrite(thandle_t h, void* data, tmsize_t n) {
  auto* s = static_cast<TiffSink*>(h);
  if (s->at + n > s->bytes.size()) s->bytes.resize(s->at + n);
  std::memcpy(&s->bytes[s->at], data, n);
  s->at += n;
  return n;
}
inline toff_t TiffSinkSeek(thandle_t h, toff_t off, int whence) {
  auto* s = static_cast<TiffSink*>(h);
  s->at = (whence == SEEK_SET   ? 0
           : whence == SEEK_CUR ? s->at
                                : s->bytes.size()) +
          off;
  return s->at;
}
inline int TiffSinkClose(thandle_t) { return 0; }
inline toff_t TiffSinkSize(thandle_t h) {
  return static_cast<TiffSink*>(h)->bytes.size();
}
inline int TiffSinkMap(thandle_t, void**, toff_t*) { return 0; }
inline void TiffSinkUnmap(thandle_t, void*, toff_t) {}

struct TiffOptions {
  int bits = 8;
  int compression =
      COMPRESSION_NONE;    // COMPRESSION_LZW, _ADOBE_DEFLATE, _PACKBITS
  bool predictor = false;  // horizontal differencing
  int tile = 0;            // tile side (multiple of 16); 0: strips
  int rows_per_strip = 7;
  int orientation = 0;  // 0: no tag
  bool big_endian = false;
  // Non-empty: a palette file (3 x 256 16-bit entries, red then green then
  // blue) whose one 8-bit sample is the index.
  std::vector<std::uint16_t> colormap;
};

// `s.channels` 1 (grey), 3 (RGB) or 4 (RGB + unassociated alpha). Empty on
// failure.
inline std::string WriteTiff(const Samples& s, const TiffOptions& o) {
  TiffSink sink;
  TIFF* tif = TIFFClientOpen("test",
                             o.big_endian ? "wb" : "wl",
                             &sink,
                             TiffSinkRead,
                             TiffSinkWrite,
                             TiffSinkSeek,
                             TiffSinkClose,
                             TiffSinkSize,
                             TiffSinkMap,
                             TiffSinkUnmap);
  if (tif == nullptr) return "";
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, s.width);
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, s.height);
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, o.bits);
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, s.channels);
  TIFFSetField(tif,
               TIFFTAG_PHOTOMETRIC,
               !o.colormap.empty() ? PHOTOMETRIC_PALETTE
               : s.channels >= 3   ? PHOTOMETRIC_RGB
                                   : PHOTOMETRIC_MINISBLACK);
  if (!o.colormap.empty()) {
    TIFFSetField(tif,
                 TIFFTAG_COLORMAP,
                 o.colormap.data(),
                 o.colormap.data() + 256,
                 o.colormap.data() + 512);
  }
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif, TIFFTAG_COMPRESSION, o.compression);
  if (o.predictor) TIFFSetField(tif, TIFFTAG_PREDICTOR, PREDICTOR_HORIZONTAL);
  if (s.channels == 4) {
    const std::uint16_t extra[] = {EXTRASAMPLE_UNASSALPHA};
    TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, 1, extra);
  }
  if (o.orientation != 0) TIFFSetField(tif, TIFFTAG_ORIENTATION, o.orientation);
  const int bytes = o.bits / 8;
  auto put = [&](unsigned char* to, int value) {
    if (bytes == 1) {
      *to = static_cast<unsigned char>(value);
    } else {
      const std::uint16_t v = static_cast<std::uint16_t>(value);
      std::memcpy(to, &v, 2);  // native order: libtiff swaps as needed
    }
  };
  bool ok = true;
  const size_t pixel = static_cast<size_t>(s.channels) * bytes;
  if (o.tile > 0) {
    TIFFSetField(tif, TIFFTAG_TILEWIDTH, o.tile);
    TIFFSetField(tif, TIFFTAG_TILELENGTH, o.tile);
    std::vector<unsigned char> buf(o.tile * o.tile * pixel);
    for (int ty = 0; ty < s.height && ok; ty += o.tile) {
      for (int tx = 0; tx < s.width && ok; tx += o.tile) {
        std::fill(buf.begin(), buf.end(), 0);
        for (int y = ty; y < std::min(ty + o.tile, s.height); ++y) {
          for (int x = tx; x < std::min(tx + o.tile, s.width); ++x) {
            for (int c = 0; c < s.channels; ++c) {
              put(&buf[((y - ty) * o.tile + (x - tx)) * pixel + c * bytes],
                  s.at(x, y, c));
            }
          }
        }
        ok = TIFFWriteTile(tif, buf.data(), tx, ty, 0, 0) >= 0;
      }
    }
  } else {
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, o.rows_per_strip);
    std::vector<unsigned char> row(s.width * pixel);
    for (int y = 0; y < s.height && ok; ++y) {
      for (int x = 0; x < s.width; ++x) {
        for (int c = 0; c < s.channels; ++c)
          put(&row[x * pixel + c * bytes], s.at(x, y, c));
      }
      ok = TIFFWriteScanline(tif, row.data(), y, 0) >= 0;
    }
  }
  TIFFClose(tif);
  return ok ? sink.bytes : "";
}

// ---- WebP on libwebp ------------------------------------------------------

// RGB samples (s.channels 3) as a lossless WebP, or lossy at `quality`.
inline std::string WriteWebp(const Samples& s,
                             bool lossless,
                             float quality = 90) {
  std::vector<std::uint8_t> rgb(s.v.begin(), s.v.end());
  std::uint8_t* out = nullptr;
  const size_t size =
      lossless ? WebPEncodeLosslessRGB(
                     rgb.data(), s.width, s.height, s.width * 3, &out)
               : WebPEncodeRGB(
                     rgb.data(), s.width, s.height, s.width * 3, quality, &out);
  std::string bytes(reinterpret_cast<const char*>(out), size);
  WebPFree(out);
  return bytes;
}

// ---- PNM on libnetpbm ------------------------------------------------------

// Grey (channels 1: PGM, or PBM when maxval is 1, 0 black) or RGB (PPM)
// samples up to `maxval`, binary or plain.
inline std::string WritePnm(const Samples& s, int maxval, bool plain) {
  char* data = nullptr;
  size_t size = 0;
  FILE* f = open_memstream(&data, &size);
  const int format = s.channels == 3 ? PPM_FORMAT
                     : maxval == 1   ? PBM_FORMAT
                                     : PGM_FORMAT;
  pnm_writepnminit(f, s.width, s.height, maxval, format, plain ? 1 : 0);
  xel* row = pnm_allocrow(s.width);
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      if (s.channels == 3) {
        PPM_ASSIGN(row[x], s.at(x, y, 0), s.at(x, y, 1), s.at(x, y, 2));
      } else {
        PNM_ASSIGN1(row[x], s.at(x, y, 0));
      }
    }
    pnm_writepnmrow(f, row, s.width, maxval, format, plain ? 1 : 0);
  }
  pnm_freerow(row);
  std::fclose(f);
  std::string bytes(data, size);
  std::free(data);
  return bytes;
}

// ---- BMP ------------------------------------------------------------------

inline void StbAppend(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             size);
}

// RGB samples as stb_image_write's BMP (24-bit, bottom-up).
inline std::string WriteStbBmp(const Samples& s) {
  std::vector<unsigned char> rgb(s.v.begin(), s.v.end());
  std::string bytes;
  stbi_write_bmp_to_func(StbAppend, &bytes, s.width, s.height, 3, rgb.data());
  return bytes;
}

inline void PutLe(std::string* b, std::uint32_t v, int n) {
  for (int i = 0; i < n; ++i)
    b->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// A BITMAPINFOHEADER file by hand: `bits` 8 (grey samples through a grey
// palette, or RGB samples through `palette` indices given as samples), 24
// or 32 (BGRA, alpha 255); top-down when `top_down`; `compression` written
// as given (1, 2: RLE headers, for refusals).
inline std::string WriteBmp(const Samples& s,
                            int bits,
                            bool top_down,
                            int compression = 0,
                            const std::vector<std::uint32_t>& palette = {}) {
  const int row = (s.width * bits + 31) / 32 * 4;
  const int colours = bits == 8 ? 256 : 0;
  const std::uint32_t offset = 14 + 40 + 4 * colours;
  std::string b = "BM";
  PutLe(&b, offset + row * s.height, 4);
  PutLe(&b, 0, 4);
  PutLe(&b, offset, 4);
  PutLe(&b, 40, 4);
  PutLe(&b, s.width, 4);
  PutLe(&b, top_down ? static_cast<std::uint32_t>(-s.height) : s.height, 4);
  PutLe(&b, 1, 2);
  PutLe(&b, bits, 2);
  PutLe(&b, compression, 4);
  PutLe(&b, row * s.height, 4);
  PutLe(&b, 2835, 4);
  PutLe(&b, 2835, 4);
  PutLe(&b, colours, 4);
  PutLe(&b, 0, 4);
  for (int i = 0; i < colours; ++i) {
    PutLe(&b,
          palette.empty() ? (i | i << 8 | i << 16) : palette[i],
          4);  // B, G, R, 0
  }
  for (int k = 0; k < s.height; ++k) {
    const int y = top_down ? k : s.height - 1 - k;
    std::string r;
    for (int x = 0; x < s.width; ++x) {
      if (bits == 8) {
        r.push_back(static_cast<char>(s.at(x, y, 0)));
      } else {
        for (int c : {2, 1, 0})
          r.push_back(static_cast<char>(s.at(x, y, s.channels == 3 ? c : 0)));
        if (bits == 32) r.push_back('\xff');
      }
    }
    r.resize(row, '\0');
    b += r;
  }
  return b;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_IO_VISION_IMAGE_FORMAT_WRITERS_H_
