#include "io/import/internal/opencv_yaml.h"

#include <vector>

#include "io/import/internal/import_util.h"

namespace handeye {
namespace internal {
namespace {

bool Scalar(const YAML::Node& node, double* value) {
  return node.IsScalar() && ParseDouble(node.Scalar(), value);
}

}  // namespace

std::string StripOpenCvYaml(const std::string& text) {
  std::string out = text;
  // The directive: only on the first line (after a byte order mark).
  size_t start = out.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  if (out.compare(start, 6, "%YAML:") == 0) {
    for (size_t i = start; i < out.size() && out[i] != '\n' && out[i] != '\r';
         ++i) {
      out[i] = ' ';
    }
  }
  const std::string tag = "!!opencv-";
  for (size_t at = out.find(tag); at != std::string::npos;
       at = out.find(tag, at)) {
    size_t end = at;
    while (end < out.size() && out[end] != ' ' && out[end] != '\t' &&
           out[end] != '\n' && out[end] != '\r') {
      out[end++] = ' ';
    }
    at = end;
  }
  return out;
}

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

bool LoadOpenCvYaml(const std::string& text, const std::string& file,
                    YAML::Node* root, std::string* error) {
  try {
    *root = YAML::Load(StripOpenCvYaml(text));
  } catch (const YAML::Exception& e) {
    *error = Where(file, e.mark.line + 1) + ": " + e.msg;
    return false;
  } catch (const std::exception& e) {
    *error = file + ": " + e.what();
    return false;
  }
  return true;
}

bool IsOpenCvMatrix(const YAML::Node& node) {
  return node.IsMap() && node["rows"] && node["cols"] && node["data"];
}

bool ReadMatrix(const YAML::Node& node, const std::string& file,
                const std::string& key, Eigen::MatrixXd* matrix,
                std::string* error) {
  const std::string where = Where(file, LineOf(node)) + ": '" + key + "'";
  if (IsOpenCvMatrix(node)) {
    double rows = 0, cols = 0;
    if (!Scalar(node["rows"], &rows) || !Scalar(node["cols"], &cols) ||
        rows < 1 || cols < 1 || rows > 1e4 || cols > 1e4 ||
        rows != double(int(rows)) || cols != double(int(cols))) {
      *error = where + ": rows and cols must be positive integers";
      return false;
    }
    const YAML::Node data = node["data"];
    if (!data.IsSequence() || data.size() != size_t(rows * cols)) {
      *error = where + ": expected " + std::to_string(int(rows * cols)) +
               " values in 'data' (" + std::to_string(int(rows)) + "x" +
               std::to_string(int(cols)) + ")";
      return false;
    }
    matrix->resize(int(rows), int(cols));
    for (size_t i = 0; i < data.size(); ++i) {
      double v = 0.0;
      if (!Scalar(data[i], &v)) {
        *error = where + ": data[" + std::to_string(i) +
                 "] is not a finite number";
        return false;
      }
      (*matrix)(int(i / size_t(cols)), int(i % size_t(cols))) = v;
    }
    return true;
  }
  if (!node.IsSequence() || node.size() == 0) {
    *error = where + ": expected a matrix ({rows, cols, data} or a list of "
                     "rows)";
    return false;
  }
  if (node[0].IsSequence()) {
    const size_t cols = node[0].size();
    if (cols == 0) {
      *error = where + ": empty row";
      return false;
    }
    matrix->resize(int(node.size()), int(cols));
    for (size_t r = 0; r < node.size(); ++r) {
      if (!node[r].IsSequence() || node[r].size() != cols) {
        *error = where + ": row " + std::to_string(r) + " has not " +
                 std::to_string(cols) + " values";
        return false;
      }
      for (size_t c = 0; c < cols; ++c) {
        double v = 0.0;
        if (!Scalar(node[r][c], &v)) {
          *error = where + ": [" + std::to_string(r) + "][" +
                   std::to_string(c) + "] is not a finite number";
          return false;
        }
        (*matrix)(int(r), int(c)) = v;
      }
    }
    return true;
  }
  matrix->resize(1, int(node.size()));
  for (size_t i = 0; i < node.size(); ++i) {
    double v = 0.0;
    if (!Scalar(node[i], &v)) {
      *error = where + ": [" + std::to_string(i) + "] is not a finite number";
      return false;
    }
    (*matrix)(0, int(i)) = v;
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
