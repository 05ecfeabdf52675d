#include "io/import/internal/import_xml.h"

#include <tinyxml2.h>

#include "io/import/internal/import_util.h"

namespace handeye {
namespace internal {
namespace {

// What went wrong, in words, for the errors a hand-edited file can have.
std::string Describe(tinyxml2::XMLError id) {
  switch (id) {
    case tinyxml2::XML_ERROR_PARSING_ELEMENT:
      return "malformed element";
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE:
      return "malformed attribute";
    case tinyxml2::XML_ERROR_PARSING_TEXT:
      return "malformed text (a stray '<' or '&'?)";
    case tinyxml2::XML_ERROR_PARSING_CDATA:
      return "unterminated CDATA section";
    case tinyxml2::XML_ERROR_PARSING_COMMENT:
      return "unterminated comment";
    case tinyxml2::XML_ERROR_PARSING_DECLARATION:
      return "malformed declaration";
    case tinyxml2::XML_ERROR_PARSING_UNKNOWN:
      return "malformed <! ... > construct";
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
      return "no root element";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT:
      return "closing tag does not match the open element";
    case tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED:
      return "elements nested too deeply";
    default:
      return tinyxml2::XMLDocument::ErrorIDToName(id);
  }
}

void Convert(const tinyxml2::XMLElement& from, XmlElement* to) {
  to->name = from.Name();
  to->line = from.GetLineNum();
  std::string text;
  for (const tinyxml2::XMLNode* node = from.FirstChild(); node != nullptr;
       node = node->NextSibling()) {
    if (const tinyxml2::XMLElement* child = node->ToElement()) {
      to->children.emplace_back();
      Convert(*child, &to->children.back());
    } else if (const tinyxml2::XMLText* data = node->ToText()) {
      text += data->Value();
    }
  }
  to->text = Trim(text);
}

}  // namespace

const XmlElement* XmlElement::Child(const std::string& child_name) const {
  for (const XmlElement& child : children) {
    if (child.name == child_name) return &child;
  }
  return nullptr;
}

std::vector<const XmlElement*> XmlElement::Children(
    const std::string& child_name) const {
  std::vector<const XmlElement*> out;
  for (const XmlElement& child : children) {
    if (child.name == child_name) out.push_back(&child);
  }
  return out;
}

bool ParseXml(const std::string& file,
              const std::string& text,
              XmlElement* root,
              std::string* error) {
  *root = XmlElement();
  tinyxml2::XMLDocument document;
  const tinyxml2::XMLError status = document.Parse(text.data(), text.size());
  if (status != tinyxml2::XML_SUCCESS) {
    *error = Where(file, document.ErrorLineNum()) +
             ": XML error: " + Describe(status);
    return false;
  }
  const tinyxml2::XMLElement* top = document.RootElement();
  if (top == nullptr) {
    *error = file + ": XML error: no root element";
    return false;
  }
  Convert(*top, root);
  return true;
}

}  // namespace internal
}  // namespace handeye
