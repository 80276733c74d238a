// One generic test of every Lie group of the core against finite differences and identities, as
// manif and Sophus keep theirs: SO(3) and SE(3) through one traits type each, the same checks.
#include <catch2/catch.hpp>

#include <reuleaux/lie/se3.hpp>
#include <reuleaux/lie/so3.hpp>

#include <random>

using namespace reuleaux;

namespace {

/// SO(3): tangent ω ∈ R³, matrices 3 × 3, Ad(R) = R.
struct SO3Group {
  static constexpr int tangent = 3;
  using Tangent = Eigen::Matrix<double, 3, 1>;
  using Element = SO3<double>;
  using Matrix = Eigen::Matrix3d;
  static Element exp(const Tangent& x) { return reuleaux::exp(x); }
  static Tangent log(const Element& g) { return reuleaux::log(g); }
  static Matrix matrix(const Element& g) { return g.R; }
  static Matrix hat(const Tangent& x) { return reuleaux::hat(x); }
  static Eigen::Matrix3d adjoint(const Element& g) { return g.R; }
};

/// SE(3): tangent (ω, v) ∈ R⁶, matrices 4 × 4, Ad(g) = [[R, 0], [[t]× R, R]].
struct SE3Group {
  static constexpr int tangent = 6;
  using Tangent = Eigen::Matrix<double, 6, 1>;
  using Element = SE3<double>;
  using Matrix = Eigen::Matrix4d;
  static Element exp(const Tangent& x) { return reuleaux::exp(Twist<double>(x)); }
  static Tangent log(const Element& g) { return reuleaux::log(g).coeffs; }
  static Matrix matrix(const Element& g) { return g.matrix(); }
  static Matrix hat(const Tangent& x) { return reuleaux::hat(Twist<double>(x)); }
  static Eigen::Matrix<double, 6, 6> adjoint(const Element& g) { return Ad(g); }
};

}  // namespace

TEMPLATE_TEST_CASE("every Lie group: exp and log invert, exp differentiates to hat, Ad conjugates, by finite differences", "[lie][groups]", SO3Group,
                   SE3Group) {
  using G = TestType;
  using T = typename G::Tangent;
  std::mt19937 rng(11);
  std::normal_distribution<double> n;
  auto random_tangent = [&](double size) {
    T x;
    for (int i = 0; i < G::tangent; ++i) x(i) = size * n(rng);
    return x;
  };
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const T x = random_tangent(0.8), y = random_tangent(0.8);
    const auto g = G::exp(x);
    // exp and log invert (angles below π).
    CHECK((G::log(g) - x).norm() < 1e-12 * (1 + x.norm()));
    // The one-parameter subgroup t ↦ exp(t y) has derivative hat(y) exp(t y) everywhere: at t = 1
    // by central differences.
    const typename G::Matrix fd = (G::matrix(G::exp(T((1 + h) * y))) - G::matrix(G::exp(T((1 - h) * y)))) / (2 * h);
    CHECK((fd - G::hat(y) * G::matrix(G::exp(y))).norm() < 1e-7 * (1 + y.squaredNorm()));
    // Ad(g) y is the derivative of g exp(t y) g⁻¹ at t = 0, and hat(Ad(g) y) = g hat(y) g⁻¹.
    const typename G::Matrix conj = (G::matrix(g * G::exp(T(h * y)) * g.inverse()) - G::matrix(g * G::exp(T(-h * y)) * g.inverse())) / (2 * h);
    const T ad_y = G::adjoint(g) * y;
    CHECK((conj - G::hat(ad_y)).norm() < 1e-7 * (1 + y.norm()) * (1 + G::matrix(g).norm()));
    CHECK((G::matrix(g) * G::hat(y) * G::matrix(g.inverse()) - G::hat(ad_y)).norm() < 1e-12 * (1 + G::matrix(g).norm()) * (1 + y.norm()));
    // Ad is a homomorphism: Ad(g h) = Ad(g) Ad(h).
    const auto k = G::exp(y);
    CHECK((G::adjoint(g * k) - G::adjoint(g) * G::adjoint(k)).norm() < 1e-12 * (1 + G::adjoint(g).norm() * G::adjoint(k).norm()));
  }
}
