// URDF: read through urdfdom (robot_urdf.cpp is the only file that includes it) into a serial
// chain, and written from a plain description of links and joints.
#pragma once

#include <reuleaux/io/errors.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include <optional>
#include <string>
#include <vector>

namespace reuleaux::parsers {

/// The serial chain from link `base` to link `tip` of a URDF: revolute, continuous and prismatic
/// joints become screws in the base frame at the zero configuration, fixed joints are folded into
/// the next transforms, and the tip link's frame at zero is the home pose. Empty names mean the
/// root link and the one leaf (it is an error to leave `tip` empty when there are several: the
/// message names the leaves' count and asks for the tip). Throws io::LoadError.
Chain read_urdf(const std::string& path, const std::string& base = "", const std::string& tip = "");

/// A link: its name and, optionally, a mesh drawn at `mesh_origin` in the link's frame.
struct UrdfLink {
  std::string name;
  std::string mesh;  ///< a file name; empty: a massless link without a visual
  Eigen::Vector3d mesh_origin = Eigen::Vector3d::Zero();
};

/// A joint: URDF's type ("revolute", "continuous", "prismatic", "fixed"), its links, its origin in
/// the parent's frame (no rotation), its axis in that frame, its limits when it has them, and a
/// comment written on the line before it.
struct UrdfJoint {
  std::string name, type, parent, child;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  std::optional<std::pair<double, double>> limits;  ///< infinite ends are written as ±10⁶
  std::string comment;
};

struct UrdfModel {
  std::string name = "robot";
  std::string comment;  ///< written after the XML declaration
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;
};

/// The model as URDF text (12 significant digits), links first.
std::string urdf_xml(const UrdfModel& model);

}  // namespace reuleaux::parsers
