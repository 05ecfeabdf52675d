// YamlReader's plausibility checks (yaml_reader.h), against the bounds of
// core/limits.h: a principal point near its image, a translation of a
// cell's size, strings that are UTF-8.
#include <cmath>
#include <cstdio>
#include <string>

#include "core/limits.h"
#include "io/formats/internal/yaml_reader.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {
namespace internal {
namespace {

// The offset of the first byte that breaks UTF-8 (RFC 3629: no overlong
// forms, no surrogates, at most U+10FFFF), or -1 when `text` is UTF-8.
long InvalidUtf8At(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return static_cast<long>(i);
    }
    if (i + len > n) return static_cast<long>(i);
    for (size_t k = 1; k < len; ++k) {
      const unsigned char b = s[i + k];
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) {
        return static_cast<long>(i);
      }
    }
    i += len;
  }
  return -1;
}

}  // namespace

void YamlReader::CheckPrincipalPoint(const YAML::Node& node,
                                     const std::string& key,
                                     const CameraModel& camera) const {
  const double du = std::abs(camera.cx - 0.5 * (camera.width - 1));
  const double dv = std::abs(camera.cy - 0.5 * (camera.height - 1));
  if (du <= kMaxPrincipalPointOffset * camera.width &&
      dv <= kMaxPrincipalPointOffset * camera.height) {
    return;
  }
  Fail(node, key,
       "the principal point (cx, cy) = (" + FormatNumber(camera.cx) + ", " +
           FormatNumber(camera.cy) + ") is implausible for a " +
           std::to_string(camera.width) + "x" +
           std::to_string(camera.height) +
           " image (more than one image size from its centre; pixels, "
           "origin at the top-left pixel's centre)");
}

const Rigid3d& YamlReader::CheckTranslation(const YAML::Node& node,
                                            const std::string& key,
                                            const Rigid3d& pose) const {
  const double length = pose.translation.cwiseAbs().maxCoeff();
  if (length <= kMaxTranslationM) return pose;
  Fail(node, key,
       "implausible translation: a component of " + FormatNumber(length) +
           " m (a pose's translation is at most " +
           FormatNumber(kMaxTranslationM) + " m; check the units)");
  return pose;
}

void YamlReader::CheckUtf8(const YAML::Node& node, const std::string& key,
                           const std::string& text) const {
  const long at = InvalidUtf8At(text);
  if (at < 0) return;
  char byte[8];
  std::snprintf(byte, sizeof(byte), "0x%02X",
                static_cast<unsigned char>(text[static_cast<size_t>(at)]));
  Fail(node, key,
       std::string("not valid UTF-8 (byte ") + byte + " at offset " +
           std::to_string(at) + "); give the text as UTF-8");
}

}  // namespace internal
}  // namespace handeye
