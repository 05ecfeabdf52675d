// The `next_views:` key of result.yaml's report section
// (io/formats/report_data_io.h): the poses the plan suggests collecting
// when the QA verdict fails on a standard deviation.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/formats/internal/yaml_reader.h"
#include "io/formats/internal/yaml_writer.h"
#include "io/formats/report_data_io.h"

namespace handeye {
namespace internal {

void WriteNextViews(const NextViews& next, YamlWriter* w) {
  if (!next.present) return;
  w->Comment("the poses that would most reduce the largest std, in the "
             "order to collect them; each row's stds are predicted after "
             "adding it and the rows above (deg, mm); poses and joints SI");
  w->Open("next_views");
  w->Field("current", "{max_rotation_std_deg: " +
                          FormatNumber(next.current_max_rotation_std_deg) +
                          ", max_translation_std_mm: " +
                          FormatNumber(next.current_max_translation_std_mm) +
                          "}");
  w->Field("candidates", QuoteString(next.candidates));
  if (!next.views.empty()) {
    w->Open("views");
    for (const SuggestedView& v : next.views) {
      std::string row =
          "{id: " + QuoteString(v.id) +
          ", max_rotation_std_deg: " + FormatNumber(v.max_rotation_std_deg) +
          ", max_translation_std_mm: " +
          FormatNumber(v.max_translation_std_mm) +
          ", corners: " + std::to_string(v.corners) +
          ", base_from_flange: " + PoseFlow(v.base_from_flange);
      if (!v.joints.empty()) row += ", joints: " + FormatNumbers(v.joints);
      w->Item(row + "}");
    }
    w->Close();
  }
  if (!next.notes.empty()) {
    w->Open("notes");
    for (const std::string& note : next.notes) w->Item(QuoteString(note));
    w->Close();
  }
  w->Close();
}

NextViews ParseNextViews(const YAML::Node& node, const std::string& path,
                         const YamlReader& r) {
  r.ExpectMap(node, path, {"current", "candidates", "views", "notes"});
  NextViews next;
  next.present = true;
  const std::string ck = JoinKey(path, "current");
  const YAML::Node current = r.Required(node, path, "current");
  r.ExpectMap(current, ck,
              {"max_rotation_std_deg", "max_translation_std_mm"});
  next.current_max_rotation_std_deg =
      r.Number(r.Required(current, ck, "max_rotation_std_deg"),
               JoinKey(ck, "max_rotation_std_deg"));
  next.current_max_translation_std_mm =
      r.Number(r.Required(current, ck, "max_translation_std_mm"),
               JoinKey(ck, "max_translation_std_mm"));
  if (YamlReader::Has(node, "candidates")) {
    next.candidates =
        r.String(node["candidates"], JoinKey(path, "candidates"));
  }
  if (YamlReader::Has(node, "views")) {
    const YAML::Node list = node["views"];
    const std::string lk = JoinKey(path, "views");
    if (!list.IsSequence()) r.Fail(list, lk, "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node n = list[i];
      const std::string k = lk + "[" + std::to_string(i) + "]";
      r.ExpectMap(n, k,
                  {"id", "max_rotation_std_deg", "max_translation_std_mm",
                   "corners", "base_from_flange", "joints"});
      SuggestedView v;
      v.id = r.String(r.Required(n, k, "id"), JoinKey(k, "id"));
      v.max_rotation_std_deg =
          r.Number(r.Required(n, k, "max_rotation_std_deg"),
                   JoinKey(k, "max_rotation_std_deg"));
      v.max_translation_std_mm =
          r.Number(r.Required(n, k, "max_translation_std_mm"),
                   JoinKey(k, "max_translation_std_mm"));
      if (YamlReader::Has(n, "corners")) {
        v.corners = r.Integer(n["corners"], JoinKey(k, "corners"));
      }
      v.base_from_flange = r.Pose(r.Required(n, k, "base_from_flange"),
                                  JoinKey(k, "base_from_flange"));
      if (YamlReader::Has(n, "joints")) {
        v.joints = r.Numbers(n["joints"], JoinKey(k, "joints"));
      }
      next.views.push_back(v);
    }
  }
  if (YamlReader::Has(node, "notes")) {
    const YAML::Node list = node["notes"];
    const std::string lk = JoinKey(path, "notes");
    if (!list.IsSequence()) r.Fail(list, lk, "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      next.notes.push_back(
          r.String(list[i], lk + "[" + std::to_string(i) + "]"));
    }
  }
  return next;
}

}  // namespace internal
}  // namespace handeye
