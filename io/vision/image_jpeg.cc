// JPEG reading on libjpeg-turbo (io/vision/image_file.h).
#include <csetjmp>
#include <cstdio>
#include <cstring>

// jpeglib.h needs <cstdio> (above) first.
#include <jerror.h>
#include <jpeglib.h>

#include "io/vision/internal/image_codecs.h"

// libjpeg reports errors through error_exit, here a longjmp. Every function
// below that calls setjmp holds only trivially destructible locals, and the
// callbacks libjpeg calls hold no C++ object across a jump. The image is
// allocated by the caller, between the jumping phases.

namespace handeye {
namespace image_codecs {
namespace {

// ---- JPEG reading --------------------------------------------------------

// The most memory libjpeg may take for its own buffers (512 MiB: a
// progressive colour file of up to ~170 M pixels at 4:2:0).
constexpr long kMaxJpegMemory = 1L << 29;

struct JpegErrors {
  jpeg_error_mgr manager;  // first: libjpeg sees a jpeg_error_mgr*
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void JpegErrorExit(j_common_ptr cinfo) {
  auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, errors->message);
  std::longjmp(errors->jump, 1);
}

// Warnings are ignored, as cv::imread does, except the end of the data
// before the image's end, of the file or of a scan (a marker where data
// should be): libjpeg would fill the rest with grey.
void JpegMessage(j_common_ptr cinfo, int level) {
  if (level < 0 && (cinfo->err->msg_code == JWRN_JPEG_EOF ||
                    cinfo->err->msg_code == JWRN_HIT_MARKER)) {
    JpegErrorExit(cinfo);
  }
}

bool JpegHeader(jpeg_decompress_struct* cinfo, JpegErrors* errors,
                const std::string* bytes, bool* cmyk) {
  if (setjmp(errors->jump)) return false;
  jpeg_mem_src(cinfo, reinterpret_cast<const unsigned char*>(bytes->data()),
               static_cast<unsigned long>(bytes->size()));
  jpeg_save_markers(cinfo, JPEG_APP0 + 1, 0xFFFF);  // EXIF
  jpeg_read_header(cinfo, TRUE);
  if (cinfo->jpeg_color_space == JCS_CMYK ||
      cinfo->jpeg_color_space == JCS_YCCK) {
    *cmyk = true;
    return false;
  }
  return true;
}

// After the size check: a progressive file's start reads it whole into
// coefficient buffers of the image's size.
bool JpegStart(jpeg_decompress_struct* cinfo, JpegErrors* errors, bool gray) {
  if (setjmp(errors->jump)) return false;
  cinfo->out_color_space = gray ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(cinfo);
  return true;
}

bool JpegFinish(jpeg_decompress_struct* cinfo, JpegErrors* errors,
                unsigned char* data, size_t step) {
  if (setjmp(errors->jump)) return false;
  while (cinfo->output_scanline < cinfo->output_height) {
    JSAMPROW row = data + cinfo->output_scanline * step;
    jpeg_read_scanlines(cinfo, &row, 1);
  }
  jpeg_finish_decompress(cinfo);
  return true;
}

}  // namespace

bool DecodeJpeg(const std::string& bytes, bool gray, cv::Mat* image,
                std::string* error) {
  jpeg_decompress_struct cinfo;
  JpegErrors errors;
  std::memset(&cinfo, 0, sizeof(cinfo));
  errors.message[0] = '\0';
  cinfo.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = JpegErrorExit;
  errors.manager.emit_message = JpegMessage;
  jpeg_create_decompress(&cinfo);
  struct Release {
    jpeg_decompress_struct* cinfo;
    ~Release() { jpeg_destroy_decompress(cinfo); }
  } release{&cinfo};
  // libjpeg's own buffers (a progressive file's coefficients: 2 bytes per
  // pixel and component) are bounded too: beyond, libjpeg refuses the file
  // (JERR_NO_BACKING_STORE).
  cinfo.mem->max_memory_to_use = kMaxJpegMemory;
  bool cmyk = false;
  if (!JpegHeader(&cinfo, &errors, &bytes, &cmyk)) {
    *error = cmyk ? std::string("JPEG: a CMYK image, not read")
                  : std::string("JPEG: ") + errors.message;
    return false;
  }
  if (TooLarge(cinfo.image_width, cinfo.image_height, error)) {
    *error = "JPEG: " + *error;
    return false;
  }
  if (!JpegStart(&cinfo, &errors, gray)) {
    *error = errors.manager.msg_code == JERR_NO_BACKING_STORE
                 ? "JPEG: decoding this " + std::to_string(cinfo.image_width) +
                       " x " + std::to_string(cinfo.image_height) +
                       " progressive image needs more than the " +
                       std::to_string(kMaxJpegMemory >> 20) + " MiB allowed"
                 : std::string("JPEG: ") + errors.message;
    return false;
  }
  const int want = gray ? 1 : 3;
  if (cinfo.output_components != want) {
    *error = "JPEG: " + std::to_string(cinfo.output_components) +
             " output components";
    return false;
  }
  // The saved markers live until jpeg_finish_decompress.
  int orientation = 1;
  for (jpeg_saved_marker_ptr m = cinfo.marker_list; m != nullptr; m = m->next) {
    if (m->marker == JPEG_APP0 + 1 && m->data_length > 6 &&
        std::memcmp(m->data, "Exif\0\0", 6) == 0) {
      orientation = ExifOrientation(m->data + 6, m->data_length - 6);
      break;
    }
  }
  cv::Mat out(static_cast<int>(cinfo.output_height),
              static_cast<int>(cinfo.output_width), gray ? CV_8UC1 : CV_8UC3);
  if (!JpegFinish(&cinfo, &errors, out.data, out.step[0])) {
    *error = std::string("JPEG: ") + errors.message;
    return false;
  }
  ApplyExifOrientation(orientation, &out);
  *image = out;
  return true;
}

}  // namespace image_codecs
}  // namespace handeye
