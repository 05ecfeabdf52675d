#include "io/formats/internal/urdf_diagnose.h"

#include <tinyxml2.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

namespace handeye {
namespace internal {
namespace {

using tinyxml2::XMLElement;

std::string NameOf(const XMLElement* e) {
  const char* name = e->Attribute("name");
  return name != nullptr ? name : "";
}

// Three finite numbers separated by spaces.
bool FiniteTriple(const char* text) {
  if (text == nullptr) return true;  // absent: URDF's default (zeros)
  std::istringstream in(text);
  std::string field;
  int count = 0;
  while (in >> field) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (end == field.c_str() || *end != '\0' || !std::isfinite(v)) {
      return false;
    }
    ++count;
  }
  return count == 3;
}

std::string CheckJoint(const XMLElement* joint,
                       const std::set<std::string>& links) {
  const std::string where = "joint '" + NameOf(joint) + "': ";
  static const std::set<std::string> kTypes = {
      "revolute", "continuous", "prismatic", "fixed", "floating", "planar"};
  const char* type = joint->Attribute("type");
  if (type == nullptr || kTypes.count(type) == 0) {
    return where + "type '" + (type != nullptr ? type : "") +
           "' is not a URDF joint type";
  }
  for (const char* side : {"parent", "child"}) {
    const XMLElement* e = joint->FirstChildElement(side);
    const char* link = e != nullptr ? e->Attribute("link") : nullptr;
    if (link == nullptr) return where + "no <" + side + " link=\"...\"/>";
    if (links.count(link) == 0) {
      return where + side + " link '" + link + "' is not a link of the URDF";
    }
  }
  const XMLElement* origin = joint->FirstChildElement("origin");
  for (const char* attribute : {"xyz", "rpy"}) {
    const char* text =
        origin != nullptr ? origin->Attribute(attribute) : nullptr;
    if (!FiniteTriple(text)) {
      return where + "origin " + attribute + " '" + text +
             "': expected 3 finite numbers";
    }
  }
  const XMLElement* axis = joint->FirstChildElement("axis");
  const char* axis_xyz = axis != nullptr ? axis->Attribute("xyz") : nullptr;
  if (!FiniteTriple(axis_xyz)) {
    return where + "axis xyz '" + axis_xyz + "': expected 3 finite numbers";
  }
  const XMLElement* limit = joint->FirstChildElement("limit");
  for (const char* attribute : {"lower", "upper", "effort", "velocity"}) {
    double v = 0.0;
    if (limit != nullptr && limit->Attribute(attribute) != nullptr &&
        (limit->QueryDoubleAttribute(attribute, &v) != tinyxml2::XML_SUCCESS ||
         !std::isfinite(v))) {
      return where + "limit " + attribute + " '" +
             limit->Attribute(attribute) + "': expected a finite number";
    }
  }
  return "";
}

// A URDF is a tree: walking up from any link reaches a root. A cycle
// (which urdfdom's parser accepts, and then leaks) is named by a link on it.
std::string CycleFault(const std::map<std::string, std::string>& parent_of) {
  std::set<std::string> reaches_root;
  for (const auto& entry : parent_of) {
    std::set<std::string> path;
    std::string link = entry.first;
    while (reaches_root.count(link) == 0) {
      if (!path.insert(link).second) {
        return "the joints form a cycle through link '" + link +
               "' (a URDF is a tree)";
      }
      const auto up = parent_of.find(link);
      if (up == parent_of.end()) break;  // a root
      link = up->second;
    }
    reaches_root.insert(path.begin(), path.end());
  }
  return "";
}

}  // namespace

std::string DiagnoseUrdf(const std::string& file) {
  tinyxml2::XMLDocument document;
  if (document.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    return std::string("malformed XML: ") +
           (document.ErrorStr() != nullptr ? document.ErrorStr() : "?");
  }
  const XMLElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) return "no <robot> element at the top level";
  std::set<std::string> links, joints;
  for (const XMLElement* link = robot->FirstChildElement("link");
       link != nullptr; link = link->NextSiblingElement("link")) {
    const std::string name = NameOf(link);
    if (name.empty()) return "a <link> without a name";
    if (!links.insert(name).second) return "link '" + name + "' given twice";
  }
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (const XMLElement* joint = robot->FirstChildElement("joint");
       joint != nullptr; joint = joint->NextSiblingElement("joint")) {
    const std::string name = NameOf(joint);
    if (name.empty()) return "a <joint> without a name";
    if (!joints.insert(name).second) return "joint '" + name + "' given twice";
    const std::string fault = CheckJoint(joint, links);
    if (!fault.empty()) return fault;
    const std::string child =
        joint->FirstChildElement("child")->Attribute("link");
    if (!parent_of.emplace(child,
                           joint->FirstChildElement("parent")->Attribute("link"))
             .second) {
      return "joint '" + name + "': link '" + child +
             "' is already the child of another joint";
    }
  }
  return CycleFault(parent_of);
}

}  // namespace internal
}  // namespace handeye
