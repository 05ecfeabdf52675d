// The body shared by the importer fuzzers: the input becomes the files of a
// scratch folder (tests/fuzz/fuzz_files.h), the importer of `kind` reads the
// folder (or `in_name` inside it), and a refusal must say why.
#ifndef HANDEYE_TESTS_FUZZ_IMPORTER_FUZZER_H_
#define HANDEYE_TESTS_FUZZ_IMPORTER_FUZZER_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/import/importers.h"
#include "tests/fuzz/fuzz_files.h"

namespace handeye {
namespace fuzz {

inline int FuzzImporter(const std::string& kind,
                        const std::vector<std::string>& names,
                        const std::vector<std::string>& empty_files,
                        const std::string& in_name,
                        const uint8_t* data,
                        size_t size) {
  static ScratchDir* dir = new ScratchDir();  // one per process
  dir->Reset(std::string(reinterpret_cast<const char*>(data), size), names,
             empty_files);
  const std::string in_path =
      in_name.empty() ? dir->path().string() : (dir->path() / in_name).string();
  Dataset dataset;
  std::vector<std::string> notes;
  std::string error;
  const bool ok = ImportDataset(kind, in_path, &dataset, &notes, &error);
  if (!ok && error.empty()) __builtin_trap();  // a refusal must say why
  return 0;
}

}  // namespace fuzz
}  // namespace handeye

#endif  // HANDEYE_TESTS_FUZZ_IMPORTER_FUZZER_H_
