// ReadWholeFile and CheckYamlSize (yaml_reader.h): an input file is read
// only when it is a regular file within kMaxInputFileBytes, and its YAML node
// tree is built only when an event pass (no tree, constant memory) has
// counted at most kMaxYamlNodes nodes.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <sstream>

#include "core/limits.h"
#include "io/formats/input_file.h"
#include "io/formats/internal/yaml_reader.h"

namespace handeye {
namespace internal {
namespace {

struct TooManyNodes {
  int line = 0;
};

class NodeCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Count(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Count(mark);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Count(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&,
                       YAML::anchor_t, YAML::EmitterStyle::value) override {
    Count(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Count(mark);
  }
  void OnMapEnd() override {}

 private:
  void Count(const YAML::Mark& mark) {
    if (++nodes_ > kMaxYamlNodes) throw TooManyNodes{mark.line + 1};
  }
  std::int64_t nodes_ = 0;
};

}  // namespace

std::string ReadWholeFile(const std::string& path) {
  std::string text, error;
  if (!ReadInputFile(path, kMaxInputFileBytes, &text, &error)) {
    throw YamlInputError{error};
  }
  return text;
}

void CheckYamlSize(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  NodeCounter counter;
  try {
    // The first document is what LoadYaml reads.
    parser.HandleNextDocument(counter);
  } catch (const TooManyNodes& e) {
    throw YamlInputError{file + ":" + std::to_string(e.line) +
                         ": more than " + std::to_string(kMaxYamlNodes) +
                         " YAML nodes (the bound of an input file)"};
  }
}

}  // namespace internal
}  // namespace handeye
