// Helpers for the importer fuzzers: the importers read a folder (or a file
// path), so one fuzz input is split into the files of a small folder.
//
// An input is a list of parts separated by kPartSeparator lines; part k is
// written to names[k] inside a scratch folder made once per process (and
// emptied before every input). Parts beyond the names are ignored; missing
// or empty parts leave their file absent. The seeds in tests/fuzz/seeds/<target>/ use
// the same layout, and tests/io/formats/fuzz_seeds_test.cc replays them.
#ifndef HANDEYE_TESTS_FUZZ_FUZZ_FILES_H_
#define HANDEYE_TESTS_FUZZ_FUZZ_FILES_H_

#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace handeye {
namespace fuzz {

inline constexpr char kPartSeparator[] = "\n--8<--\n";

// Splits `text` at every kPartSeparator.
inline std::vector<std::string> SplitParts(const std::string& text) {
  std::vector<std::string> parts;
  const std::string separator = kPartSeparator;
  size_t begin = 0;
  while (true) {
    const size_t at = text.find(separator, begin);
    if (at == std::string::npos) {
      parts.push_back(text.substr(begin));
      return parts;
    }
    parts.push_back(text.substr(begin, at - begin));
    begin = at + separator.size();
  }
}

// A scratch folder for this process, emptied by Reset().
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "handeye-fuzz-XXXXXX")
            .string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // Empties the folder, writes part k of `text` to names[k] when it is not
  // empty (sub-folders created) and creates each of `empty_files` with no content (images that
  // an importer only checks for existence).
  void Reset(const std::string& text,
             const std::vector<std::string>& names,
             const std::vector<std::string>& empty_files) {
    std::error_code ignored;
    for (const auto& entry :
         std::filesystem::directory_iterator(path_, ignored)) {
      std::filesystem::remove_all(entry.path(), ignored);
    }
    const std::vector<std::string> parts = SplitParts(text);
    for (size_t k = 0; k < parts.size() && k < names.size(); ++k) {
      if (!parts[k].empty()) Write(names[k], parts[k]);
    }
    for (const std::string& name : empty_files) Write(name, "");
  }

 private:
  void Write(const std::string& name, const std::string& content) {
    const std::filesystem::path file = path_ / name;
    std::error_code ignored;
    std::filesystem::create_directories(file.parent_path(), ignored);
    std::ofstream out(file, std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  }

  std::filesystem::path path_;
};

}  // namespace fuzz
}  // namespace handeye

#endif  // HANDEYE_TESTS_FUZZ_FUZZ_FILES_H_
