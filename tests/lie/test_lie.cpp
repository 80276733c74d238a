// The Lie group core checked against truth that does not come from the closed forms under test:
// truncated matrix power series, central finite differences, group axioms and hand-derived cases.
#include <catch2/catch.hpp>

#include <reuleaux/lie/describe.hpp>
#include <reuleaux/lie/dexp.hpp>
#include <reuleaux/lie/screw.hpp>

#include "support.hpp"

#include <complex>

using namespace reuleaux;
using namespace reuleaux::test;

namespace {

constexpr int kSamples = 10000;

/// e^X by its power series, with scaling and squaring: an independent matrix exponential.
template <int N>
Eigen::Matrix<double, N, N> series_exp(const Eigen::Matrix<double, N, N>& X) {
  int squarings = 0;
  double norm = X.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.25) norm /= 2, ++squarings;
  const Eigen::Matrix<double, N, N> Y = X / std::pow(2.0, squarings);
  Eigen::Matrix<double, N, N> term = Eigen::Matrix<double, N, N>::Identity(), sum = term;
  for (int k = 1; k < 30; ++k) term = term * Y / double(k), sum += term;
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

/// Σ_{k<terms} (sign·A)^k / (k+1)!, the truncated dexp series.
Mat6 series_dexp(const Mat6& A, int terms = 40) {
  Mat6 term = Mat6::Identity(), sum = Mat6::Identity();
  for (int k = 1; k < terms; ++k) {
    term = term * A / double(k + 1);
    sum += term;
  }
  return sum;
}

double distance(const SE3<double>& a, const SE3<double>& b) { return max_abs(a.matrix() - b.matrix()); }

}  // namespace

TEST_CASE("hat and vee are inverse and hat is the cross product", "[lie]") {
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 a = rng.in_ball(3), b = rng.in_ball(3);
    CHECK(max_abs(hat(a) * b - a.cross(b)) < 1e-14);
    CHECK(max_abs(vee3(hat(a)) - a) == 0.0);
    const Twist<double> s(a, b);
    CHECK(max_abs(vee(hat(s)).coeffs - s.coeffs) == 0.0);
  }
}

TEST_CASE("SE(3) exp agrees with the power series of the 4x4 matrix", "[lie]") {
  Rng rng(2);
  double worst = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Twist<double> s = random_twist(rng, test_angle(rng, i));
    worst = std::max(worst, max_abs(exp(s).matrix() - series_exp<4>(hat(s))));
  }
  CHECK(worst < 1e-13);
}

TEST_CASE("exp(log(T)) = T and log(exp(s)) = s, including angles at 0 and near pi", "[lie]") {
  Rng rng(3);
  double worst_group = 0, worst_algebra = 0, worst_so3 = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double angle = test_angle(rng, i);
    const Twist<double> s = random_twist(rng, angle);
    const SE3<double> T = exp(s);
    worst_group = std::max(worst_group, distance(exp(log(T)), T));
    if (angle < M_PI) worst_algebra = std::max(worst_algebra, max_abs(log(T).coeffs - s.coeffs));
    const SO3<double> R = exp(Vec3(s.omega()));
    worst_so3 = std::max(worst_so3, max_abs(exp(log(R)).R - R.R));
  }
  CHECK(worst_group <= 1e-12);
  CHECK(worst_algebra <= 1e-12);
  CHECK(worst_so3 <= 1e-13);
}

TEST_CASE("log at exactly pi returns an angle of pi about the right axis", "[lie]") {
  Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    const Vec3 axis = rng.unit();
    const Vec3 w = log(exp(Vec3(axis * M_PI)));
    CHECK(std::abs(w.norm() - M_PI) < 1e-13);
    CHECK(std::abs(std::abs(w.normalized().dot(axis)) - 1) < 1e-13);
  }
}

TEST_CASE("the rotation log equals the quaternion route, Shepperd's pivot and one atan2, at every angle", "[lie]") {
  // An independent computation of the same logarithm: the unit quaternion (w, q) of R and
  // ω = 2 atan2(|q|, w) q / |q|; and the V⁻¹ coefficient (1 − (θ/2) cot(θ/2))/θ² from θ directly.
  Rng rng(41);
  double worst_omega = 0, worst_coefficient = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double angle = test_angle(rng, i);
    const SO3<double> R = exp(Vec3(rng.unit() * angle));
    const Eigen::Vector4d q = quaternion(R);
    const double n = q.tail<3>().norm();
    const Vec3 expected = n > 0 ? Vec3(2 * std::atan2(n, q(0)) / n * q.tail<3>()) : Vec3::Zero();
    const auto got = detail::rotation_log(R.R);
    worst_omega = std::max(worst_omega, max_abs(got.omega - expected));
    const double theta = expected.norm();
    if (theta > 0.1) {  // the closed form itself cancels below, to ε/θ² relative
      const double k = (1 - 0.5 * theta / std::tan(0.5 * theta)) / (theta * theta);
      worst_coefficient = std::max(worst_coefficient, std::abs(got.v_coefficient - k) / k);
    } else {  // its Taylor series, from x cot x = 1 − x²/3 − x⁴/45 − 2x⁶/945 − x⁸/4725 − … at x = θ/2
      const double t2 = theta * theta;
      const double k = 1.0 / 12 + t2 / 720 + t2 * t2 / 30240 + t2 * t2 * t2 / 1209600;
      worst_coefficient = std::max(worst_coefficient, std::abs(got.v_coefficient - k) / k);
    }
  }
  CHECK(worst_omega < 1e-14);
  INFO("worst relative error of the V⁻¹ coefficient " << worst_coefficient);
  CHECK(worst_coefficient < 1e-12);
  // Exactly π about each coordinate axis and the identity.
  for (int a = 0; a < 3; ++a) {
    const Vec3 w = detail::rotation_log(exp(Vec3(Vec3::Unit(a) * M_PI)).R).omega;
    CHECK(std::abs(std::abs(w(a)) - M_PI) < 1e-15);
  }
  CHECK(detail::rotation_log(Matrix3<double>(Matrix3<double>::Identity())).omega.norm() == 0);
  CHECK(detail::rotation_log(Matrix3<double>(Matrix3<double>::Identity())).v_coefficient == 1.0 / 12);
}

TEST_CASE("sin_cos agrees with the library's sin and cos, near every quadrant's edge too", "[lie]") {
  Rng rng(43);
  double worst = 0;
  auto check = [&](double x) {
    double s, c;
    detail::sin_cos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  };
  for (int i = 0; i < 200000; ++i) check(rng.uniform(-50, 50));
  for (int i = 0; i < 20000; ++i) check(rng.uniform(-1e5, 1e5));
  for (int k = -2000; k <= 2000; ++k)  // the reduction's hardest inputs: next to multiples of π/2
    for (double d : {0.0, 1e-300, 1e-16, -1e-16, 1e-9, -1e-9, 1e-3}) check(k * M_PI_2 + d);
  for (double x : {0.0, -0.0, 1e-310, M_PI_4, -M_PI_4, 99999.9999, -99999.9999, 1e5, 3e7, 1e300}) check(x);
  CHECK(worst < 2.5e-16);
  double s, c;
  detail::sin_cos(-0.0, s, c);
  CHECK(std::signbit(s));
  detail::sin_cos(std::nan(""), s, c);
  CHECK((std::isnan(s) && std::isnan(c)));
  detail::sin_cos(std::numeric_limits<double>::infinity(), s, c);
  CHECK((std::isnan(s) && std::isnan(c)));
}

TEST_CASE("exp_unit_screw is exp(q S) for revolute, helical and prismatic joint screws", "[lie]") {
  Rng rng(44);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 axis = rng.unit(), point(rng.normal(), rng.normal(), rng.normal());
    const int kind = i % 3;
    const Twist<double> S = kind == 0   ? Twist<double>::rotation(axis, point)
                            : kind == 1 ? Twist<double>::screw(axis, point, rng.normal())
                                        : Twist<double>::translation(axis);
    const double q = i < 100 ? (i - 50) * 1e-9 : rng.uniform(-10, 10);
    worst = std::max(worst, max_abs(exp_unit_screw(S, q).matrix() - exp(S * q).matrix()) / (1 + std::abs(q) * S.v().norm()));
  }
  CHECK(worst < 1e-14);
}

TEST_CASE("the float instantiation is accurate to float precision", "[lie]") {
  Rng rng(5);
  float worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Twist<float> s = random_twist(rng, test_angle(rng, i) * 0.999).cast<float>();
    const SE3<float> T = exp(s);
    worst = std::max(worst, (exp(log(T)).matrix() - T.matrix()).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 5e-6f);
}

TEST_CASE("group axioms: associativity, identity, inverse, and the action", "[lie]") {
  Rng rng(6);
  for (int i = 0; i < 1000; ++i) {
    const SE3<double> a = random_motion(rng), b = random_motion(rng), c = random_motion(rng);
    CHECK(distance((a * b) * c, a * (b * c)) < 1e-13);
    CHECK(distance(a * SE3<double>::identity(), a) == 0.0);
    CHECK(distance(a * a.inverse(), SE3<double>::identity()) < 1e-14);
    const Vec3 p = rng.in_ball(2);
    CHECK(max_abs((a * b) * p - a * (b * p)) < 1e-13);
    CHECK(max_abs(coordinates_in(a, a * p) - p) < 1e-13);
    CHECK(max_abs(a.R.transpose() * a.R - Mat3::Identity()) < 1e-14);
    CHECK(a.R.determinant() == Approx(1.0).epsilon(1e-14));
  }
}

TEST_CASE("Ad: conjugation, homomorphism, and the coadjoint pairing", "[lie]") {
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const SE3<double> g = random_motion(rng), h = random_motion(rng);
    const Twist<double> s = random_twist(rng, rng.uniform(0, 2));
    // g S g⁻¹ is the 4×4 matrix of Ad(g) s.
    const Eigen::Matrix4d conj = g.matrix() * hat(s) * g.inverse().matrix();
    CHECK(max_abs(hat(Twist<double>(Vec6(Ad(g) * s.coeffs))) - conj) < 1e-12);
    CHECK(max_abs(transform(g, s).coeffs - Ad(g) * s.coeffs) < 1e-13);
    CHECK(max_abs(Ad(g * h) - Ad(g) * Ad(h)) < 1e-12);
    CHECK(max_abs(Ad(g.inverse()) - Ad(g).inverse()) < 1e-11);
    // The normal-line wrench moves with the body and the pairing is invariant.
    const Vec3 p = rng.in_ball(2), n = rng.unit();
    const Wrench<double> w = Wrench<double>::normal_line(p, n);
    const Wrench<double> moved = transform(g, w);
    const Wrench<double> expected = Wrench<double>::normal_line(g * p, g.rotate(n));
    CHECK(max_abs(moved.coeffs - expected.coeffs) < 1e-13);
    CHECK(std::abs(dot(moved, transform(g, s)) - dot(w, s)) < 1e-12);
    // The pairing is the normal velocity.
    CHECK(std::abs(dot(w, s) - n.dot(s.velocity(p))) < 1e-13);
  }
}

TEST_CASE("ad is the bracket and the bracket is the matrix commutator", "[lie]") {
  Rng rng(8);
  for (int i = 0; i < 1000; ++i) {
    const Twist<double> a = random_twist(rng, 1.3), b = random_twist(rng, 0.7), c = random_twist(rng, 2);
    const Eigen::Matrix4d comm = hat(a) * hat(b) - hat(b) * hat(a);
    CHECK(max_abs(hat(bracket(a, b)) - comm) < 1e-13);
    CHECK(max_abs(ad(a) * b.coeffs - bracket(a, b).coeffs) < 1e-13);
    // Jacobi identity.
    const Vec6 jac = bracket(a, bracket(b, c)).coeffs + bracket(b, bracket(c, a)).coeffs + bracket(c, bracket(a, b)).coeffs;
    CHECK(max_abs(jac) < 1e-12);
  }
}

TEST_CASE("ad satisfies its degree-5 minimal polynomial", "[lie]") {
  Rng rng(9);
  for (int i = 0; i < 1000; ++i) {
    const Twist<double> s = random_twist(rng, rng.uniform(0, 3));
    const Mat6 A = ad(s), A2 = A * A, A3 = A2 * A;
    const double t2 = s.omega().squaredNorm();
    CHECK(max_abs(A3 * A2 + 2 * t2 * A3 + t2 * t2 * A) < 1e-11);
  }
}

TEST_CASE("the idempotents and nilpotents of ad(s) in Selig's lecture", "[lie]") {
  using C = std::complex<double>;
  using CM = Eigen::Matrix<C, 6, 6>;
  Rng rng(10);
  for (int trial = 0; trial < 200; ++trial) {
    const Twist<double> s = random_twist(rng, rng.uniform(0.2, 3));
    const CM A = ad(s).cast<C>();
    const double t = s.omega().norm();
    const C it(0, t);
    const CM I = CM::Identity();
    const CM A2 = A * A, A3 = A2 * A, A4 = A3 * A;
    const double t4 = std::pow(t, 4);
    const CM P0 = (A4 + 2 * t * t * A2 + t4 * I) / t4;
    const CM Pp = -(2.0 * A4 - it * A3 + 4 * t * t * A2 - 3.0 * it * t * t * A) / (4 * t4);
    const CM Np = (A4 - it * A3 + t * t * A2 - it * t * t * A) / (4 * t4);
    const CM Pm = -(2.0 * A4 + it * A3 + 4 * t * t * A2 + 3.0 * it * t * t * A) / (4 * t4);
    const CM Nm = (A4 + it * A3 + t * t * A2 + it * t * t * A) / (4 * t4);
    auto small = [](const CM& m) { return m.cwiseAbs().maxCoeff() < 1e-10; };
    CHECK(small(P0 * P0 - P0));
    CHECK(small(Pp * Pp - Pp));
    CHECK(small(Pm * Pm - Pm));
    CHECK(small(P0 * Pp));
    CHECK(small(Pp * Pm));
    CHECK(small(P0 + Pp + Pm - I));
    CHECK(small(Np * Np));
    CHECK(small(Nm * Nm));
    CHECK(small(Pp * Np - Np));
    CHECK(small(Pm * Nm - Nm));
    CHECK(small(A - (-it * Pp - it * Np + it * Pm + it * Nm)));
    // e^{ad} from the spectral decomposition equals Ad(e^S).
    const CM e = P0 + std::exp(-it) * Pp - it * std::exp(-it) * Np + std::exp(it) * Pm + it * std::exp(it) * Nm;
    CHECK(small(e - Ad(exp(s)).cast<C>()));
  }
}

TEST_CASE("exp_ad equals Ad(exp(s)) and the power series of ad(s)", "[lie]") {
  Rng rng(11);
  double worst_Ad = 0, worst_series = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Twist<double> s = random_twist(rng, test_angle(rng, i));
    const Mat6 E = exp_ad(s);
    worst_Ad = std::max(worst_Ad, max_abs(E - Ad(exp(s))));
    if (i % 10 == 0) worst_series = std::max(worst_series, max_abs(E - series_exp<6>(ad(s))));
  }
  CHECK(worst_Ad < 1e-12);
  CHECK(worst_series < 1e-12);
}

TEST_CASE("dexp agrees with its truncated series, both sides of the series switch", "[lie]") {
  Rng rng(12);
  double worst = 0, worst_inv = 0, worst_prod = 0;
  for (int i = 0; i < kSamples; ++i) {
    // The series converges fast only for moderate |ad|; keep translations moderate here.
    const double angle = i < 200 ? 0.5 + (i - 100) * 1e-6 : test_angle(rng, i);
    const Twist<double> s = random_twist(rng, angle, 1.0);
    const Mat6 D = dexp(s), Di = dexp_inverse(s);
    worst = std::max(worst, max_abs(D - series_dexp(ad(s))));
    worst_prod = std::max(worst_prod, max_abs(D * Di - Mat6::Identity()));
    worst_inv = std::max(worst_inv, max_abs(Di - D.inverse()));
  }
  CHECK(worst < 1e-12);
  CHECK(worst_prod < 1e-11);
  CHECK(worst_inv < 1e-10);
}

TEST_CASE("dexp is the derivative of exp: (d/dt e^X) e^-X = dexp(x) x' by central differences", "[lie]") {
  Rng rng(13);
  double worst_left = 0, worst_right = 0;
  for (int i = 0; i < 2000; ++i) {
    const Twist<double> x = random_twist(rng, test_angle(rng, i) * 0.999);
    const Twist<double> xdot = random_twist(rng, 1.0, 1.0);
    const double h = 1e-5;
    const Eigen::Matrix4d plus = exp(x + xdot * h).matrix(), minus = exp(x - xdot * h).matrix();
    const Eigen::Matrix4d deriv = (plus - minus) / (2 * h);
    const Eigen::Matrix4d Einv = exp(x).inverse().matrix(), E = exp(x).matrix();
    const Twist<double> left = vee(Eigen::Matrix4d(deriv * Einv));
    const Twist<double> right = vee(Eigen::Matrix4d(Einv * deriv));
    worst_left = std::max(worst_left, max_abs(left.coeffs - dexp(x) * xdot.coeffs));
    worst_right = std::max(worst_right, max_abs(right.coeffs - dexp_right(x) * xdot.coeffs));
    (void)E;
  }
  CHECK(worst_left < 1e-7);
  CHECK(worst_right < 1e-7);
}

TEST_CASE("dexp inverse is the closed form of docs/maths.md near 2 pi and blows up there", "[lie]") {
  Rng rng(14);
  for (double angle : {3.5, 5.0, 6.0, 6.2}) {
    const Twist<double> s = random_twist(rng, angle, 1.0);
    CHECK(max_abs(dexp(s) * dexp_inverse(s) - Mat6::Identity()) < 1e-8);
  }
  const Twist<double> near2pi = random_twist(rng, 2 * M_PI - 1e-6, 1.0);
  CHECK(max_abs(dexp_inverse(near2pi)) > 1e5);
}

TEST_CASE("Chasles: rotation about a line through a point, known closed form", "[lie][screw]") {
  // A quarter turn about the z-parallel line through (1, 0, 0): the origin goes to (1, −1, 0).
  const Twist<double> s = Twist<double>::rotation(Vec3::UnitZ(), Vec3(1, 0, 0));
  const SE3<double> g = exp(s * (M_PI / 2));
  CHECK(max_abs(g * Vec3::Zero() - Vec3(1, -1, 0)) < 1e-15);
  const Screw<double> sc = to_screw(g);
  CHECK_FALSE(sc.translation);
  CHECK(sc.angle == Approx(M_PI / 2));
  CHECK(std::abs(sc.pitch) < 1e-14);
  CHECK(max_abs(sc.point - Vec3(1, 0, 0)) < 1e-14);
  CHECK(max_abs(sc.direction - Vec3::UnitZ()) < 1e-15);
}

TEST_CASE("Chasles: a pure translation is its own case", "[lie][screw]") {
  const SE3<double> g = SE3<double>::translation(Vec3(0, 3, 4));
  const Screw<double> sc = to_screw(g);
  CHECK(sc.translation);
  CHECK(sc.distance == Approx(5));
  CHECK(max_abs(sc.direction - Vec3(0, 0.6, 0.8)) < 1e-15);
  CHECK(distance(to_transform(sc), g) < 1e-15);
}

TEST_CASE("Chasles: a screw of known pitch advances pitch per turn, right-handed", "[lie][screw]") {
  // Pitch 2 about the x-axis through (0, 1, 0): a half turn advances 1 along +x and sends the
  // point (0, 2, 0) (one unit from the axis in +y) to (1, 0, 0).
  const Twist<double> s = Twist<double>::screw(Vec3::UnitX(), Vec3(0, 1, 0), 2.0);
  const SE3<double> g = exp(s * M_PI);
  CHECK(max_abs(g * Vec3(0, 2, 0) - Vec3(1, 0, 0)) < 1e-14);
  // Right-handed: a quarter turn about +x takes +y to +z.
  CHECK(max_abs(exp(s * (M_PI / 2)) * Vec3(0, 2, 0) - Vec3(0.5, 1, 1)) < 1e-14);
  const Screw<double> sc = to_screw(exp(s * 1.0));
  CHECK(sc.pitch == Approx(2.0).epsilon(1e-13));
  CHECK(sc.advance() == Approx(1.0 / M_PI).epsilon(1e-13));
}

TEST_CASE("Chasles round trips over random motions", "[lie][screw]") {
  Rng rng(15);
  double worst = 0, worst_axis = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double angle = test_angle(rng, i);
    if (angle == 0 || angle >= M_PI) continue;
    const Vec3 dir = rng.unit(), point = rng.in_ball(3);
    const double pitch = rng.uniform(-5, 5);
    Screw<double> sc;
    sc.direction = dir;
    sc.point = point - point.dot(dir) * dir;  // nearest the origin
    sc.angle = angle;
    sc.pitch = pitch;
    const SE3<double> g = to_transform(sc);
    const Screw<double> back = to_screw(g);
    worst = std::max(worst, distance(to_transform(back), g));
    if (angle > 1e-4) {
      worst_axis = std::max(worst_axis, (back.direction - dir).norm());
      CHECK(back.pitch == Approx(pitch).margin(1e-8));
      CHECK((back.point - sc.point).norm() < 1e-8);
    }
  }
  CHECK(worst < 1e-12);
  CHECK(worst_axis < 1e-12);
}

TEST_CASE("one-parameter subgroups: e^{aS} e^{bS} = e^{(a+b)S}", "[lie]") {
  Rng rng(16);
  for (int i = 0; i < 1000; ++i) {
    const Twist<double> s = random_twist(rng, 1.0);
    const double a = rng.uniform(-2, 2), b = rng.uniform(-2, 2);
    CHECK(distance(one_parameter(s, a) * one_parameter(s, b), one_parameter(s, a + b)) < 1e-13);
  }
}

TEST_CASE("perpendicular_basis completes any unit vector to a right-handed orthonormal frame", "[lie]") {
  std::mt19937 rng(17);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> ds = {Eigen::Vector3d::UnitX(),
                                     -Eigen::Vector3d::UnitX(),
                                     Eigen::Vector3d::UnitY(),
                                     Eigen::Vector3d::UnitZ(),
                                     Eigen::Vector3d(0.9, 0.1, 0.0).normalized(),
                                     Eigen::Vector3d(0.9, 1e-9, 0.4359).normalized()};
  for (int i = 0; i < 2000; ++i) ds.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  for (const Eigen::Vector3d& d : ds) {
    const auto [e1, e2] = perpendicular_basis(d);
    CHECK(std::abs(e1.norm() - 1) < 1e-15);
    CHECK(std::abs(e2.norm() - 1) < 1e-15);
    CHECK(std::abs(e1.dot(d)) < 1e-15);
    CHECK(std::abs(e2.dot(d)) < 1e-15);
    CHECK(std::abs(e1.dot(e2)) < 1e-15);
    CHECK((e1.cross(e2) - d).norm() < 1e-15);  // right-handed: (e1, e2, d)
  }
}

TEST_CASE("describe tells a screw with a far axis as the translation it nearly is, when it knows the part's size", "[lie]") {
  // ω tiny beside v: over a part of size 1 the rotation moves points by 1e-4 of the translation.
  const Twist<double> s(Eigen::Vector3d(0, 1e-4, 0), Eigen::Vector3d(1, 0, 0.2));
  CHECK_THAT(describe(s), Catch::StartsWith("rotation about the axis through (2000, 0, -1e+04)"));  // no size: the exact words
  const std::string nearly = describe(s, 4, Eigen::Vector3d::Zero(), 1.0);
  CHECK_THAT(nearly, Catch::StartsWith("translation along (0.9806, 0, 0.1961)"));
  CHECK_THAT(nearly, Catch::Contains("part sizes away"));
  // A real screw of the part's own size keeps its axis and pitch.
  CHECK_THAT(describe(Twist<double>::screw(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, 0, 0), 0.5), 4, Eigen::Vector3d::Zero(), 1.0),
             Catch::StartsWith("screw motion about the axis through (1, 0, 0)"));
}
