#include "tools/cli/point_flags.h"

#include <cstdio>
#include <sstream>

#include <gflags/gflags.h>

DEFINE_string(point_mm, "",
              "a working point x,y,z in the camera frame, mm (repeatable): "
              "its base-frame position and 3-sigma error ellipsoid, the "
              "calibration's and the robot's share");
DEFINE_string(points, "",
              "a YAML file of working points: points: [[x, y, z], ...] or "
              "[{name: ..., camera_mm: [x, y, z], sample: ID}] (mm, camera "
              "frame)");
DEFINE_string(prior, "",
              "calibrate: a result.yaml whose answer and covariance are the "
              "prior of this fit (a few new views update it); its noise "
              "model's robot component is kept");

namespace handeye {

bool WorkingPointSpecsFromFlags(std::vector<WorkingPointSpec>* specs,
                                std::string* error) {
  specs->clear();
  if (!FLAGS_points.empty() && !ReadPointsFile(FLAGS_points, specs, error)) {
    return false;
  }
  std::stringstream in(FLAGS_point_mm);
  std::string part;
  while (std::getline(in, part, ';')) {
    WorkingPointSpec spec;
    if (!ParsePointMm(part, &spec, error)) {
      *error = "flag --point_mm: " + *error;
      return false;
    }
    specs->push_back(spec);
  }
  return true;
}

const std::string& PriorFlag() { return FLAGS_prior; }

}  // namespace handeye

#include "io/formats/sha256.h"
#include "tools/calib/stored_calibration.h"
#include "tools/calib/working_points.h"
#include "tools/cli/exit_codes.h"

namespace handeye {

bool ApplyPriorFlag(Dataset* dataset, CalibrateOptions* options,
                    std::string* sha256, std::string* error) {
  if (FLAGS_prior.empty()) return true;
  CalibrationResult prior;
  std::vector<std::string> warnings;
  if (!ReadResult(FLAGS_prior, &prior, &warnings, error)) return false;
  const std::string where = "flag --prior " + FLAGS_prior + ": ";
  StoredCalibration stored;
  if (!StoredCalibrationOf(prior, &stored, error)) {
    *error = where + *error;
    return false;
  }
  if (prior.setup != dataset->setup || !dataset->cameras.empty()) {
    *error = where + "the prior is " + SetupName(prior.setup) +
             " with one camera, the dataset " + SetupName(dataset->setup) +
             (dataset->cameras.empty() ? "" : " with a camera rig");
    return false;
  }
  if (!UseStoredModels(stored, dataset, error) ||
      !UsePriorOf(prior, &options->refine_options, error)) {
    *error = where + *error;
    return false;
  }
  std::string ignored;
  Sha256OfFile(FLAGS_prior, sha256, &ignored);
  return true;
}

bool AddPriorAndPoints(const std::string& prior_sha256, CalibrateOutput* out,
                       int* exit_code, std::string* error) {
  if (!FLAGS_prior.empty()) {
    out->result.updated_from = std::make_pair(FLAGS_prior, prior_sha256);
    std::printf("\n  updated from %s: its answer and covariance were the "
                "prior\n", FLAGS_prior.c_str());
  }
  std::vector<WorkingPointSpec> specs;
  if (!WorkingPointSpecsFromFlags(&specs, error)) {
    *exit_code = kExitBadInput;
    return false;
  }
  if (specs.empty()) return true;
  StoredCalibration now;
  if (!StoredCalibrationOf(out->result, &now, error)) {
    *error = "working points: " + *error;
    *exit_code = kExitUndetermined;
    return false;
  }
  if (!ComputeWorkingPoints(now, out->dataset, specs, &out->result.points,
                            error)) {
    *exit_code = kExitBadInput;
    return false;
  }
  for (const std::string& line : WorkingPointLines(out->result.points)) {
    std::printf("%s\n", line.c_str());
  }
  return true;
}

}  // namespace handeye
