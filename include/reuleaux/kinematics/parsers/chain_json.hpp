// The JSON chain: a small description of a serial chain that can also say helical joints, which
// URDF cannot. Read and written here only.
#pragma once

#include <reuleaux/io/errors.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include <string>

namespace reuleaux::parsers {

/// A JSON chain:
///   {"joints": [{"name": "j1", "type": "revolute" | "continuous" | "prismatic" | "helical",
///                "axis": [x, y, z], "point": [x, y, z], "pitch": p (helical, per full turn),
///                "lower": l, "upper": u}, ...],
///    "tool": {"position": [x, y, z], "quaternion": [w, x, y, z]}}
/// all in the base frame at the zero configuration. Throws io::LoadError.
Chain read_chain_json(const std::string& path);

/// The chain in that format (read_chain_json reads it back to the same screws, limits and tool);
/// `about` is written as the "_about" note.
std::string chain_json(const Chain& chain, const std::string& about);

}  // namespace reuleaux::parsers
