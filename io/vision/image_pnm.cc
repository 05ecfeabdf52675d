// PBM / PGM / PPM reading on libnetpbm (io/vision/image_file.h): binary
// (P4, P5, P6) and plain ASCII (P1, P2, P3) files of any maxval up to
// 65535. A sample v becomes v * 255 / maxval to nearest (exact for
// maxval 255; a 16-bit file written as v * 257 with maxval 65535 gives v
// back); PBM's black is 0 and white 255; RGB to grey by LumaRow as for
// PNG.
//
// libnetpbm reports errors by longjmp to one process-wide jump buffer and
// message function, so its calls are serialised here (a PNM file's
// decoding is a copy of its samples: a few ms even for a large file).
#include <netpbm/pnm.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "io/vision/internal/image_codecs.h"

namespace handeye {
namespace image_codecs {
namespace {

std::mutex netpbm_mutex;
char netpbm_message[256];  // guarded by netpbm_mutex

void NetpbmError(const char* message) {
  std::snprintf(netpbm_message, sizeof(netpbm_message), "%s", message);
}
void NetpbmMessage(const char*) {}

struct PnmHeader {
  int cols = 0, rows = 0, format = 0;
  xelval maxval = 0;
};

// libnetpbm's calls, each behind its own setjmp, holding only trivially
// destructible locals across a jump.
bool ReadHeader(FILE* file, PnmHeader* header) {
  jmp_buf jump;
  if (setjmp(jump) != 0) {
    pm_setjmpbuf(nullptr);
    return false;
  }
  pm_setjmpbuf(&jump);
  pnm_readpnminit(
      file, &header->cols, &header->rows, &header->maxval, &header->format);
  pm_setjmpbuf(nullptr);
  return true;
}

bool ReadRow(FILE* file, xel* row, const PnmHeader& header) {
  jmp_buf jump;
  if (setjmp(jump) != 0) {
    pm_setjmpbuf(nullptr);
    return false;
  }
  pm_setjmpbuf(&jump);
  pnm_readpnmrow(file, row, header.cols, header.maxval, header.format);
  pm_setjmpbuf(nullptr);
  return true;
}

// The fewest bytes of pixel data the header's size needs: the samples of
// a binary file, a character a pixel for plain PBM, a digit and a
// separator a sample for plain PGM / PPM. Checked against the file before
// any row is allocated.
std::uint64_t LeastDataBytes(const PnmHeader& h) {
  const std::uint64_t pixels = std::uint64_t(h.cols) * std::uint64_t(h.rows);
  const std::uint64_t bytes = h.maxval > 255 ? 2 : 1;
  switch (h.format) {
    case RPBM_FORMAT:
      return std::uint64_t(h.rows) * ((h.cols + 7u) / 8u);
    case RPGM_FORMAT:
      return pixels * bytes;
    case RPPM_FORMAT:
      return pixels * bytes * 3;
    case PBM_FORMAT:
      return pixels;
    case PGM_FORMAT:
      return pixels * 2 - 1;
    default:
      return pixels * 6 - 1;  // PPM_FORMAT
  }
}

struct PnmFile {
  FILE* file = nullptr;
  xel* row = nullptr;
  ~PnmFile() {
    if (row != nullptr) pnm_freerow(row);
    if (file != nullptr) std::fclose(file);
  }
};

bool DecodeLocked(const std::string& bytes,
                  bool gray,
                  cv::Mat* image,
                  std::string* error) {
  static bool initialised = false;
  if (!initialised) {
    pm_init("handeye", 0);
    initialised = true;
  }
  pm_setusererrormsgfn(NetpbmError);
  pm_setusermessagefn(NetpbmMessage);
  netpbm_message[0] = '\0';
  auto fail = [&](const char* fallback) {
    *error = std::string("PNM: ") +
             (netpbm_message[0] != '\0' ? netpbm_message : fallback);
    return false;
  };
  PnmFile pnm;
  pnm.file = fmemopen(const_cast<char*>(bytes.data()), bytes.size(), "rb");
  if (pnm.file == nullptr) return fail("cannot open the bytes as a stream");
  PnmHeader header;
  if (!ReadHeader(pnm.file, &header)) return fail("cannot read the header");
  if (header.cols <= 0 || header.rows <= 0 || header.maxval == 0) {
    return fail("no image size in the header");
  }
  if (TooLarge(static_cast<std::uint64_t>(header.cols),
               static_cast<std::uint64_t>(header.rows),
               error)) {
    *error = "PNM: " + *error;
    return false;
  }
  const long at = std::ftell(pnm.file);
  const std::uint64_t left =
      at >= 0 ? bytes.size() - static_cast<size_t>(at) : 0;
  const std::uint64_t need = LeastDataBytes(header);
  if (left < need) {
    *error = "PNM: file truncated (" + std::to_string(left) +
             " bytes of pixel data, the header declares " +
             std::to_string(need) +
             (header.format == PGM_FORMAT || header.format == PPM_FORMAT
                  ? " or more)"
                  : ")");
    return false;
  }
  pnm.row = pnm_allocrow(static_cast<unsigned>(header.cols));
  const bool colour = PNM_FORMAT_TYPE(header.format) == PPM_TYPE;
  const std::uint32_t maxval = header.maxval;
  auto to8 = [maxval](xelval v) {
    return static_cast<unsigned char>(
        (std::min<std::uint32_t>(v, maxval) * 255u + maxval / 2) / maxval);
  };
  cv::Mat out(header.rows, header.cols, gray ? CV_8UC1 : CV_8UC3);
  cv::Mat rgb(1, colour && gray ? header.cols : 0, CV_8UC3);
  for (int y = 0; y < header.rows; ++y) {
    if (!ReadRow(pnm.file, pnm.row, header)) return fail("cannot read a row");
    unsigned char* to = out.ptr<unsigned char>(y);
    const xel* in = pnm.row;
    if (!colour) {
      for (int x = 0; x < header.cols; ++x) {
        const unsigned char v = to8(PNM_GET1(in[x]));
        if (gray) {
          to[x] = v;
        } else {
          to[3 * x] = to[3 * x + 1] = to[3 * x + 2] = v;
        }
      }
      continue;
    }
    unsigned char* dst = gray ? rgb.ptr<unsigned char>(0) : to;
    for (int x = 0; x < header.cols; ++x, dst += 3) {
      const unsigned char r = to8(PPM_GETR(in[x])), g = to8(PPM_GETG(in[x])),
                          b = to8(PPM_GETB(in[x]));
      dst[0] = gray ? r : b;
      dst[1] = g;
      dst[2] = gray ? b : r;
    }
    if (gray) {
      LumaRow(rgb.ptr<unsigned char>(0),
              to,
              static_cast<std::uint32_t>(header.cols));
    }
  }
  *image = out;
  return true;
}

}  // namespace

bool DecodePnm(const std::string& bytes,
               bool gray,
               cv::Mat* image,
               std::string* error) {
  std::lock_guard<std::mutex> lock(netpbm_mutex);
  return DecodeLocked(bytes, gray, image, error);
}

}  // namespace image_codecs
}  // namespace handeye
