// handeye import --from=KIND --in=PATH --out=DIR: a public layout as
// DIR/dataset.yaml.
#include <cstdio>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "io/import/importers.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"

DECLARE_string(out);
DECLARE_string(setup);

DEFINE_string(from, "",
              "input layout: visp | industrial_calibration | tabb | csv");
DEFINE_string(in, "", "input folder (or file, for industrial_calibration and csv)");
DEFINE_double(metres_per_unit, 0.0,
              "> 0: override the length unit of the input (tabb: 0.001, "
              "csv: 1)");
DEFINE_int32(marker_id, -1,
             ">= 0: visp with an AprilTag: the tag's id (ViSP's files do not "
             "record it)");

namespace handeye {

namespace {

int RunImport() {
  if (FLAGS_from.empty() || FLAGS_in.empty() || FLAGS_out.empty()) {
    PrintError("import", "flags --from, --in and --out are required");
    return kExitBadInput;
  }
  ImportOptions options;
  if (!gflags::GetCommandLineFlagInfoOrDie("setup").is_default) {
    Setup setup;
    if (!ParseSetup(FLAGS_setup, &setup)) {
      PrintError("import", "flag --setup: unknown setup '" + FLAGS_setup +
                               "' (eye_in_hand | eye_to_hand)");
      return kExitBadInput;
    }
    options.setup = setup;
  }
  if (FLAGS_metres_per_unit > 0.0) options.metres_per_unit = FLAGS_metres_per_unit;
  if (FLAGS_marker_id >= 0) options.marker_id = FLAGS_marker_id;
  std::string error;
  if (!options.IsValid(&error)) {
    PrintError("import", error);
    return kExitBadInput;
  }
  bool known = false;
  for (const std::string& kind : ImportKinds()) known |= kind == FLAGS_from;
  if (!known) {
    std::string kinds;
    for (const std::string& kind : ImportKinds()) {
      kinds += (kinds.empty() ? "" : " | ") + kind;
    }
    PrintError("import", "flag --from: unknown layout '" + FLAGS_from + "' (" +
                             kinds + ")");
    return kExitBadInput;
  }
  std::vector<std::string> notes;
  if (!ImportAndWrite(FLAGS_from, FLAGS_in, options, FLAGS_out, &notes,
                      &error)) {
    PrintError("import", error);
    return kExitBadInput;
  }
  for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  std::printf("wrote %s/dataset.yaml\n", FLAGS_out.c_str());
  return kExitOk;
}

}  // namespace

const Command& ImportCommand() {
  static const Command command = {
      "import",
      "convert a public layout (visp, industrial_calibration, tabb, csv) to "
      "DIR/dataset.yaml",
      {"from", "in", "out", "setup", "metres_per_unit", "marker_id"},
      &RunImport};
  return command;
}

}  // namespace handeye
