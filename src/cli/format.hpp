// Small pieces shared by the commands: JSON of vectors and twists, readable vectors, and
// comma-separated number lists from the command line.
#pragma once

#include <reuleaux/se3.hpp>
#include <reuleaux/symmetry.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

nlohmann::json vec(const Eigen::Vector3d& v);
nlohmann::json vec6(const Twist<double>& s);  ///< (ω, v)
std::string fv(const Eigen::Vector3d& v);     ///< "(x, y, z)", 6 significant digits

/// The parameters of a lower pair under the names of schema reuleaux/analysis-1, which
/// meshes/labels.json shares: for a Symmetry found and for a shapes::Truth, which name them alike.
template <class Parameters>
void put_pair_parameters(nlohmann::json& j, LowerPair pair, const Parameters& s) {
  switch (pair) {
    case LowerPair::revolute:
    case LowerPair::helical:
    case LowerPair::cylindrical:
      j["axis"] = {{"point", vec(s.axis_point)}, {"direction", vec(s.axis_direction)}};
      if (pair == LowerPair::helical) j["pitch"] = s.pitch;
      if (pair == LowerPair::cylindrical) j["radius"] = s.radius;
      break;
    case LowerPair::prismatic: j["direction"] = vec(s.direction); break;
    case LowerPair::spherical: j["center"] = vec(s.center), j["radius"] = s.radius; break;
    case LowerPair::planar: j["normal"] = vec(s.normal), j["point"] = vec(s.point); break;
    default: break;
  }
}

/// "1, 2.5,3" → {1, 2.5, 3}; throws std::invalid_argument naming `what` on a bad item.
std::vector<double> numbers(const std::string& s, const std::string& what);

}  // namespace reuleaux::cli
