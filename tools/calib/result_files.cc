// The pair's guarantee (result_files.h): both contents are complete in
// hidden temporary files before either name changes; a journal written
// atomically then commits the pair; the two renames follow with SIGINT,
// SIGTERM and SIGHUP held back, so that such a signal ends the process
// before the journal (old pair, temporaries removed by the handler of
// io/formats/temp_files.h) or after the second rename (new pair). A harder
// stop (SIGKILL, power loss) between the journal and the second rename
// leaves the journal, which the next write into the directory (or
// RecoverResultFiles) rolls forward: the new pair.
#include "tools/calib/result_files.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "io/formats/atomic_file.h"
#include "io/formats/temp_files.h"
#include "io/report/report_html.h"

namespace handeye {
namespace internal {
namespace {

namespace fs = std::filesystem;

constexpr char kJournal[] = ".result-pair.journal";
constexpr const char* kNames[] = {"result.yaml", "report.html"};

void (*g_step_hook)(ResultFilesStep) = nullptr;

void Step(ResultFilesStep step) {
  if (g_step_hook != nullptr) g_step_hook(step);
}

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

void SyncDirectory(const std::string& dir) {
  FILE* f = std::fopen(dir.c_str(), "r");
  if (f == nullptr) return;
  (void)::fsync(::fileno(f));
  std::fclose(f);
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

bool ProcessAlive(long pid) {
  return pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 ||
         errno != ESRCH;
}

// The pid in ".result.yaml.new.123" (kinds new, old, tmp) or
// ".result-pair.journal.tmp.123.4.5"; -1 when the name is not ours.
long OwnerOf(const std::string& name) {
  for (const std::string base :
       {std::string(".result.yaml."), std::string(".report.html."),
        std::string(kJournal) + "."}) {
    if (name.compare(0, base.size(), base) != 0) continue;
    for (const char* kind : {"new.", "old.", "tmp."}) {
      const std::string prefix = base + kind;
      if (name.compare(0, prefix.size(), prefix) != 0) continue;
      char* end = nullptr;
      const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
      if (end != name.c_str() + prefix.size() && pid > 0) return pid;
    }
  }
  return -1;
}

}  // namespace

void SetResultFilesStepHook(void (*hook)(ResultFilesStep)) {
  g_step_hook = hook;
}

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
  RecoverResultFiles(dir);
  const std::string yaml = (fs::path(dir) / kNames[0]).string();
  const std::string html = (fs::path(dir) / kNames[1]).string();
  if (result_path != nullptr) *result_path = yaml;
  if (html_path != nullptr) *html_path = html;
  const std::string yaml_tmp = Hidden(yaml, "new");
  const std::string html_tmp = Hidden(html, "new");
  if (fault == ResultFilesFault::kWriteResult) {
    *error = yaml + ": cannot write (injected fault)";
    return false;
  }
  TempFileGuard yaml_guard(yaml_tmp), html_guard(html_tmp);
  if (!WriteFileAtomically(yaml_tmp, ResultToYaml(result), error)) {
    NameFinal(yaml_tmp, yaml, error);
    return false;
  }
  Step(ResultFilesStep::kResultTemp);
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
  Step(ResultFilesStep::kReportTemp);
  const std::string journal = (fs::path(dir) / kJournal).string();
  std::string yaml_backup, html_backup;
  bool ok = false;
  {
    const DeferInterrupts defer;
    std::ostringstream entries;
    entries << "pid " << ::getpid() << "\n"
            << kNames[0] << "\t" << fs::path(yaml_tmp).filename().string()
            << "\n"
            << kNames[1] << "\t" << fs::path(html_tmp).filename().string()
            << "\n";
    if (!WriteFileAtomically(journal, entries.str(), error)) {
      Remove(yaml_tmp);
      Remove(html_tmp);
      return false;
    }
    Step(ResultFilesStep::kJournal);
    if (Replace(yaml_tmp, yaml, fault == ResultFilesFault::kRenameResult,
                &yaml_backup, error)) {
      Step(ResultFilesStep::kResultRenamed);
      if (Replace(html_tmp, html, fault == ResultFilesFault::kRenameReport,
                  &html_backup, error)) {
        Step(ResultFilesStep::kReportRenamed);
        ok = true;
      } else {
        Undo(yaml, yaml_backup);
      }
    }
    if (!ok) {
      Remove(yaml_tmp);
      Remove(html_tmp);
    }
    Remove(journal);
    if (!yaml_backup.empty()) Remove(yaml_backup);
    if (!html_backup.empty()) Remove(html_backup);
    SyncDirectory(dir);
    yaml_guard.Release();
    html_guard.Release();
    if (ok) Step(ResultFilesStep::kDone);
  }
  return ok;
}

}  // namespace internal

void RecoverResultFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path journal = fs::path(dir) / internal::kJournal;
  std::ifstream in(journal);
  std::string word;
  long pid = -1;
  if (in && (in >> word) && word == "pid" && (in >> pid) &&
      !internal::ProcessAlive(pid)) {
    // Committed by a process that died before its renames ended: finish
    // them (a temporary already renamed is gone; the other is moved now).
    std::string final_name, temp_name;
    while (in >> final_name >> temp_name) {
      const bool ours = final_name == internal::kNames[0] ||
                        final_name == internal::kNames[1];
      const fs::path temp = fs::path(dir) / temp_name;
      std::error_code ec;
      if (ours && temp_name.find('/') == std::string::npos &&
          fs::exists(temp, ec)) {
        std::rename(temp.c_str(), (fs::path(dir) / final_name).c_str());
      }
    }
    in.close();
    internal::Remove(journal.string());
  }
  // What dead writers left: their temporaries, backups and journal temps.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const long owner = internal::OwnerOf(entry.path().filename().string());
    if (owner > 0 && !internal::ProcessAlive(owner)) {
      std::error_code remove_ec;
      fs::remove(entry.path(), remove_ec);
    }
  }
  internal::SyncDirectory(dir);
}

bool WriteResultFiles(const CalibrationResult& result, const std::string& dir,
                      std::string* result_path, std::string* html_path,
                      std::string* error) {
  return internal::WriteResultFilesWithFault(
      result, dir, internal::ResultFilesFault::kNone, result_path, html_path,
      error);
}

}  // namespace handeye
