// Small pieces of every report: JSON of vectors and twists and lower-pair parameters under the
// schema's names (schema.hpp: JSON that never throws on bytes, file identities, the summary).
#pragma once

#include <reuleaux/lie/se3.hpp>
#include <reuleaux/report/schema.hpp>
#include <reuleaux/symmetry/classify.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace reuleaux::report {

nlohmann::json vec(const Eigen::Vector3d& v);
/// One number through a printf format ("%.4g").
std::string fmt(const char* format, double x);
/// "mm", "cm", "m", "in", "units of … m", or "file units" when the file does not say.
std::string unit_name(const std::optional<double>& unit_in_metres);
nlohmann::json vec6(const Twist<double>& s);  ///< (ω, v)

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

}  // namespace reuleaux::report
