// SO(3): rotations, the hat/vee maps, and the closed-form exponential and logarithm.
//
// Conventions: a rotation vector ω has angle θ = |ω| ∈ [0, π] and unit axis ω/θ;
// exp(ω) = I + (sin θ/θ)[ω]× + ((1 − cos θ)/θ²)[ω]×² (Rodrigues).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <utility>

namespace reuleaux {

template <class S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Matrix3 = Eigen::Matrix<S, 3, 3>;
template <class S>
using Vector6 = Eigen::Matrix<S, 6, 1>;
template <class S>
using Matrix6 = Eigen::Matrix<S, 6, 6>;
template <class S>
using Matrix4 = Eigen::Matrix<S, 4, 4>;

/// Two unit vectors (e₁, e₂) completing the unit vector d to a right-handed orthonormal frame
/// (e₁, e₂, d): e₁ = d × a / |d × a| with a the x axis, or the y axis when d is within 26° of x
/// (|dₓ| ≥ 0.9 keeps |d × a| ≥ 0.43), and e₂ = d × e₁. Precondition: |d| = 1.
template <class S>
inline std::pair<Vector3<S>, Vector3<S>> perpendicular_basis(const Vector3<S>& d) {
  using std::abs;
  const Vector3<S> a = abs(d.x()) < S(0.9) ? Vector3<S>::UnitX() : Vector3<S>::UnitY();
  const Vector3<S> e1 = d.cross(a).normalized();
  return {e1, d.cross(e1)};
}

namespace detail {

// Below this angle the trigonometric coefficients are evaluated by their Taylor series kept to
// θ⁴: the truncation error is then O(θ⁶) ≈ ε^{3/2}, and above it the closed forms lose at
// most O(ε/θ²) relative accuracy on terms that are themselves O(θ²), i.e. O(ε) absolute.
template <class S>
inline S small_angle() {
  using std::sqrt;
  return sqrt(sqrt(std::numeric_limits<S>::epsilon()));
}

/// sin x and cos x together. The generic form calls the library; for double, below |x| < 1e5
/// (every joint angle), the argument is reduced by π/2 in three parts (Cody and Waite 1980; the
/// first two parts have 33 bits, so k times them is exact for |k| < 2²⁰) and both are Taylor
/// polynomials on |r| ≤ π/4 to r¹⁵ and r¹⁶, whose next terms are below 6e-17: within 1.2e-16 of
/// the library (tests/lie/test_lie.cpp), in half its time, and without a branch on the quadrant.
template <class S>
inline void sin_cos(S x, S& s, S& c) {
  using std::cos;
  using std::sin;
  s = sin(x), c = cos(x);
}

inline void sin_cos(double x, double& s, double& c) {
  if (!(std::abs(x) < 1e5) || x == 0) {  // large, infinite or NaN: the library's careful reduction; ±0 keeps its sign
    s = std::sin(x), c = std::cos(x);
    return;
  }
  constexpr double two_over_pi = 0.63661977236758134308;
  constexpr double round_to_integer = 6755399441055744.0;  // 1.5 · 2⁵²: x + it − it rounds x
  const double kd = (x * two_over_pi + round_to_integer) - round_to_integer;
  const long k = long(kd);
  constexpr double pio2_1 = 1.57079632673412561417e+00, pio2_2 = 6.07710050630396597660e-11, pio2_3 = 2.02226624879595063154e-21;
  const double r = ((x - kd * pio2_1) - kd * pio2_2) - kd * pio2_3;
  const double r2 = r * r;
  const double sin_r =
      r + r * r2 *
              (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 + r2 * (-1.0 / 39916800 +
                                                                                           r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000)))))));
  const double cos_r =
      1 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 +
                                              r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
                                                                        r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200 + r2 / 20922789888000)))))));
  // x = kπ/2 + r: quadrant k mod 4 swaps and negates (sin, cos) = (s_r, c_r), (c_r, −s_r), (−s_r, −c_r), (−c_r, s_r).
  const bool odd = k & 1;
  const double a = odd ? cos_r : sin_r, b = odd ? sin_r : cos_r;
  s = (k & 2) ? -a : a;
  c = ((k + 1) & 2) ? -b : b;
}

// The three coefficients of the SO(3)/SE(3) exponential:
//   a = sin θ / θ,  b = (1 − cos θ) / θ²,  c = (θ − sin θ) / θ³.
template <class S>
struct ExpCoefficients {
  S a, b, c;
};

template <class S>
inline ExpCoefficients<S> exp_coefficients(S theta) {
  const S t2 = theta * theta;
  if (theta < small_angle<S>()) {
    return {S(1) - t2 / S(6) + t2 * t2 / S(120), S(0.5) - t2 / S(24) + t2 * t2 / S(720), S(1) / S(6) - t2 / S(120) + t2 * t2 / S(5040)};
  }
  S s, c;
  sin_cos(theta, s, c);
  // 1 − cos θ loses O(ε/θ²) relative accuracy, but it multiplies [ω]² = O(θ²): O(ε) absolute.
  return {s / theta, (S(1) - c) / t2, (theta - s) / (t2 * theta)};
}

}  // namespace detail

/// [ω]×, the skew matrix with [ω]× x = ω × x.
template <class Derived>
inline Matrix3<typename Derived::Scalar> hat(const Eigen::MatrixBase<Derived>& w) {
  using S = typename Derived::Scalar;
  Matrix3<S> m;
  m << S(0), -w(2), w(1), w(2), S(0), -w(0), -w(1), w(0), S(0);
  return m;
}

/// Inverse of hat on skew matrices; takes the skew part of any 3×3 matrix.
template <class Derived>
inline Vector3<typename Derived::Scalar> vee3(const Eigen::MatrixBase<Derived>& m) {
  using S = typename Derived::Scalar;
  return Vector3<S>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) / S(2);
}

/// A rotation, stored as its orthonormal matrix. Acts on vectors by R x.
template <class S>
struct SO3 {
  Matrix3<S> R = Matrix3<S>::Identity();

  SO3() = default;
  explicit SO3(const Matrix3<S>& m) : R(m) {}

  static SO3 identity() { return SO3(); }

  SO3 operator*(const SO3& o) const { return SO3(R * o.R); }
  Vector3<S> operator*(const Vector3<S>& x) const { return R * x; }
  SO3 inverse() const { return SO3(R.transpose()); }
  const Matrix3<S>& matrix() const { return R; }
  template <class T>
  SO3<T> cast() const {
    return SO3<T>(R.template cast<T>());
  }
};

namespace detail {

/// Rodrigues' R = I + a[ω] + b[ω]², written with [ω]² = ω ωᵀ − θ² I as
/// (1 − bθ²) I + a[ω] + b ωωᵀ: no 3×3 product. Shared by the SO(3) and SE(3) exponentials.
template <class S>
inline Matrix3<S> rodrigues(const Vector3<S>& w, S theta_squared, S a, S b) {
  Matrix3<S> R = (b * w) * w.transpose();
  R.diagonal().array() += S(1) - b * theta_squared;
  R(0, 1) -= a * w(2), R(1, 0) += a * w(2);
  R(0, 2) += a * w(1), R(2, 0) -= a * w(1);
  R(1, 2) -= a * w(0), R(2, 1) += a * w(0);
  return R;
}

}  // namespace detail

/// exp: so(3) → SO(3), Rodrigues' formula.
template <class S>
inline SO3<S> exp(const Vector3<S>& w) {
  using std::sqrt;
  const S t2 = w.squaredNorm();
  const auto k = detail::exp_coefficients(sqrt(t2));
  return SO3<S>(detail::rodrigues(w, t2, k.a, k.b));
}

/// The unit quaternion (w, x, y, z), w ≥ 0, of a rotation matrix, by Shepperd's method: the
/// largest of the four candidate squares is taken as the pivot, so no square root of a small
/// number decides the result. This keeps the axis accurate as θ → π, where acos of the trace
/// loses half the digits.
template <class S>
inline Eigen::Matrix<S, 4, 1> quaternion(const SO3<S>& rot) {
  using std::sqrt;
  const Matrix3<S>& R = rot.R;
  const S tr = R.trace();
  Eigen::Matrix<S, 4, 1> q;
  int i = 0;
  if (R(1, 1) > R(i, i)) i = 1;
  if (R(2, 2) > R(i, i)) i = 2;
  if (tr >= R(i, i)) {
    const S r = sqrt(S(1) + tr);
    const S f = S(0.5) / r;
    q << S(0.5) * r, (R(2, 1) - R(1, 2)) * f, (R(0, 2) - R(2, 0)) * f, (R(1, 0) - R(0, 1)) * f;
  } else {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const S r = sqrt(S(1) + R(i, i) - R(j, j) - R(k, k));
    const S f = S(0.5) / r;
    q(0) = (R(k, j) - R(j, k)) * f;
    q(1 + i) = S(0.5) * r;
    q(1 + j) = (R(j, i) + R(i, j)) * f;
    q(1 + k) = (R(k, i) + R(i, k)) * f;
  }
  if (q(0) < S(0)) q = -q;
  return q;
}

namespace detail {

/// The rotation vector ω of R, θ = |ω| ∈ [0, π], with the coefficient of [ω]² in the SE(3) log's
/// V⁻¹ = I − ½[ω] + k [ω]², k = (1 − (θ/2) cot(θ/2)) / θ² (→ 1/12 at 0, 1/π² at π).
///
/// From the trace and the skew part, without the quaternion: cos θ = (tr R − 1)/2 and
/// ½ vee(R − Rᵀ) = sin θ · axis. One atan of a half-angle tangent gives θ, tan(θ/2) =
/// sin θ / (1 + cos θ), so no atan2 and no cancellation. Beyond 2π/3 the skew part's axis loses
/// digits (it is a difference of O(1) entries scaled by 1/sin θ), so the axis is read instead
/// from the symmetric part ½(R + Rᵀ) − cos θ I = (1 − cos θ) a aᵀ at its largest diagonal, and
/// θ = π − 2 atan(sin θ / (1 − cos θ)) keeps π's digits. Both branches match the quaternion
/// route (Shepperd's pivot) to 1e-15 over θ ∈ [0, π] and take about 0.6 of its time.
template <class S>
struct RotationLog {
  Vector3<S> omega;
  S v_coefficient;
};

template <class S>
inline RotationLog<S> rotation_log(const Matrix3<S>& R) {
  using std::atan;
  using std::sqrt;
  const S c = S(0.5) * (R.trace() - S(1));
  const Vector3<S> k(S(0.5) * (R(2, 1) - R(1, 2)), S(0.5) * (R(0, 2) - R(2, 0)), S(0.5) * (R(1, 0) - R(0, 1)));
  const S s2 = k.squaredNorm();  // sin² θ
  RotationLog<S> out;
  S theta;
  if (c < S(-0.5)) {
    const Vector3<S> d = R.diagonal().array() - c;  // (1 − cos θ) a_i²
    int i = d(1) > d(0) ? 1 : 0;
    i = d(2) > d(i) ? 2 : i;
    Vector3<S> col = S(0.5) * (R.col(i) + R.row(i).transpose());
    col(i) = d(i);
    const S one_minus_c = S(1) - c;
    Vector3<S> axis = col / sqrt(d(i) * one_minus_c);
    if (axis.dot(k) < S(0)) axis = -axis;  // at θ = π exactly either sign is a logarithm
    const S sin_theta = sqrt(s2);
    theta = S(EIGEN_PI) - S(2) * atan(sin_theta / one_minus_c);
    out.omega = theta * axis;
    out.v_coefficient = (S(1) - S(0.5) * theta * sin_theta / one_minus_c) / (theta * theta);
    return out;
  }
  S scale;  // θ / sin θ
  if (s2 < small_angle<S>() * small_angle<S>()) {
    scale = S(1) + s2 * (S(1) / S(6) + s2 * S(3) / S(40));  // asin(s)/s, as θ < π/2 here
    theta = scale * sqrt(s2);
  } else {
    const S sin_theta = sqrt(s2);
    theta = S(2) * atan(sin_theta / (S(1) + c));
    scale = theta / sin_theta;
  }
  out.omega = scale * k;
  const S t2 = theta * theta;
  // The closed form cancels to 12ε/θ² relative: below θ = 0.1 the series (from x cot x =
  // 1 − x²/3 − x⁴/45 − 2x⁶/945 − …, x = θ/2), whose next term is 2e-8 θ⁸.
  out.v_coefficient =
      t2 < S(0.01) ? S(1) / S(12) + t2 * (S(1) / S(720) + t2 * (S(1) / S(30240) + t2 / S(1209600))) : (S(1) - S(0.5) * scale * (S(1) + c)) / t2;
  return out;
}

}  // namespace detail

/// log: SO(3) → so(3), the rotation vector with angle in [0, π]. At exactly θ = π the sign of
/// the axis is arbitrary (both are logarithms).
template <class S>
inline Vector3<S> log(const SO3<S>& rot) {
  return detail::rotation_log(rot.R).omega;
}

}  // namespace reuleaux
