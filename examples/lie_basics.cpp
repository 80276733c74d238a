// Lie basics: a screw motion from a twist, back by the logarithm, and the adjoint that carries a
// twist from one frame to another (g e^{s} g⁻¹ = e^{Ad_g s}).
#include <reuleaux/lie.hpp>

#include <cmath>
#include <cstdio>

int main() {
  using namespace reuleaux;
  // A right-handed screw about the z axis through (1, 0, 0), pitch 0.2 per turn (v = u × ω + p/2π ω).
  const Eigen::Vector3d w(0, 0, 1), u(1, 0, 0);
  const Twist<double> s(w, u.cross(w) + 0.2 / (2 * M_PI) * w);
  const SE3<double> g = exp(Twist<double>(0.5 * s.coeffs));
  std::printf("half a radian of it moves the origin to %s\n", format_vector(g.t).c_str());
  std::printf("log(exp(s)) - s = %.2g\n", (log(exp(s)).coeffs - s.coeffs).norm());
  const SE3<double> h = exp(Twist<double>(Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(1, 2, 3)));
  const double conj = (h * exp(s) * h.inverse()).matrix().isApprox(exp(transform(h, s)).matrix(), 1e-12) ? 1 : 0;
  std::printf("h e^s h^-1 = e^(Ad_h s): %s\n", conj ? "yes" : "no");
  std::printf("the screw: %s\n", describe(s).c_str());
  return conj ? 0 : 1;
}
