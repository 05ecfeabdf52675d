// OpenCV FileStorage's YAML 1.0 dialect read through yaml-cpp: the
// `%YAML:1.0` directive line (which yaml-cpp refuses) and the `!!opencv-...`
// tags are blanked out, keeping every line and column, and the rest is YAML.
// Internal to io/import (import_opencv_pairs.cc, import_detections.cc).
#ifndef HANDEYE_IO_IMPORT_INTERNAL_OPENCV_YAML_H_
#define HANDEYE_IO_IMPORT_INTERNAL_OPENCV_YAML_H_

#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace handeye {
namespace internal {

// The text with the directive and the tags replaced by blanks.
std::string StripOpenCvYaml(const std::string& text);

// Parses `text` (YAML, FileStorage YAML or JSON) of `file`; a syntax error
// becomes "file:line: message". Never throws.
bool LoadOpenCvYaml(const std::string& text, const std::string& file,
                    YAML::Node* root, std::string* error);

// 1-based line of a node.
int LineOf(const YAML::Node& node);

// A matrix under `key`: a FileStorage matrix {rows, cols, dt, data: [...]},
// a list of rows [[...], ...], or a flat list (one row; the caller checks
// the shape). Every entry must be a finite number. Never throws.
bool ReadMatrix(const YAML::Node& node, const std::string& file,
                const std::string& key, Eigen::MatrixXd* matrix,
                std::string* error);

// True when `node` looks like a FileStorage matrix (a map with rows, cols
// and data).
bool IsOpenCvMatrix(const YAML::Node& node);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_OPENCV_YAML_H_
