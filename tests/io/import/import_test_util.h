// Fixture helpers of the importer tests (tests/io/import/*_test.cc): a
// per-test temporary folder, files, tiny valid PNGs and the pose encodings of
// the public layouts, written here from known poses.
#ifndef HANDEYE_TESTS_IO_IMPORT_IMPORT_TEST_UTIL_H_
#define HANDEYE_TESTS_IO_IMPORT_IMPORT_TEST_UTIL_H_

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/rigid3.h"
#include "core/rotation.h"
#include "tests/test_util.h"

namespace handeye {
namespace import_test {

namespace fs = std::filesystem;
using testing::RandomRigid;

class TempDir {
 public:
  TempDir() {
    const ::testing::TestInfo* info =
        ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::path(::testing::TempDir()) /
            (std::string("handeye_importers_") + std::to_string(getpid()) +
             "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string Sub(const std::string& relative) const {
    return (path_ / relative).string();
  }
  std::string Path() const { return path_.string(); }

 private:
  fs::path path_;
};

inline void WriteFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

inline uint32_t Crc32(const std::string& bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : bytes) {
    crc ^= c;
    for (int k = 0; k < 8; ++k)
      crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

inline std::string BigEndian(uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = char((v >> (24 - 8 * i)) & 0xFF);
  return s;
}

// A valid width x height 8-bit grey PNG (zlib "stored" block, no compressor
// needed).
inline void WritePng(const std::string& path, int width, int height) {
  std::string raw;
  for (int r = 0; r < height; ++r) {
    raw += '\0';  // filter: none
    for (int c = 0; c < width; ++c) raw += char((r * 16 + c * 8) & 0xFF);
  }
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  std::string zlib = "\x78\x01";
  zlib += '\x01';  // final stored block
  const uint16_t len = uint16_t(raw.size());
  zlib += char(len & 0xFF);
  zlib += char(len >> 8);
  zlib += char(~len & 0xFF);
  zlib += char((~len >> 8) & 0xFF);
  zlib += raw;
  zlib += BigEndian((b << 16) | a);
  auto chunk = [](const std::string& type, const std::string& data) {
    return BigEndian(uint32_t(data.size())) + type + data +
           BigEndian(Crc32(type + data));
  };
  std::string ihdr = BigEndian(uint32_t(width)) + BigEndian(uint32_t(height));
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) +
                          chunk("IHDR", ihdr) + chunk("IDAT", zlib) +
                          chunk("IEND", "");
  WriteFile(path, png);
}

inline std::string Number(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// vpPoseVector::saveYAML's layout.
inline std::string VispPoseYaml(const Rigid3d& pose) {
  const Eigen::Vector3d tu = LogSO3(pose.RotationMatrix());
  std::ostringstream s;
  s << "rows: 6\ncols: 1\ndata:\n";
  for (int i = 0; i < 3; ++i)
    s << "  - [" << Number(pose.translation[i]) << "]\n";
  for (int i = 0; i < 3; ++i) s << "  - [" << Number(tu[i]) << "]\n";
  return s.str();
}

inline std::string RctPoseYaml(const Rigid3d& pose, double scale = 1.0) {
  const Eigen::Quaterniond& q = pose.rotation;
  std::ostringstream s;
  s << "x: " << Number(pose.translation.x()) << "\n"
    << "y: " << Number(pose.translation.y()) << "\n"
    << "z: " << Number(pose.translation.z()) << "\n"
    << "qx: " << Number(scale * q.x()) << "\n"
    << "qy: " << Number(scale * q.y()) << "\n"
    << "qz: " << Number(scale * q.z()) << "\n"
    << "qw: " << Number(scale * q.w()) << "\n";
  return s.str();
}

inline bool AnyNoteHas(const std::vector<std::string>& notes,
                const std::string& text) {
  for (const std::string& n : notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  return false;
}

inline std::vector<Rigid3d> RandomPoses(int n) {
  std::vector<Rigid3d> poses;
  for (int i = 0; i < n; ++i) poses.push_back(RandomRigid(0.5));
  return poses;
}

inline constexpr double kTight = 1e-12;

// One `id,x,y,z,qx,qy,qz,qw` row of base_from_flange.
inline std::string CsvRow(const std::string& id, const Rigid3d& p) {
  const Eigen::Quaterniond& q = p.rotation;
  return id + "," + Number(p.translation.x()) + "," +
         Number(p.translation.y()) + "," + Number(p.translation.z()) + "," +
         Number(q.x()) + "," + Number(q.y()) + "," + Number(q.z()) + "," +
         Number(q.w()) + "\n";
}

}  // namespace import_test
}  // namespace handeye

#endif  // HANDEYE_TESTS_IO_IMPORT_IMPORT_TEST_UTIL_H_
