#include "io/formats/verify_io.h"

#include "io/formats/atomic_file.h"
#include "io/formats/internal/working_point_writer.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {
namespace {

using internal::FormatNumber;
using internal::FormatNumbers;
using internal::QuoteString;

std::string DisplacementFlow(const VerifyDisplacement& d) {
  return "{name: " + d.name + ", rotation_deg: " +
         FormatNumber(d.rotation_deg) +
         ", rotation_std_deg: " + FormatNumber(d.rotation_std_deg) +
         ", translation_mm: " + FormatNumber(d.translation_mm) +
         ", translation_std_mm: " + FormatNumber(d.translation_std_mm) +
         ", chi2: " + FormatNumber(d.chi2) +
         ", p_value: " + FormatNumber(d.p_value) + "}";
}

void WriteDisplacement(const VerifyDisplacement& d, internal::YamlWriter* w) {
  w->OpenItem();
  w->Field("name", d.name);
  const Eigen::Matrix<double, 6, 1> human =
      (Eigen::Matrix<double, 6, 1>() << d.delta.head<3>() * 180.0 / M_PI,
       d.delta.tail<3>() * 1e3)
          .finished();
  const Eigen::Matrix<double, 6, 1> human_std =
      (Eigen::Matrix<double, 6, 1>() << d.std.head<3>() * 180.0 / M_PI,
       d.std.tail<3>() * 1e3)
          .finished();
  w->Field("rotation_deg_xyz", FormatNumbers(human.data(), 3));
  w->Field("rotation_std_deg_xyz", FormatNumbers(human_std.data(), 3));
  w->Field("translation_mm_xyz", FormatNumbers(human.data() + 3, 3));
  w->Field("translation_std_mm_xyz", FormatNumbers(human_std.data() + 3, 3));
  w->Field("chi2", FormatNumber(d.chi2));
  w->Field("p_value", FormatNumber(d.p_value));
  w->CloseItem();
}

}  // namespace

std::string VerifyToYaml(const VerifyFile& f) {
  internal::YamlWriter w;
  w.Comment(
      "handeye verify: new views tested against a stored calibration.\n"
      "p_value: the chi2 test of the unknowns' displacement (new fit minus "
      "stored, with both\ncovariances, dof below); verdict moved when "
      "p_value < threshold. Displacements: new minus\nstored in the "
      "covariance tangent (R <- R Exp(r), t <- t + dt); stds along the "
      "displacement.\nviews: each view's residuals at the stored answer, "
      "its uncertainty and noise model propagated");
  w.Field("format", QuoteString(kVerifyFormat));
  w.Field("result", "{path: " + QuoteString(f.result_path) + ", sha256: " +
                        QuoteString(f.result_sha256) + "}");
  w.Field("dataset", "{path: " + QuoteString(f.dataset_path) + ", sha256: " +
                         QuoteString(f.dataset_sha256) + "}");
  w.Field("verdict", f.moved ? "moved" : "consistent");
  w.Field("p_value", FormatNumber(f.p_value));
  w.Field("threshold", FormatNumber(f.threshold));
  w.Field("chi2", FormatNumber(f.chi2));
  w.Field("dof", std::to_string(f.dof));
  w.Field("views_used", std::to_string(f.views_used));
  w.Field("noise", "{model: " + f.noise_model +
                       ", sigma_px: " + FormatNumber(f.sigma_px) + "}");
  w.Field("residual_test", "{chi2: " + FormatNumber(f.residual_chi2) +
                               ", dof: " + std::to_string(f.residual_dof) +
                               ", p_value: " +
                               FormatNumber(f.residual_p_value) + "}");
  w.Field("moved", DisplacementFlow(f.moved_transform));
  w.Open("displacements");
  for (const VerifyDisplacement& d : f.displacements) WriteDisplacement(d, &w);
  w.Close();
  w.Open("views");
  for (const VerifyViewRow& v : f.views) {
    std::string row = "{id: " + QuoteString(v.id) + ", status: " + v.status;
    if (v.status == "used") {
      row += v.pose ? ", rot_deg: " + FormatNumber(v.rot_deg) +
                          ", trans_mm: " + FormatNumber(v.trans_mm)
                    : ", rms_px: " + FormatNumber(v.rms_px) +
                          ", corners: " + std::to_string(v.corners);
      row += ", chi2: " + FormatNumber(v.chi2) +
             ", dof: " + std::to_string(v.dof) +
             ", p_value: " + FormatNumber(v.p_value);
    }
    if (!v.reason.empty()) row += ", reason: " + QuoteString(v.reason);
    w.Item(row + "}");
  }
  w.Close();
  internal::WriteWorkingPoints(f.points, &w);
  if (!f.notes.empty()) {
    w.Open("notes");
    for (const std::string& n : f.notes) w.Item(QuoteString(n));
    w.Close();
  }
  return w.Text();
}

bool WriteVerify(const VerifyFile& file, const std::string& path,
                 std::string* error) {
  return WriteFileAtomically(path, VerifyToYaml(file), error);
}

}  // namespace handeye
