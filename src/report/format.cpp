#include <reuleaux/report/format.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sys/stat.h>
#include <sstream>
#include <stdexcept>

namespace reuleaux::report {

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

std::string fmt(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

std::string unit_name(const std::optional<double>& unit_in_metres) {
  if (!unit_in_metres) return "file units";
  const double u = *unit_in_metres;
  if (std::abs(u - 1e-3) < 1e-12) return "mm";
  if (std::abs(u - 1e-2) < 1e-12) return "cm";
  if (std::abs(u - 1) < 1e-12) return "m";
  if (std::abs(u - 0.0254) < 1e-12) return "in";
  return fmt("units of %g m", u);
}

nlohmann::json vec6(const Twist<double>& s) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) a.push_back(s.coeffs(i));
  return a;
}

}  // namespace reuleaux::report
