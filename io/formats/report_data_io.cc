#include "io/formats/report_data_io.h"

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/formats/internal/yaml_reader.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {
namespace internal {
namespace {

std::string Bool(bool value) { return value ? "true" : "false"; }

std::string Vector3Flow(const Eigen::Vector3d& v) {
  return FormatNumbers(v.data(), 3);
}

std::string ErrorFlow(double rotation_deg, double translation_mm) {
  return "{rotation_deg: " + FormatNumber(rotation_deg) +
         ", translation_mm: " + FormatNumber(translation_mm) + "}";
}

void WriteMethods(Setup setup,
                  const std::vector<MethodComparison>& methods,
                  YamlWriter* w) {
  if (methods.empty()) return;
  w->Open("methods");
  for (const MethodComparison& m : methods) {
    w->OpenItem();
    w->Field("method", QuoteString(m.method));
    w->Field("status", QuoteString(m.status));
    w->Field("ok", Bool(m.ok));
    w->Field("message", QuoteString(m.message));
    w->Field("rms_px", FormatNumber(m.rms_px));
    w->Field("loo_rms_px", FormatNumber(m.loo_rms_px));
    if (m.has_truth_error) {
      w->Open("truth_error");
      w->Field(RobotSideName(setup),
               ErrorFlow(m.robot_side_rotation_error_deg,
                         m.robot_side_translation_error_mm));
      w->Field(WorldSideName(setup),
               ErrorFlow(m.world_side_rotation_error_deg,
                         m.world_side_translation_error_mm));
      w->Close();
    }
    w->CloseItem();
  }
  w->Close();
}

void WriteMotion(const MotionDiversity& m, YamlWriter* w) {
  w->Open("motion");
  w->Field("gap", FormatNumber(m.gap));
  w->Field("rho", FormatNumber(m.rho));
  w->Field("weakest_axis_camera", Vector3Flow(m.weakest_axis_camera));
  w->Field("weakest_axis_share", FormatNumber(m.weakest_axis_share));
  w->Field("advice", QuoteString(m.advice));
  if (!m.rotations.empty()) {
    w->Open("rotations");
    for (const MotionRotation& r : m.rotations) {
      w->Item("{from: " + QuoteString(r.from_id) +
              ", to: " + QuoteString(r.to_id) +
              ", axis: " + Vector3Flow(r.axis) +
              ", angle_deg: " + FormatNumber(r.angle_deg) + "}");
    }
    w->Close();
  }
  w->Close();
}

}  // namespace

void WriteReportData(const char* key,
                     Setup setup,
                     const ReportData& report,
                     YamlWriter* w) {
  w->Open(key);
  w->Field("dataset", QuoteString(report.dataset_description));
  w->Field("target", QuoteString(report.target_description));
  w->Field("views_total", std::to_string(report.views_total));

  const ReportCamera& camera = report.camera;
  w->Open("camera");
  w->Field("source", QuoteString(camera.source));
  w->Field("calibration_rms_px", FormatNumber(camera.calibration_rms_px));
  if (camera.camera.width > 0 && camera.camera.height > 0) {
    WriteCamera("model", camera.camera, w);
  }
  if (!camera.distortion_check.empty()) {
    w->Field("distortion_check", QuoteString(camera.distortion_check));
    w->Field("distortion_suspect", Bool(camera.distortion_suspect));
  }
  if (!camera.intrinsics.empty()) {
    w->Open("parameters");
    for (const IntrinsicUncertainty& p : camera.intrinsics) {
      w->Item("{name: " + QuoteString(p.name) +
              ", value: " + FormatNumber(p.value) +
              ", std: " + FormatNumber(p.stddev) + "}");
    }
    w->Close();
  }
  w->Close();
  if (!report.cameras.empty()) {
    w->Open("cameras");
    for (const auto& [id, model] : report.cameras) {
      w->OpenItem();
      w->Field("id", QuoteString(id));
      WriteCamera("model", model, w);
      w->CloseItem();
    }
    w->Close();
  }

  WriteMethods(setup, report.methods, w);
  if (!report.corners.empty()) {
    w->Comment("[sample, corner, u, v, du, dv, kept]: observed pixel and "
               "observed - predicted, px");
    w->Open("corners");
    for (const CornerResidual& c : report.corners) {
      w->Item("[" + QuoteString(c.sample_id) + ", " +
              std::to_string(c.corner_id) + ", " + FormatNumber(c.u) + ", " +
              FormatNumber(c.v) + ", " + FormatNumber(c.du) + ", " +
              FormatNumber(c.dv) + ", " + Bool(c.kept) + "]");
    }
    w->Close();
  }
  WriteMotion(report.motion, w);
  if (!report.leave_one_out.empty()) {
    w->Open("leave_one_out");
    for (const LeaveOneOutRow& r : report.leave_one_out) {
      if (r.pose) {
        w->Item("{id: " + QuoteString(r.id) + ", closed_form_rot_deg: " +
                FormatNumber(r.closed_form_rot_deg) +
                ", closed_form_trans_mm: " +
                FormatNumber(r.closed_form_trans_mm) +
                ", refined_rot_deg: " + FormatNumber(r.refined_rot_deg) +
                ", refined_trans_mm: " + FormatNumber(r.refined_trans_mm) +
                "}");
        continue;
      }
      w->Item("{id: " + QuoteString(r.id) +
              ", closed_form_rms_px: " + FormatNumber(r.closed_form_rms_px) +
              ", refined_rms_px: " + FormatNumber(r.refined_rms_px) + "}");
    }
    w->Close();
  }
  if (!report.corrections.empty()) {
    w->Open("corrections");
    for (const ViewCorrection& c : report.corrections) {
      w->Item("{id: " + QuoteString(c.id) +
              ", rotation_deg: " + FormatNumber(c.rotation_deg) +
              ", translation_mm: " + FormatNumber(c.translation_mm) + "}");
    }
    w->Close();
  }
  if (report.has_target_origin) {
    w->Open("target_origin");
    w->Field("semi_axes_mm", Vector3Flow(report.target_origin_semi_axes_mm));
    std::string axes = "[";
    for (int r = 0; r < 3; ++r) {
      const Eigen::Vector3d row = report.target_origin_axes.row(r).transpose();
      axes += (r > 0 ? ", " : "") + Vector3Flow(row);
    }
    w->Field("axes", axes + "]");
    w->Close();
  }
  const QaVerdict& qa = report.qa;
  w->Open("qa");
  w->Field("pass", Bool(qa.pass));
  w->Field("summary", QuoteString(qa.summary));
  if (!qa.checks.empty()) {
    w->Open("checks");
    for (const QaCheck& c : qa.checks) {
      w->Item("{name: " + QuoteString(c.name) +
              ", value: " + FormatNumber(c.value) +
              ", limit: " + FormatNumber(c.limit) +
              ", unit: " + QuoteString(c.unit) + ", pass: " + Bool(c.pass) +
              ", note: " + QuoteString(c.note) +
              (c.applies ? "" : ", applies: false") + "}");
    }
    w->Close();
  }
  w->Close();
  WriteNextViews(report.next_views, w);
  w->Close();
}

namespace {

// Typed access shortcuts over one reader.
class ReportParser {
 public:
  ReportParser(const YamlReader& reader, Setup setup)
      : r_(reader), setup_(setup) {}

  ReportData Parse(const YAML::Node& node, const std::string& path) const {
    r_.ExpectMap(node,
                 path,
                 {"dataset",
                  "target",
                  "views_total",
                  "camera",
                  "cameras",
                  "methods",
                  "corners",
                  "motion",
                  "leave_one_out",
                  "corrections",
                  "target_origin",
                  "qa",
                  "next_views"});
    ReportData d;
    d.dataset_description = String(node, path, "dataset");
    d.target_description = String(node, path, "target");
    if (YamlReader::Has(node, "views_total")) {
      d.views_total = r_.Integer(node["views_total"],
                                 JoinKey(path, "views_total"));
    }
    if (YamlReader::Has(node, "camera")) {
      d.camera = Camera(node["camera"], JoinKey(path, "camera"));
    }
    ForEach(node, path, "cameras", [&](const YAML::Node& n,
                                       const std::string& k) {
      r_.ExpectMap(n, k, {"id", "model"});
      d.cameras.emplace_back(
          r_.String(r_.Required(n, k, "id"), JoinKey(k, "id")),
          r_.Camera(r_.Required(n, k, "model"), JoinKey(k, "model")));
    });
    ForEach(node, path, "methods", [&](const YAML::Node& n,
                                       const std::string& k) {
      d.methods.push_back(Method(n, k));
    });
    ForEach(node, path, "corners", [&](const YAML::Node& n,
                                       const std::string& k) {
      d.corners.push_back(Corner(n, k));
    });
    if (YamlReader::Has(node, "motion")) {
      d.motion = Motion(node["motion"], JoinKey(path, "motion"));
    }
    ForEach(node, path, "leave_one_out", [&](const YAML::Node& n,
                                             const std::string& k) {
      r_.ExpectMap(n, k, {"id", "closed_form_rms_px", "refined_rms_px",
                          "closed_form_rot_deg", "closed_form_trans_mm",
                          "refined_rot_deg", "refined_trans_mm"});
      LeaveOneOutRow row;
      row.id = r_.String(r_.Required(n, k, "id"), JoinKey(k, "id"));
      row.closed_form_rms_px = Number(n, k, "closed_form_rms_px", 0.0);
      row.refined_rms_px = Number(n, k, "refined_rms_px", -1.0);
      row.pose = YamlReader::Has(n, "closed_form_rot_deg");
      row.closed_form_rot_deg = Number(n, k, "closed_form_rot_deg", -1.0);
      row.closed_form_trans_mm = Number(n, k, "closed_form_trans_mm", -1.0);
      row.refined_rot_deg = Number(n, k, "refined_rot_deg", -1.0);
      row.refined_trans_mm = Number(n, k, "refined_trans_mm", -1.0);
      d.leave_one_out.push_back(row);
    });
    ForEach(node, path, "corrections", [&](const YAML::Node& n,
                                           const std::string& k) {
      r_.ExpectMap(n, k, {"id", "rotation_deg", "translation_mm"});
      ViewCorrection c;
      c.id = r_.String(r_.Required(n, k, "id"), JoinKey(k, "id"));
      c.rotation_deg = Number(n, k, "rotation_deg", 0.0);
      c.translation_mm = Number(n, k, "translation_mm", 0.0);
      d.corrections.push_back(c);
    });
    if (YamlReader::Has(node, "target_origin")) {
      const YAML::Node n = node["target_origin"];
      const std::string k = JoinKey(path, "target_origin");
      r_.ExpectMap(n, k, {"semi_axes_mm", "axes"});
      d.has_target_origin = true;
      d.target_origin_semi_axes_mm =
          Vector3(r_.Required(n, k, "semi_axes_mm"), JoinKey(k, "semi_axes_mm"));
      if (YamlReader::Has(n, "axes")) {
        const YAML::Node axes = n["axes"];
        const std::string ak = JoinKey(k, "axes");
        if (!axes.IsSequence() || axes.size() != 3) {
          r_.Fail(axes, ak, "expected 3 rows of 3 numbers");
        }
        for (int row = 0; row < 3; ++row) {
          d.target_origin_axes.row(row) =
              Vector3(axes[row], IndexKey(ak, row)).transpose();
        }
      }
    }
    if (YamlReader::Has(node, "qa")) d.qa = Qa(node["qa"], JoinKey(path, "qa"));
    if (YamlReader::Has(node, "next_views")) {
      d.next_views = ParseNextViews(node["next_views"],
                                    JoinKey(path, "next_views"), r_);
    }
    return d;
  }

 private:
  template <typename Body>
  void ForEach(const YAML::Node& map,
               const std::string& path,
               const char* key,
               Body body) const {
    if (!YamlReader::Has(map, key)) return;
    const YAML::Node list = map[key];
    const std::string k = JoinKey(path, key);
    if (!list.IsSequence()) r_.Fail(list, k, "expected a list");
    for (size_t i = 0; i < list.size(); ++i) body(list[i], IndexKey(k, i));
  }

  double Number(const YAML::Node& map,
                const std::string& path,
                const char* key,
                double fallback) const {
    return YamlReader::Has(map, key) ? r_.Number(map[key], JoinKey(path, key))
                                     : fallback;
  }
  std::string String(const YAML::Node& map,
                     const std::string& path,
                     const char* key) const {
    return YamlReader::Has(map, key) ? r_.String(map[key], JoinKey(path, key))
                                     : std::string();
  }
  bool Flag(const YAML::Node& map,
            const std::string& path,
            const char* key,
            bool fallback) const {
    return YamlReader::Has(map, key) ? r_.Bool(map[key], JoinKey(path, key))
                                     : fallback;
  }
  Eigen::Vector3d Vector3(const YAML::Node& node, const std::string& key) const {
    const std::vector<double> v = r_.Numbers(node, key, 3);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }

  ReportCamera Camera(const YAML::Node& node, const std::string& path) const {
    r_.ExpectMap(
        node, path, {"source", "calibration_rms_px", "model", "parameters",
                     "distortion_check", "distortion_suspect"});
    ReportCamera c;
    if (YamlReader::Has(node, "source")) c.source = String(node, path, "source");
    if (YamlReader::Has(node, "distortion_check")) {
      c.distortion_check = String(node, path, "distortion_check");
    }
    c.distortion_suspect = Flag(node, path, "distortion_suspect", false);
    c.calibration_rms_px = Number(node, path, "calibration_rms_px", 0.0);
    if (YamlReader::Has(node, "model")) {
      c.camera = r_.Camera(node["model"], JoinKey(path, "model"));
    }
    ForEach(node, path, "parameters", [&](const YAML::Node& n,
                                          const std::string& k) {
      r_.ExpectMap(n, k, {"name", "value", "std"});
      IntrinsicUncertainty p;
      p.name = r_.String(r_.Required(n, k, "name"), JoinKey(k, "name"));
      p.value = Number(n, k, "value", 0.0);
      p.stddev = Number(n, k, "std", 0.0);
      c.intrinsics.push_back(p);
    });
    return c;
  }

  void TruthError(const YAML::Node& node,
                  const std::string& path,
                  double* rotation_deg,
                  double* translation_mm) const {
    r_.ExpectMap(node, path, {"rotation_deg", "translation_mm"});
    *rotation_deg = Number(node, path, "rotation_deg", 0.0);
    *translation_mm = Number(node, path, "translation_mm", 0.0);
  }

  MethodComparison Method(const YAML::Node& n, const std::string& k) const {
    r_.ExpectMap(n,
                 k,
                 {"method",
                  "status",
                  "ok",
                  "message",
                  "rms_px",
                  "loo_rms_px",
                  "truth_error"});
    MethodComparison m;
    m.method = r_.String(r_.Required(n, k, "method"), JoinKey(k, "method"));
    m.status = String(n, k, "status");
    m.ok = Flag(n, k, "ok", false);
    m.message = String(n, k, "message");
    m.rms_px = Number(n, k, "rms_px", 0.0);
    m.loo_rms_px = Number(n, k, "loo_rms_px", -1.0);
    if (YamlReader::Has(n, "truth_error")) {
      const YAML::Node t = n["truth_error"];
      const std::string tk = JoinKey(k, "truth_error");
      const std::string robot_side = RobotSideName(setup_);
      const std::string world_side = WorldSideName(setup_);
      r_.ExpectMap(t, tk, {robot_side, world_side});
      m.has_truth_error = true;
      TruthError(r_.Required(t, tk, robot_side),
                 JoinKey(tk, robot_side),
                 &m.robot_side_rotation_error_deg,
                 &m.robot_side_translation_error_mm);
      TruthError(r_.Required(t, tk, world_side),
                 JoinKey(tk, world_side),
                 &m.world_side_rotation_error_deg,
                 &m.world_side_translation_error_mm);
    }
    return m;
  }

  CornerResidual Corner(const YAML::Node& n, const std::string& k) const {
    if (!n.IsSequence() || n.size() != 7) {
      r_.Fail(n, k, "expected [sample, corner, u, v, du, dv, kept]");
    }
    CornerResidual c;
    c.sample_id = r_.String(n[0], IndexKey(k, 0));
    c.corner_id = r_.Integer(n[1], IndexKey(k, 1));
    c.u = r_.Number(n[2], IndexKey(k, 2));
    c.v = r_.Number(n[3], IndexKey(k, 3));
    c.du = r_.Number(n[4], IndexKey(k, 4));
    c.dv = r_.Number(n[5], IndexKey(k, 5));
    c.kept = r_.Bool(n[6], IndexKey(k, 6));
    return c;
  }

  MotionDiversity Motion(const YAML::Node& node,
                         const std::string& path) const {
    r_.ExpectMap(node,
                 path,
                 {"gap",
                  "rho",
                  "weakest_axis_camera",
                  "weakest_axis_share",
                  "advice",
                  "rotations"});
    MotionDiversity m;
    m.gap = Number(node, path, "gap", 0.0);
    m.rho = Number(node, path, "rho", 0.0);
    if (YamlReader::Has(node, "weakest_axis_camera")) {
      m.weakest_axis_camera = Vector3(node["weakest_axis_camera"],
                                      JoinKey(path, "weakest_axis_camera"));
    }
    m.weakest_axis_share = Number(node, path, "weakest_axis_share", 0.0);
    m.advice = String(node, path, "advice");
    ForEach(node, path, "rotations", [&](const YAML::Node& n,
                                         const std::string& k) {
      r_.ExpectMap(n, k, {"from", "to", "axis", "angle_deg"});
      MotionRotation r;
      r.from_id = String(n, k, "from");
      r.to_id = String(n, k, "to");
      if (YamlReader::Has(n, "axis")) {
        r.axis = Vector3(n["axis"], JoinKey(k, "axis"));
      }
      r.angle_deg = Number(n, k, "angle_deg", 0.0);
      m.rotations.push_back(r);
    });
    return m;
  }

  QaVerdict Qa(const YAML::Node& node, const std::string& path) const {
    r_.ExpectMap(node, path, {"pass", "summary", "checks"});
    QaVerdict q;
    q.pass = Flag(node, path, "pass", false);
    q.summary = String(node, path, "summary");
    ForEach(node, path, "checks", [&](const YAML::Node& n,
                                      const std::string& k) {
      r_.ExpectMap(n, k,
                   {"name", "value", "limit", "unit", "pass", "note",
                    "applies"});
      QaCheck c;
      c.name = r_.String(r_.Required(n, k, "name"), JoinKey(k, "name"));
      c.value = Number(n, k, "value", 0.0);
      c.limit = Number(n, k, "limit", 0.0);
      c.unit = String(n, k, "unit");
      c.pass = Flag(n, k, "pass", false);
      c.note = String(n, k, "note");
      c.applies = Flag(n, k, "applies", true);
      q.checks.push_back(c);
    });
    return q;
  }

  const YamlReader& r_;
  Setup setup_;
};

}  // namespace

ReportData ParseReportData(const YAML::Node& node,
                           const char* key,
                           Setup setup,
                           const YamlReader& reader) {
  return ReportParser(reader, setup).Parse(node, key);
}

}  // namespace internal
}  // namespace handeye
