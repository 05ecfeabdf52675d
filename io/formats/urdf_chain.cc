#include "io/formats/urdf_chain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "io/formats/atomic_file.h"
#include "io/formats/internal/urdf_diagnose.h"

namespace handeye {

namespace {

Rigid3d FromUrdfPose(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return Rigid3d(Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized(),
                 Eigen::Vector3d(pose.position.x, pose.position.y,
                                 pose.position.z));
}

// urdfdom reports its parse errors through console_bridge (to stderr);
// the caller gets one line instead.
urdf::ModelInterfaceSharedPtr ParseQuietly(const std::string& file) {
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDFFile(file);
  } catch (const std::exception&) {
    model.reset();
  }
  console_bridge::setLogLevel(level);
  return model;
}

}  // namespace

bool LoadUrdfChain(const std::string& file, const std::string& base_link,
                   const std::string& tip_link, RobotModel* model,
                   std::string* error) {
  const auto fail = [&](const std::string& what) {
    if (error != nullptr) *error = file + ": " + what;
    return false;
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    return fail("no such file (or not a regular file)");
  }
  // urdfdom says only that it failed (and may accept a NaN origin): the
  // fault, naming its joint or link, first.
  const std::string fault = internal::DiagnoseUrdf(file);
  if (!fault.empty()) return fail("not a usable URDF: " + fault);
  const urdf::ModelInterfaceSharedPtr urdf = ParseQuietly(file);
  if (urdf == nullptr) {
    return fail("not a readable URDF (missing file or malformed XML/URDF)");
  }
  for (const std::string* name : {&base_link, &tip_link}) {
    if (urdf->getLink(*name) == nullptr) {
      return fail("unknown link '" + *name + "' (the URDF has no such link)");
    }
  }
  // Walk up from the tip to the base.
  std::vector<urdf::JointConstSharedPtr> chain;
  urdf::LinkConstSharedPtr link = urdf->getLink(tip_link);
  while (link->name != base_link) {
    // A chain longer than the URDF's joints has a cycle (fuzzer finding).
    if (chain.size() > urdf->joints_.size()) {
      return fail("the chain from '" + tip_link +
                  "' upwards has a cycle: it never reaches link '" +
                  base_link + "'");
    }
    if (link->parent_joint == nullptr) {
      return fail("the chain does not connect: link '" + tip_link +
                  "' is not below link '" + base_link + "'");
    }
    chain.push_back(link->parent_joint);
    link = urdf->getLink(link->parent_joint->parent_link_name);
    if (link == nullptr) {
      return fail("the chain does not connect at joint '" +
                  chain.back()->name + "'");
    }
  }
  std::reverse(chain.begin(), chain.end());

  RobotModel out;
  out.name = urdf->getName();
  out.urdf_source = {file, base_link, tip_link};
  Rigid3d pending;  // fixed joints since the last movable one
  for (const urdf::JointConstSharedPtr& joint : chain) {
    const Rigid3d origin =
        FromUrdfPose(joint->parent_to_joint_origin_transform);
    if (joint->type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    DhJoint dh;
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        dh.type = JointType::kRevolute;
        break;
      case urdf::Joint::PRISMATIC:
        dh.type = JointType::kPrismatic;
        break;
      default:
        return fail("joint '" + joint->name +
                    "': floating and planar joints are not supported on the "
                    "chain");
    }
    const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (!(axis.norm() > 1e-9) || !axis.allFinite()) {
      return fail("joint '" + joint->name + "' has a zero axis");
    }
    if (joint->type != urdf::Joint::CONTINUOUS && joint->limits != nullptr) {
      if (!(joint->limits->lower < joint->limits->upper)) {
        return fail("joint '" + joint->name +
                    "': limits need lower < upper");
      }
      dh.has_limits = true;
      dh.lower = joint->limits->lower;
      dh.upper = joint->limits->upper;
    }
    UrdfJoint geometry;
    geometry.name = joint->name;
    geometry.fixed_before = pending;
    geometry.origin = origin;
    geometry.axis = axis.normalized();
    pending = Rigid3d();
    out.joints.push_back(dh);
    out.urdf.push_back(geometry);
  }
  if (out.urdf.empty()) {
    return fail("the chain from '" + base_link + "' to '" + tip_link +
                "' has no movable joint");
  }
  out.last_from_flange = pending;
  *model = out;
  return true;
}

bool ExportUrdf(const RobotModel& robot, const std::string& path,
                std::string* error) {
  const std::string& source = robot.urdf_source.file;
  const auto fail = [&](const std::string& what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (!robot.IsUrdf()) return fail(path + ": the robot is not a URDF chain");
  // The source file as it is (links, meshes, other joints untouched); only
  // the chain's joint origins are rewritten, to full double precision.
  tinyxml2::XMLDocument document;
  if (document.LoadFile(source.c_str()) != tinyxml2::XML_SUCCESS) {
    return fail(source + ": not a readable URDF");
  }
  tinyxml2::XMLElement* root = document.FirstChildElement("robot");
  if (root == nullptr) return fail(source + ": no <robot> element");
  for (int i = 0; i < robot.NumJoints(); ++i) {
    const UrdfJoint& geometry = robot.urdf[i];
    tinyxml2::XMLElement* joint = root->FirstChildElement("joint");
    while (joint != nullptr &&
           geometry.name != (joint->Attribute("name") != nullptr
                                 ? joint->Attribute("name")
                                 : "")) {
      joint = joint->NextSiblingElement("joint");
    }
    if (joint == nullptr) {
      return fail(source + ": unknown joint '" + geometry.name + "'");
    }
    // Motion(q + theta) = Motion(theta) * Motion(q) about a fixed axis.
    const double theta = robot.joints[i].theta;
    Rigid3d zero;
    if (robot.joints[i].type == JointType::kPrismatic) {
      zero.translation = geometry.axis * theta;
    } else {
      zero.rotation =
          Eigen::Quaterniond(Eigen::AngleAxisd(theta, geometry.axis));
    }
    const Rigid3d origin = geometry.origin * zero;
    // URDF rpy: R = RotZ(yaw) RotY(pitch) RotX(roll).
    const Eigen::Vector3d ypr = origin.RotationMatrix().eulerAngles(2, 1, 0);
    char xyz[96], rpy[96];
    std::snprintf(xyz, sizeof(xyz), "%.17g %.17g %.17g",
                  origin.translation.x(), origin.translation.y(),
                  origin.translation.z());
    std::snprintf(rpy, sizeof(rpy), "%.17g %.17g %.17g", ypr[2], ypr[1],
                  ypr[0]);
    tinyxml2::XMLElement* element = joint->FirstChildElement("origin");
    if (element == nullptr) {
      element = document.NewElement("origin");
      joint->InsertFirstChild(element);
    }
    element->SetAttribute("xyz", xyz);
    element->SetAttribute("rpy", rpy);
  }
  tinyxml2::XMLPrinter printer;
  document.Print(&printer);
  return WriteFileAtomically(path, printer.CStr(), error);
}

}  // namespace handeye
