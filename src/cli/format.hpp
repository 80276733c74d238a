// Small pieces shared by the commands: JSON of vectors and twists, readable vectors, and
// comma-separated number lists from the command line.
#pragma once

#include <reuleaux/se3.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

nlohmann::json vec(const Eigen::Vector3d& v);
nlohmann::json vec6(const Twist<double>& s);  ///< (ω, v)
std::string fv(const Eigen::Vector3d& v);     ///< "(x, y, z)", 6 significant digits

/// "1, 2.5,3" → {1, 2.5, 3}; throws std::invalid_argument naming `what` on a bad item.
std::vector<double> numbers(const std::string& s, const std::string& what);

}  // namespace reuleaux::cli
