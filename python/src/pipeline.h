// The pipeline on numpy arrays: datasets (read, made from arrays,
// simulated, detected), `calibrate` with the command line's options and its
// Result. Every stage is the calib library's (tools/calib); nothing of the
// pipeline is redone here.
#ifndef HANDEYE_PYTHON_SRC_PIPELINE_H_
#define HANDEYE_PYTHON_SRC_PIPELINE_H_

#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "core/dataset.h"

namespace handeye {
namespace python {

// A dataset and where it came from.
struct PyDataset {
  Dataset dataset;
  // The file it was read from (anchors relative image paths; the result's
  // `dataset` and sha256); empty for one made in memory.
  std::string path;
  // How the console lines name it when there is no path.
  std::string description = "in-memory dataset";
  std::vector<std::string> warnings;  // the reader's non-fatal findings
};

// Defines the _Dataset class, read_dataset, parse_dataset, simulate and
// detect in `m`.
void DefineDatasets(pybind11::module_& m);
// Defines the Result class and calibrate in `m` (after DefineDatasets).
void DefineCalibrate(pybind11::module_& m);

// Defines diagnose in `m` (python/src/diagnose.cc).
void DefineDiagnose(pybind11::module_& m);

}  // namespace python
}  // namespace handeye

#endif  // HANDEYE_PYTHON_SRC_PIPELINE_H_
