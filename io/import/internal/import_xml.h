// XML for the importers (ViSP's vpXmlParserCamera files), read with
// tinyxml2 and handed over as a small tree of elements with their line
// numbers, so that the importers' messages can name file and line.
// Internal to io/import.
#ifndef HANDEYE_IO_IMPORT_INTERNAL_IMPORT_XML_H_
#define HANDEYE_IO_IMPORT_INTERNAL_IMPORT_XML_H_

#include <string>
#include <vector>

namespace handeye {
namespace internal {

// One element: its name, its character data and its child elements.
// Attributes are not kept (ViSP's camera files have none that matter).
struct XmlElement {
  std::string name;
  std::string text;  // the element's own character data (CDATA too), trimmed
  int line = 0;      // 1-based line of the start tag
  std::vector<XmlElement> children;

  // First child with the name, or nullptr.
  const XmlElement* Child(const std::string& child_name) const;
  std::vector<const XmlElement*> Children(const std::string& child_name) const;
};

// Parses the XML document `text` read from `file` into its root element.
// On failure `error` is one line "file:line: XML error: what".
bool ParseXml(const std::string& file,
              const std::string& text,
              XmlElement* root,
              std::string* error);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_IMPORT_XML_H_
