// libFuzzer target for the URDF robot reader (io/formats/urdf_chain.h, with
// its fault finder io/formats/internal/urdf_diagnose.cc): any bytes, written
// as a URDF file, must give either the chain from `base` to `tool0` or one
// error line, never a crash, a hang or a sanitizer report.
//   TARGETS=urdf bash scripts/fuzz.sh 600
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/formats/urdf_chain.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() /
       ("handeye-urdf-fuzz-" + std::to_string(::getpid()) + ".urdf"))
          .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data),
              static_cast<std::streamsize>(size));
  }
  handeye::RobotModel model;
  std::string error;
  const bool ok =
      handeye::LoadUrdfChain(path, "base", "tool0", &model, &error);
  if (!ok && error.empty()) __builtin_trap();  // a refusal must say why
  if (ok && model.NumJoints() < 1) __builtin_trap();
  return 0;
}
