// Header-only Lie core: exp and log round trip of a screw motion.
#include <reuleaux/lie.hpp>

#include <cstdio>

int main() {
  using namespace reuleaux;
  const Twist<double> s(Eigen::Vector3d(0, 0, 1.5), Eigen::Vector3d(0.2, -0.1, 0.3));
  const double err = (log(exp(s)).coeffs - s.coeffs).norm();
  std::printf("log(exp(s)) - s: %.3g\n", err);
  return err < 1e-12 ? 0 : 1;
}
