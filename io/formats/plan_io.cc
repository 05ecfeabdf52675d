#include "io/formats/plan_io.h"

#include "io/formats/atomic_file.h"
#include "io/formats/internal/yaml_reader.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {

namespace {

using internal::FormatNumber;
using internal::QuoteString;
using internal::YamlReader;

std::string SigmasFlow(const PlanFileSigmas& s) {
  return "max_rotation_std_deg: " + FormatNumber(s.max_rotation_std_deg) +
         ", max_translation_std_mm: " + FormatNumber(s.max_translation_std_mm);
}

PlanFileSigmas ReadSigmas(const YamlReader& reader, const YAML::Node& node,
                          const std::string& key) {
  PlanFileSigmas s;
  s.max_rotation_std_deg = reader.Number(
      reader.Required(node, key, "max_rotation_std_deg"),
      internal::JoinKey(key, "max_rotation_std_deg"));
  s.max_translation_std_mm = reader.Number(
      reader.Required(node, key, "max_translation_std_mm"),
      internal::JoinKey(key, "max_translation_std_mm"));
  return s;
}

void ParsePlan(const YamlReader& reader, const YAML::Node& root,
               PlanFile* plan) {
  if (!root.IsMap()) {
    reader.Fail(root, "", "not a plan: expected 'format: " +
                              std::string(kPlanFormat) + "'");
  }
  const std::string format =
      reader.String(reader.Required(root, "", "format"), "format");
  if (format != kPlanFormat) {
    reader.Fail(root["format"], "format",
                "expected '" + std::string(kPlanFormat) + "', got '" +
                    format + "'");
  }
  reader.ExpectMap(root, "",
                   {"format", "dataset", "criterion", "candidates", "count",
                    "current", "selected", "skipped", "notes"});
  const YAML::Node dataset = reader.Required(root, "", "dataset");
  reader.ExpectMap(dataset, "dataset", {"path", "sha256"});
  plan->dataset_path =
      reader.String(reader.Required(dataset, "dataset", "path"),
                    "dataset.path");
  if (YamlReader::Has(dataset, "sha256")) {
    plan->dataset_sha256 = reader.String(dataset["sha256"], "dataset.sha256");
  }
  plan->criterion =
      reader.String(reader.Required(root, "", "criterion"), "criterion");
  if (YamlReader::Has(root, "candidates")) {
    plan->candidates = reader.String(root["candidates"], "candidates");
  }
  if (YamlReader::Has(root, "count")) {
    plan->count = reader.Integer(root["count"], "count");
  }
  plan->current =
      ReadSigmas(reader, reader.Required(root, "", "current"), "current");
  const YAML::Node selected = root["selected"];
  if (selected && !selected.IsNull()) {
    if (!selected.IsSequence()) {
      reader.Fail(selected, "selected", "expected a list");
    }
    for (const YAML::Node& item : selected) {
      reader.ExpectMap(item, "selected",
                       {"id", "max_rotation_std_deg",
                        "max_translation_std_mm", "corners",
                        "base_from_flange", "joints"});
      PlanFileView view;
      view.id = reader.String(reader.Required(item, "selected", "id"),
                              "selected.id");
      view.sigmas = ReadSigmas(reader, item, "selected");
      if (YamlReader::Has(item, "corners")) {
        view.corners = reader.Integer(item["corners"], "selected.corners");
      }
      if (YamlReader::Has(item, "base_from_flange")) {
        view.base_from_flange = reader.Pose(item["base_from_flange"],
                                            "selected.base_from_flange");
      }
      if (YamlReader::Has(item, "joints")) {
        view.joints = reader.Numbers(item["joints"], "selected.joints");
      }
      plan->selected.push_back(std::move(view));
    }
  }
  const YAML::Node skipped = root["skipped"];
  if (skipped && !skipped.IsNull()) {
    if (!skipped.IsSequence()) {
      reader.Fail(skipped, "skipped", "expected a list");
    }
    for (const YAML::Node& item : skipped) {
      reader.ExpectMap(item, "skipped", {"id", "reason"});
      plan->skipped.push_back(
          {reader.String(reader.Required(item, "skipped", "id"), "skipped.id"),
           reader.String(reader.Required(item, "skipped", "reason"),
                         "skipped.reason")});
    }
  }
  const YAML::Node notes = root["notes"];
  if (notes && !notes.IsNull()) {
    if (!notes.IsSequence()) reader.Fail(notes, "notes", "expected a list");
    for (const YAML::Node& item : notes) {
      plan->notes.push_back(reader.String(item, "notes"));
    }
  }
}

}  // namespace

std::string PlanToYaml(const PlanFile& plan) {
  internal::YamlWriter w;
  w.Comment(
      "handeye plan: the robot poses to add next, in order. Each selected\n"
      "view lists the largest standard deviation of any rotation (deg) and\n"
      "translation (mm) component of the two unknowns predicted after\n"
      "adding it and all before it. Poses base_from_flange and joints in SI\n"
      "(metres, radians).");
  w.Field("format", kPlanFormat);
  std::string dataset = "{path: " + QuoteString(plan.dataset_path);
  if (!plan.dataset_sha256.empty()) {
    dataset += ", sha256: " + QuoteString(plan.dataset_sha256);
  }
  w.Field("dataset", dataset + "}");
  w.Field("criterion", QuoteString(plan.criterion));
  w.Field("candidates", QuoteString(plan.candidates));
  w.Field("count", std::to_string(plan.count));
  w.Field("current", "{" + SigmasFlow(plan.current) + "}");
  if (plan.selected.empty()) {
    w.Field("selected", "[]");
  } else {
    w.Open("selected");
    for (const PlanFileView& v : plan.selected) {
      std::string item = "{id: " + QuoteString(v.id) + ", " +
                         SigmasFlow(v.sigmas) +
                         ", corners: " + std::to_string(v.corners);
      if (v.base_from_flange.has_value()) {
        item +=
            ", base_from_flange: " + internal::PoseFlow(*v.base_from_flange);
      }
      if (v.joints.has_value()) {
        item += ", joints: " + internal::FormatNumbers(*v.joints);
      }
      w.Item(item + "}");
    }
    w.Close();
  }
  if (plan.skipped.empty()) {
    w.Field("skipped", "[]");
  } else {
    w.Open("skipped");
    for (const PlanFileSkipped& s : plan.skipped) {
      w.Item("{id: " + QuoteString(s.id) +
             ", reason: " + QuoteString(s.reason) + "}");
    }
    w.Close();
  }
  if (plan.notes.empty()) {
    w.Field("notes", "[]");
  } else {
    w.Open("notes");
    for (const std::string& note : plan.notes) w.Item(QuoteString(note));
    w.Close();
  }
  return w.Text();
}

bool WritePlan(const PlanFile& plan, const std::string& path,
               std::string* error) {
  return WriteFileAtomically(path, PlanToYaml(plan), error);
}

bool ReadPlan(const std::string& path, PlanFile* plan,
              std::vector<std::string>* warnings, std::string* error) {
  *plan = PlanFile();
  return internal::CatchInputErrors(path, error, [&] {
    YamlReader reader(path, warnings);
    reader.set_allow_nonfinite(true);
    ParsePlan(reader, internal::LoadYaml(internal::ReadWholeFile(path), path),
              plan);
  });
}

}  // namespace handeye
