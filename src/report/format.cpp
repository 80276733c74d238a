#include <reuleaux/report/format.hpp>

#include <cctype>
#include <cstdio>
#include <sys/stat.h>
#include <sstream>
#include <stdexcept>

namespace reuleaux::report {

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json vec6(const Twist<double>& s) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) a.push_back(s.coeffs(i));
  return a;
}

}  // namespace reuleaux::report
