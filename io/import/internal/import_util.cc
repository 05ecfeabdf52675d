#include "io/import/internal/import_util.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/limits.h"
#include "io/formats/input_file.h"

namespace handeye {
namespace internal {

namespace fs = std::filesystem;

// ---- Files ----------------------------------------------------------------

bool ReadTextFile(const std::string& path,
                  std::string* text,
                  std::string* error) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    *error = path + ": is a folder, expected a file";
    return false;
  }
  // A regular file within the input size bound (a FIFO or device is
  // refused without blocking on it).
  return ReadInputFile(path, kMaxInputFileBytes, text, error);
}

bool IsRegularFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

bool IsDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

std::string AbsolutePath(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec);
  if (ec) p = fs::path(path);
  return p.lexically_normal().string();
}

std::string JoinPath(const std::string& dir, const std::string& name) {
  const fs::path n(name);
  if (n.is_absolute()) return n.lexically_normal().string();
  return (fs::path(dir) / n).lexically_normal().string();
}

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i]));
    const bool db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie])))
        ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je])))
        ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j || (a.size() - i == b.size() - j && a < b);
}

std::string ParentPath(const std::string& path) {
  fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::vector<std::string> ListFiles(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_regular_file(type_ec)) {
      names.push_back(it->path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string Extension(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  return ToLower(ext);
}

std::string Stem(const std::string& name) {
  return fs::path(name).stem().string();
}

bool IsImageExtension(const std::string& extension) {
  static const char* const kImageExtensions[] = {
      "png", "jpg", "jpeg", "bmp", "tif", "tiff", "pgm", "ppm", "pnm",
      "webp"};
  const std::string ext = ToLower(extension);
  for (const char* e : kImageExtensions) {
    if (ext == e) return true;
  }
  return false;
}

namespace {

uint32_t BigEndian32(const unsigned char* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) |
         (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}
uint32_t BigEndian16(const unsigned char* p) {
  return (uint32_t(p[0]) << 8) | uint32_t(p[1]);
}
int32_t LittleEndian32(const unsigned char* p) {
  return int32_t(uint32_t(p[0]) | (uint32_t(p[1]) << 8) |
                 (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24));
}

// JPEG: walk the marker segments up to the first start-of-frame.
bool JpegSize(std::istream& in, int* width, int* height) {
  in.seekg(2);
  unsigned char marker[4];
  while (in.read(reinterpret_cast<char*>(marker), 2)) {
    if (marker[0] != 0xFF) return false;
    while (marker[1] == 0xFF) {  // fill bytes
      if (!in.read(reinterpret_cast<char*>(marker + 1), 1)) return false;
    }
    const unsigned char m = marker[1];
    if (m == 0xD8 || (m >= 0xD0 && m <= 0xD7) || m == 0x01) continue;
    if (!in.read(reinterpret_cast<char*>(marker + 2), 2)) return false;
    const uint32_t length = BigEndian16(marker + 2);
    if (length < 2) return false;
    const bool sof =
        m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
    if (sof) {
      unsigned char sof_data[5];
      if (!in.read(reinterpret_cast<char*>(sof_data), 5)) return false;
      *height = int(BigEndian16(sof_data + 1));
      *width = int(BigEndian16(sof_data + 3));
      return *width > 0 && *height > 0;
    }
    in.seekg(length - 2, std::ios::cur);
  }
  return false;
}

// Binary or ASCII PNM: "P5 <ws> width <ws> height", '#' comments allowed.
bool PnmSize(std::istream& in, int* width, int* height) {
  in.seekg(2);
  int values[2];
  for (int& v : values) {
    int c = in.get();
    while (c != EOF && (std::isspace(c) || c == '#')) {
      if (c == '#') {
        while (c != EOF && c != '\n') c = in.get();
      }
      c = in.get();
    }
    if (c == EOF || !std::isdigit(c)) return false;
    long long n = 0;
    while (c != EOF && std::isdigit(c)) {
      n = n * 10 + (c - '0');
      if (n > (1 << 30)) return false;
      c = in.get();
    }
    v = int(n);
  }
  *width = values[0];
  *height = values[1];
  return *width > 0 && *height > 0;
}

}  // namespace

namespace {

// TIFF: the first IFD's ImageWidth (256) and ImageLength (257), SHORT or
// LONG, in the file's byte order ("II" little, "MM" big endian).
bool TiffSize(std::ifstream& in, bool little, int* width, int* height) {
  auto get = [&](const unsigned char* b, int n) {
    uint32_t v = 0;
    for (int k = 0; k < n; ++k) {
      v |= uint32_t(b[little ? k : n - 1 - k]) << (8 * k);
    }
    return v;
  };
  unsigned char b[12];
  in.seekg(4);
  if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
  in.seekg(get(b, 4));
  if (!in.read(reinterpret_cast<char*>(b), 2)) return false;
  const uint32_t entries = get(b, 2);
  *width = *height = 0;
  for (uint32_t e = 0; e < entries && e < 4096; ++e) {
    if (!in.read(reinterpret_cast<char*>(b), 12)) return false;
    const uint32_t tag = get(b, 2), type = get(b + 2, 2);
    if ((tag != 256 && tag != 257) || (type != 3 && type != 4)) continue;
    const int v = int(type == 3 ? get(b + 8, 2) : get(b + 8, 4));
    (tag == 256 ? *width : *height) = v;
  }
  return *width > 0 && *height > 0;
}

// WebP: the size in the VP8 (lossy), VP8L (lossless) or VP8X (extended)
// chunk that follows "RIFF....WEBP".
bool WebpSize(const unsigned char* h, std::streamsize got, int* width,
              int* height) {
  if (got < 30) return false;
  if (std::memcmp(h + 12, "VP8 ", 4) == 0 && h[23] == 0x9D && h[24] == 0x01 &&
      h[25] == 0x2A) {
    *width = (h[26] | (h[27] << 8)) & 0x3FFF;
    *height = (h[28] | (h[29] << 8)) & 0x3FFF;
  } else if (std::memcmp(h + 12, "VP8L", 4) == 0 && h[20] == 0x2F) {
    const uint32_t bits = LittleEndian32(h + 21);
    *width = int(bits & 0x3FFF) + 1;
    *height = int((bits >> 14) & 0x3FFF) + 1;
  } else if (std::memcmp(h + 12, "VP8X", 4) == 0) {
    *width = (h[24] | (h[25] << 8) | (h[26] << 16)) + 1;
    *height = (h[27] | (h[28] << 8) | (h[29] << 16)) + 1;
  } else {
    return false;
  }
  return *width > 0 && *height > 0;
}

}  // namespace

bool ReadImageSize(const std::string& path, int* width, int* height) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  unsigned char header[30] = {0};
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  const std::streamsize got = in.gcount();
  in.clear();
  static const unsigned char kPng[8] = {
      0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (got >= 24 && std::memcmp(header, kPng, 8) == 0 &&
      std::memcmp(header + 12, "IHDR", 4) == 0) {
    *width = int(BigEndian32(header + 16));
    *height = int(BigEndian32(header + 20));
    return *width > 0 && *height > 0;
  }
  if (got >= 4 && header[0] == 0xFF && header[1] == 0xD8) {
    return JpegSize(in, width, height);
  }
  if (got >= 26 && header[0] == 'B' && header[1] == 'M') {
    *width = LittleEndian32(header + 18);
    *height = std::abs(LittleEndian32(header + 22));  // negative: top-down
    return *width > 0 && *height > 0;
  }
  if (got >= 3 && header[0] == 'P' && header[1] >= '1' && header[1] <= '6') {
    return PnmSize(in, width, height);
  }
  if (got >= 8 && ((header[0] == 'I' && header[1] == 'I' && header[2] == 42 &&
                    header[3] == 0) ||
                   (header[0] == 'M' && header[1] == 'M' && header[2] == 0 &&
                    header[3] == 42))) {
    return TiffSize(in, header[0] == 'I', width, height);
  }
  if (got >= 16 && std::memcmp(header, "RIFF", 4) == 0 &&
      std::memcmp(header + 8, "WEBP", 4) == 0) {
    return WebpSize(header, got, width, height);
  }
  return false;
}

// ---- Text -----------------------------------------------------------------

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (char c : text) {
    if (c == '\n') {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  if (!line.empty()) {
    if (line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::string Trim(const std::string& text) {
  size_t begin = 0, end = text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(text[begin])))
    ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(text[end - 1])))
    --end;
  return text.substr(begin, end - begin);
}

std::string ToLower(std::string text) {
  for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::vector<std::string> Split(const std::string& text,
                               const std::string& delimiters,
                               bool skip_empty) {
  std::vector<std::string> fields;
  std::string field;
  for (char c : text) {
    if (delimiters.find(c) != std::string::npos) {
      if (!skip_empty || !field.empty()) fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  if (!skip_empty || !field.empty()) fields.push_back(field);
  return fields;
}

bool ParseDouble(const std::string& token, double* value) {
  const std::string t = Trim(token);
  if (t.empty()) return false;
  // strtod accepts hex floats, "inf" and "nan"; only decimal numbers pass.
  for (char c : t) {
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' ||
          c == '.' || c == 'e' || c == 'E')) {
      return false;
    }
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) {
    return false;
  }
  *value = v;
  return true;
}

bool ParseInt(const std::string& token, int* value) {
  const std::string t = Trim(token);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (end != t.c_str() + t.size() || errno == ERANGE || v < -(1L << 30) ||
      v > (1L << 30)) {
    return false;
  }
  *value = int(v);
  return true;
}

std::string Where(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

std::string WithoutLocation(const std::string& message,
                            const std::string& file) {
  if (message.compare(0, file.size(), file) != 0) return message;
  size_t k = file.size();
  if (k < message.size() && message[k] == ':') {
    ++k;
    size_t digits = k;
    while (digits < message.size() && std::isdigit(
                                          (unsigned char)message[digits])) {
      ++digits;
    }
    if (digits > k && digits < message.size() && message[digits] == ':') {
      k = digits + 1;
    }
    while (k < message.size() && message[k] == ' ') ++k;
  }
  return message.substr(k);
}

Setup SetupOrEyeInHand(const ImportOptions& options,
                       const std::string& why_assumed,
                       std::vector<std::string>* notes) {
  const Setup setup = options.setup.value_or(Setup::kEyeInHand);
  notes->push_back(std::string("setup: ") + SetupName(setup) +
                   (options.setup ? std::string(" (given)")
                                  : " (" + why_assumed + ")"));
  return setup;
}

bool NumberSamplesIfIdsRepeat(Dataset* dataset) {
  std::vector<std::string> ids;
  for (const Sample& s : dataset->samples) ids.push_back(s.id);
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) == ids.end()) return false;
  for (size_t i = 0; i < dataset->samples.size(); ++i) {
    dataset->samples[i].id = std::to_string(i);
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
