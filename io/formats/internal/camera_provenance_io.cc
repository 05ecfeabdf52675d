#include "io/formats/internal/camera_provenance_io.h"

#include <cmath>
#include <set>
#include <vector>

namespace handeye {
namespace internal {

std::optional<IntrinsicsProvenance> ReadCameraProvenance(
    const YamlReader& reader, const YAML::Node& node, const std::string& key) {
  const bool from = YamlReader::Has(node, "calibrated_from");
  const bool cov = YamlReader::Has(node, "covariance");
  if (!from && !cov) return std::nullopt;
  IntrinsicsProvenance p;
  if (from) {
    const std::string path = JoinKey(key, "calibrated_from");
    p.calibrated_from = reader.String(node["calibrated_from"], path);
    if (p.calibrated_from != kCalibratedFromViews) {
      reader.Fail(node["calibrated_from"], path,
                  "unknown value '" + p.calibrated_from +
                      "' (views: calibrated from this dataset's own views; "
                      "leave it out for intrinsics from elsewhere)");
    }
  }
  if (!cov) return p;
  const std::string path = JoinKey(key, "covariance");
  const YAML::Node c = node["covariance"];
  reader.ExpectMap(c, path, {"labels", "matrix"});
  const YAML::Node labels = reader.Required(c, path, "labels");
  const std::string labels_key = JoinKey(path, "labels");
  if (!labels.IsSequence() || labels.size() == 0) {
    reader.Fail(labels, labels_key, "expected a list of names");
  }
  std::set<std::string> seen;
  for (size_t i = 0; i < labels.size(); ++i) {
    const std::string name = reader.String(labels[i], IndexKey(labels_key, i));
    if (name.rfind("camera.", 0) != 0 || name.size() <= 7) {
      reader.Fail(labels[i], IndexKey(labels_key, i),
                  "expected a name camera.fx, camera.fy, ..., got '" + name +
                      "'");
    }
    if (!seen.insert(name).second) {
      reader.Fail(labels[i], IndexKey(labels_key, i),
                  "'" + name + "' is named twice");
    }
    p.labels.push_back(name);
  }
  const int n = static_cast<int>(p.labels.size());
  const YAML::Node matrix = reader.Required(c, path, "matrix");
  const std::string matrix_key = JoinKey(path, "matrix");
  if (!matrix.IsSequence() || static_cast<int>(matrix.size()) != n) {
    reader.Fail(matrix, matrix_key,
                "expected " + std::to_string(n) + " rows (one per label)");
  }
  p.covariance.resize(n, n);
  for (int r = 0; r < n; ++r) {
    const std::vector<double> row =
        reader.Numbers(matrix[r], IndexKey(matrix_key, r), n);
    for (int k = 0; k < n; ++k) p.covariance(r, k) = row[k];
  }
  for (int r = 0; r < n; ++r) {
    if (!(p.covariance(r, r) >= 0.0)) {
      reader.Fail(matrix[r], IndexKey(matrix_key, r),
                  "the variance of " + p.labels[r] + " is negative");
    }
    for (int k = 0; k < r; ++k) {
      const double scale = std::sqrt(p.covariance(r, r) * p.covariance(k, k));
      if (std::abs(p.covariance(r, k) - p.covariance(k, r)) >
          1e-9 * scale + 1e-300) {
        reader.Fail(matrix[r], IndexKey(matrix_key, r),
                    "not symmetric: (" + p.labels[r] + ", " + p.labels[k] +
                        ") differs from its transpose");
      }
    }
  }
  return p;
}

void WriteCameraProvenance(const IntrinsicsProvenance& provenance,
                           YamlWriter* writer) {
  if (!provenance.calibrated_from.empty()) {
    writer->Field("calibrated_from", provenance.calibrated_from);
  }
  if (!provenance.HasCovariance()) return;
  writer->Comment("covariance of the intrinsics: px (fx fy cx cy), unitless "
                  "(distortion)");
  writer->Open("covariance");
  std::string labels = "[";
  for (size_t i = 0; i < provenance.labels.size(); ++i) {
    labels += (i > 0 ? ", " : "") + provenance.labels[i];
  }
  writer->Field("labels", labels + "]");
  writer->Open("matrix");
  const Eigen::MatrixXd& m = provenance.covariance;
  for (int r = 0; r < m.rows(); ++r) {
    std::vector<double> row(static_cast<size_t>(m.cols()));
    for (int c = 0; c < m.cols(); ++c) row[static_cast<size_t>(c)] = m(r, c);
    writer->Item(FormatNumbers(row));
  }
  writer->Close();
  writer->Close();
}

}  // namespace internal
}  // namespace handeye
