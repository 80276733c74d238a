// Robots for the kinematics, read by file extension: URDF (urdf.hpp) or the JSON chain
// (chain_json.hpp). Pinocchio keeps its parsers apart from its algorithms in the same way.
#pragma once

#include <reuleaux/kinematics/parsers/chain_json.hpp>
#include <reuleaux/kinematics/parsers/urdf.hpp>

#include <string>

namespace reuleaux::parsers {

/// By extension: .urdf (or .xml) → read_urdf, .json → read_chain_json. Throws io::LoadError.
Chain read_robot(const std::string& path, const std::string& base = "", const std::string& tip = "");

}  // namespace reuleaux::parsers
