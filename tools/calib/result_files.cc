#include "tools/calib/result_files.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "io/formats/atomic_file.h"
#include "io/report/report_html.h"

namespace handeye {
namespace internal {
namespace {

namespace fs = std::filesystem;

// A name in the same directory that no other process uses.
std::string Hidden(const fs::path& path, const char* what) {
  return (path.parent_path() / ("." + path.filename().string() + "." + what +
                                "." + std::to_string(::getpid())))
      .string();
}

void Remove(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

std::string SystemError(const std::string& path, const char* what) {
  return path + ": cannot " + what + ": " + std::strerror(errno);
}

// WriteFileAtomically's error about `tmp` as one about `path`.
void NameFinal(const std::string& tmp, const std::string& path,
               std::string* error) {
  if (error->compare(0, tmp.size(), tmp) == 0) {
    *error = path + error->substr(tmp.size());
  }
}

// Moves `from` over `to`, keeping a hard link of an existing `to` at
// *backup (empty when there was none).
bool Replace(const std::string& from, const std::string& to, bool fail,
             std::string* backup, std::string* error) {
  backup->clear();
  std::error_code ec;
  if (fs::exists(to, ec)) {
    *backup = Hidden(to, "old");
    Remove(*backup);
    if (::link(to.c_str(), backup->c_str()) != 0) {
      *error = SystemError(to, "keep the existing file");
      backup->clear();
      return false;
    }
  }
  if (fail) errno = EIO;
  if (fail || std::rename(from.c_str(), to.c_str()) != 0) {
    *error = SystemError(to, "rename into place");
    if (!backup->empty()) Remove(*backup);
    backup->clear();
    return false;
  }
  return true;
}

// Puts back what Replace() replaced.
void Undo(const std::string& to, const std::string& backup) {
  if (backup.empty()) {
    Remove(to);
  } else {
    std::rename(backup.c_str(), to.c_str());
  }
}

}  // namespace

bool WriteResultFilesWithFault(const CalibrationResult& result,
                               const std::string& dir, ResultFilesFault fault,
                               std::string* result_path,
                               std::string* html_path, std::string* error) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    *error = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  const std::string yaml = (fs::path(dir) / "result.yaml").string();
  const std::string html = (fs::path(dir) / "report.html").string();
  if (result_path != nullptr) *result_path = yaml;
  if (html_path != nullptr) *html_path = html;
  const std::string yaml_tmp = Hidden(yaml, "new");
  const std::string html_tmp = Hidden(html, "new");
  if (fault == ResultFilesFault::kWriteResult) {
    *error = yaml + ": cannot write (injected fault)";
    return false;
  }
  if (!WriteFileAtomically(yaml_tmp, ResultToYaml(result), error)) {
    NameFinal(yaml_tmp, yaml, error);
    return false;
  }
  if (fault == ResultFilesFault::kWriteReport ||
      !WriteFileAtomically(html_tmp, RenderReportHtml(result), error)) {
    if (fault == ResultFilesFault::kWriteReport) {
      *error = html + ": cannot write (injected fault)";
    }
    NameFinal(html_tmp, html, error);
    Remove(yaml_tmp);
    Remove(html_tmp);
    return false;
  }
  std::string yaml_backup, html_backup;
  if (!Replace(yaml_tmp, yaml, fault == ResultFilesFault::kRenameResult,
               &yaml_backup, error)) {
    Remove(yaml_tmp);
    Remove(html_tmp);
    return false;
  }
  if (!Replace(html_tmp, html, fault == ResultFilesFault::kRenameReport,
               &html_backup, error)) {
    Undo(yaml, yaml_backup);
    Remove(html_tmp);
    return false;
  }
  if (!yaml_backup.empty()) Remove(yaml_backup);
  if (!html_backup.empty()) Remove(html_backup);
  return true;
}

}  // namespace internal

bool WriteResultFiles(const CalibrationResult& result, const std::string& dir,
                      std::string* result_path, std::string* html_path,
                      std::string* error) {
  return internal::WriteResultFilesWithFault(
      result, dir, internal::ResultFilesFault::kNone, result_path, html_path,
      error);
}

}  // namespace handeye
