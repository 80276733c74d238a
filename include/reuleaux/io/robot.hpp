// Robots for the kinematics: URDF through urdfdom (src/adapters/urdf_chain.cpp only) and a
// small JSON chain description that can also say helical joints, which URDF cannot.
#pragma once

#include <reuleaux/io/errors.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include <string>

namespace reuleaux::io {

/// The serial chain from link `base` to link `tip` of a URDF: revolute, continuous and prismatic
/// joints become screws in the base frame at the zero configuration, fixed joints are folded into
/// the next transforms, and the tip link's frame at zero is the home pose. Empty names mean the
/// root link and the one leaf (it is an error to leave `tip` empty when there are several).
/// Throws LoadError.
Chain read_urdf(const std::string& path, const std::string& base = "", const std::string& tip = "");

/// A JSON chain:
///   {"joints": [{"name": "j1", "type": "revolute" | "continuous" | "prismatic" | "helical",
///                "axis": [x, y, z], "point": [x, y, z], "pitch": p (helical, per full turn),
///                "lower": l, "upper": u}, ...],
///    "tool": {"position": [x, y, z], "quaternion": [w, x, y, z]}}
/// all in the base frame at the zero configuration. Throws LoadError.
Chain read_chain_json(const std::string& path);

/// By extension: .urdf (or .xml) → read_urdf, .json → read_chain_json.
Chain read_robot(const std::string& path, const std::string& base = "", const std::string& tip = "");

}  // namespace reuleaux::io
