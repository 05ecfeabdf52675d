// handeye bench: accuracy (Monte Carlo on simulated data against the
// Cramer-Rao bound and OpenCV), speed, and real datasets (leave-one-view-out
// reprojection). Tables on stdout, or one JSON object with --json.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <thread>
#include <vector>

#include <gflags/gflags.h>

#include "core/limits.h"
#include "tools/bench/bench_accuracy.h"
#include "io/formats/json_writer.h"
#include "tools/bench/bench_real.h"
#include "tools/bench/bench_speed.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"

DECLARE_uint64(seed);

DEFINE_bool(accuracy, false,
            "run the accuracy Monte Carlo (without --accuracy and --speed: "
            "accuracy, speed and real data)");
DEFINE_bool(speed, false, "run the speed benchmark");
DEFINE_bool(json, false, "print one JSON object {\"rows\": [...]} instead of "
                         "tables");
DEFINE_bool(quick, false,
            "a small configuration (8 trials, 4 with robot error, 20 views, "
            "0.3 px; speed n = 10, 20, 20 views); explicit flags still "
            "override it");
DEFINE_int32(trials, 100,
             "Monte-Carlo trials per configuration without robot error");
DEFINE_int32(robot_error_trials, 20,
             "Monte-Carlo trials per configuration with robot error (the "
             "joint-correction and DH refinements make them dearer)");
DEFINE_bool(dh_joint_prior, true,
            "robot error: refined_dh also estimates per-view joint "
            "corrections with the simulated joint noise as prior (false: "
            "refined_dh takes the joints as exact)");
DEFINE_string(setups, "eye_in_hand,eye_to_hand", "accuracy: setups");
DEFINE_string(view_counts, "10,20,40", "accuracy: numbers of views");
DEFINE_string(noise, "0.1,0.3,1", "accuracy: pixel noise levels (px)");
DEFINE_string(robot_error, "both",
              "accuracy: off | on | both (robot error = joint noise and a "
              "perturbed true arm)");
DEFINE_double(robot_joint_noise_deg, 0.005,
              "robot error: encoder noise per joint, degrees");
DEFINE_string(robot_dh_noise, "0.2,0.02",
              "robot error: MM,DEG standard deviation of the true arm's DH "
              "parameters around the nominal");
DEFINE_int32(threads, 0, "accuracy: worker threads (0: all cores)");
DEFINE_int32(repeats, 51, "speed: runs per case (fewer past --max_seconds)");
DEFINE_double(max_seconds, 2.0, "speed: time budget per case, seconds");
DEFINE_string(sizes, "10,20,100,1000", "speed: poses for the closed forms");
DEFINE_string(refine_views, "10,20,50,200", "speed: views for the refinement");
DEFINE_string(real_data, "../shared/datasets",
              "folder of recorded datasets (visp, industrial_calibration "
              "layouts), relative to the current directory; skipped with a "
              "note when absent; empty: off");

namespace handeye {

namespace {

bool Explicit(const char* name) {
  return !gflags::GetCommandLineFlagInfoOrDie(name).is_default;
}

std::vector<std::string> Split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

template <typename T>
bool ParseList(const std::string& flag, const std::string& value,
               std::vector<T>* out, std::string* error) {
  out->clear();
  for (const std::string& item : Split(value)) {
    std::istringstream in(item);
    T v;
    if (!(in >> v) || !in.eof()) {
      *error = "invalid value '" + item + "' in flag --" + flag;
      return false;
    }
    if (v > static_cast<T>(kMaxViews)) {
      *error = "flag --" + flag + ": values must be at most " +
               std::to_string(kMaxViews) + ", got " + item;
      return false;
    }
    out->push_back(v);
  }
  if (out->empty()) {
    *error = "flag --" + flag + ": empty list";
    return false;
  }
  return true;
}

bool OptionsFromFlags(AccuracyOptions* accuracy, SpeedOptions* speed,
                      std::string* error) {
  std::string views = FLAGS_view_counts, noise = FLAGS_noise,
              sizes = FLAGS_sizes, refine_views = FLAGS_refine_views;
  int trials = FLAGS_trials, repeats = FLAGS_repeats,
      robot_error_trials = FLAGS_robot_error_trials;
  if (FLAGS_quick) {
    if (!Explicit("view_counts")) views = "20";
    if (!Explicit("noise")) noise = "0.3";
    if (!Explicit("sizes")) sizes = "10,20";
    if (!Explicit("refine_views")) refine_views = "20";
    if (!Explicit("trials")) trials = 8;
    if (!Explicit("robot_error_trials")) robot_error_trials = 4;
    if (!Explicit("repeats")) repeats = 11;
  }
  const std::pair<const char*, int> counts[] = {
      {"trials", trials},
      {"robot_error_trials", robot_error_trials},
      {"repeats", repeats},
      {"threads", FLAGS_threads}};
  for (const auto& [flag, value] : counts) {
    if (value > kMaxViews) {
      *error = std::string("flag --") + flag + ": must be at most " +
               std::to_string(kMaxViews) + ", got " + std::to_string(value);
      return false;
    }
  }
  accuracy->trials = trials;
  accuracy->robot_error_trials = robot_error_trials;
  accuracy->dh_joint_prior = FLAGS_dh_joint_prior;
  accuracy->seed = FLAGS_seed;
  accuracy->threads = FLAGS_threads;
  accuracy->setups.clear();
  for (const std::string& name : Split(FLAGS_setups)) {
    Setup setup;
    if (!ParseSetup(name, &setup)) {
      *error = "flag --setups: unknown setup '" + name +
               "' (eye_in_hand | eye_to_hand)";
      return false;
    }
    accuracy->setups.push_back(setup);
  }
  if (!ParseList("view_counts", views, &accuracy->views, error) ||
      !ParseList("noise", noise, &accuracy->pixel_noise, error) ||
      !ParseList("sizes", sizes, &speed->sizes, error) ||
      !ParseList("refine_views", refine_views, &speed->refine_views, error)) {
    return false;
  }
  if (FLAGS_robot_error == "off") {
    accuracy->robot_error = {false};
  } else if (FLAGS_robot_error == "on") {
    accuracy->robot_error = {true};
  } else if (FLAGS_robot_error == "both") {
    accuracy->robot_error = {false, true};
  } else {
    *error = "flag --robot_error: expected off | on | both, got '" +
             FLAGS_robot_error + "'";
    return false;
  }
  accuracy->joint_noise = FLAGS_robot_joint_noise_deg * M_PI / 180.0;
  std::vector<double> dh;
  if (!ParseList("robot_dh_noise", FLAGS_robot_dh_noise, &dh, error)) {
    return false;
  }
  if (dh.size() != 2) {
    *error = "flag --robot_dh_noise: expected MM,DEG";
    return false;
  }
  accuracy->dh_noise_length = dh[0] * 1e-3;
  accuracy->dh_noise_angle = dh[1] * M_PI / 180.0;
  speed->repeats = repeats;
  speed->max_seconds = FLAGS_max_seconds;
  speed->seed = FLAGS_seed;
  if (!accuracy->IsValid(error) || !speed->IsValid(error)) return false;
  return true;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ",
                std::gmtime(&now));
  return buffer;
}

int RunBench() {
  AccuracyOptions accuracy;
  SpeedOptions speed;
  std::string error;
  if (!OptionsFromFlags(&accuracy, &speed, &error)) {
    PrintError("bench", error);
    return kExitBadInput;
  }
  const bool all = !FLAGS_accuracy && !FLAGS_speed;
  const bool run_accuracy = all || FLAGS_accuracy;
  const bool run_speed = all || FLAGS_speed;
  const bool run_real =
      !FLAGS_real_data.empty() && (all || Explicit("real_data"));
  // The stages' progress lines on stderr (stdout holds the tables or the
  // JSON).
  BenchProgress progress;
  progress.enabled = true;
  accuracy.progress = progress;
  speed.progress = progress;

  std::vector<std::string> rows, notes;
  std::string tables;
  const auto start = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t)
        .count();
  };
  if (run_accuracy) {
    const auto t = std::chrono::steady_clock::now();
    std::vector<AccuracyRow> accuracy_rows;
    if (!RunAccuracy(accuracy, &accuracy_rows, &error)) {
      PrintError("bench", "accuracy: " + error);
      return kExitFailure;
    }
    for (const std::string& r : AccuracyJson(accuracy_rows)) rows.push_back(r);
    tables += "== accuracy (RMSE over trials; /crlb: RMSE over the bound)\n" +
              AccuracyTable(accuracy_rows);
    notes.push_back("accuracy: " + std::to_string(seconds_since(t)) + " s");
  }
  if (run_speed) {
    const auto t = std::chrono::steady_clock::now();
    std::vector<SpeedRow> speed_rows;
    if (!RunSpeed(speed, &speed_rows, &error)) {
      PrintError("bench", "speed: " + error);
      return kExitFailure;
    }
    for (const std::string& r : SpeedJson(speed_rows)) rows.push_back(r);
    tables += "\n== speed (wall time, one thread)\n" + SpeedTable(speed_rows);
    notes.push_back("speed: " + std::to_string(seconds_since(t)) + " s");
  }
  if (run_real) {
    std::error_code ec;
    const std::filesystem::path dir =
        std::filesystem::absolute(FLAGS_real_data, ec);
    if (!std::filesystem::is_directory(dir, ec)) {
      notes.push_back("real data: '" + FLAGS_real_data + "' (" + dir.string() +
                      ") not found: skipped");
    } else {
      std::vector<RealRow> real_rows;
      if (!RunRealData(dir.string(), progress, &real_rows, &notes, &error)) {
        PrintError("bench", "real data: " + error);
        return kExitFailure;
      }
      for (const std::string& r : RealJson(real_rows)) rows.push_back(r);
      tables += "\n== real data (" + dir.string() + ")\n" +
                RealTable(real_rows);
    }
  }
  notes.push_back("total: " + std::to_string(seconds_since(start)) + " s");

  if (FLAGS_json) {
    JsonObject machine;
    machine.Add("nproc", static_cast<int>(std::thread::hardware_concurrency()))
        .Add("cpu", CpuModel());
    std::string out = "{\"command\": \"handeye bench\", \"date\": " +
                      JsonObject::Quote(UtcNow()) +
                      ", \"machine\": " + machine.Str() + ", \"rows\": [";
    for (size_t i = 0; i < rows.size(); ++i) {
      out += (i == 0 ? "\n  " : ",\n  ") + rows[i];
    }
    out += "\n], \"notes\": [";
    for (size_t i = 0; i < notes.size(); ++i) {
      out += (i == 0 ? "" : ", ") + JsonObject::Quote(notes[i]);
    }
    out += "]}\n";
    std::fputs(out.c_str(), stdout);
  } else {
    std::printf("handeye bench, %s, %u threads, %s\n%s\n", UtcNow().c_str(),
                std::thread::hardware_concurrency(), CpuModel().c_str(),
                tables.c_str());
    for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  }
  return kExitOk;
}

}  // namespace

const Command& BenchCommand() {
  static const Command command = {
      "bench",
      "accuracy (Monte Carlo vs the Cramer-Rao bound and OpenCV), speed and "
      "real-data tables",
      {"accuracy", "speed", "json", "quick", "trials", "robot_error_trials",
       "dh_joint_prior", "seed", "setups",
       "view_counts", "noise", "robot_error", "robot_joint_noise_deg",
       "robot_dh_noise", "threads", "repeats", "max_seconds", "sizes",
       "refine_views", "real_data"},
      &RunBench};
  return command;
}

}  // namespace handeye
