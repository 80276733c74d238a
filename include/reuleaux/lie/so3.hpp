// SO(3): rotations, the hat/vee maps, and the closed-form exponential and logarithm.
//
// Conventions: a rotation vector ω has angle θ = |ω| ∈ [0, π] and unit axis ω/θ;
// exp(ω) = I + (sin θ/θ)[ω]× + ((1 − cos θ)/θ²)[ω]×² (Rodrigues).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace reuleaux {

template <class S> using Vector3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Matrix3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Vector6 = Eigen::Matrix<S, 6, 1>;
template <class S> using Matrix6 = Eigen::Matrix<S, 6, 6>;
template <class S> using Matrix4 = Eigen::Matrix<S, 4, 4>;

namespace detail {

// Below this angle the trigonometric coefficients are evaluated by their Taylor series kept to
// θ⁴: the truncation error is then O(θ⁶) ≈ ε^{3/2}, and above it the closed forms lose at
// most O(ε/θ²) relative accuracy on terms that are themselves O(θ²), i.e. O(ε) absolute.
template <class S> inline S small_angle() {
  using std::sqrt;
  return sqrt(sqrt(std::numeric_limits<S>::epsilon()));
}

// The three coefficients of the SO(3)/SE(3) exponential:
//   a = sin θ / θ,  b = (1 − cos θ) / θ²,  c = (θ − sin θ) / θ³.
template <class S> struct ExpCoefficients {
  S a, b, c;
};

template <class S> inline ExpCoefficients<S> exp_coefficients(S theta) {
  using std::cos;
  using std::sin;
  const S t2 = theta * theta;
  if (theta < small_angle<S>()) {
    return {S(1) - t2 / S(6) + t2 * t2 / S(120), S(0.5) - t2 / S(24) + t2 * t2 / S(720),
            S(1) / S(6) - t2 / S(120) + t2 * t2 / S(5040)};
  }
  const S s = sin(theta), c = cos(theta);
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
template <class S> struct SO3 {
  Matrix3<S> R = Matrix3<S>::Identity();

  SO3() = default;
  explicit SO3(const Matrix3<S>& m) : R(m) {}

  static SO3 identity() { return SO3(); }

  SO3 operator*(const SO3& o) const { return SO3(R * o.R); }
  Vector3<S> operator*(const Vector3<S>& x) const { return R * x; }
  SO3 inverse() const { return SO3(R.transpose()); }
  const Matrix3<S>& matrix() const { return R; }
  template <class T> SO3<T> cast() const { return SO3<T>(R.template cast<T>()); }
};

/// exp: so(3) → SO(3), Rodrigues' formula.
template <class S> inline SO3<S> exp(const Vector3<S>& w) {
  const S theta = w.norm();
  const auto k = detail::exp_coefficients(theta);
  const Matrix3<S> W = hat(w);
  return SO3<S>(Matrix3<S>::Identity() + k.a * W + k.b * W * W);
}

/// The unit quaternion (w, x, y, z), w ≥ 0, of a rotation matrix, by Shepperd's method: the
/// largest of the four candidate squares is taken as the pivot, so no square root of a small
/// number decides the result. This keeps the axis accurate as θ → π, where acos of the trace
/// loses half the digits.
template <class S> inline Eigen::Matrix<S, 4, 1> quaternion(const SO3<S>& rot) {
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

/// log: SO(3) → so(3), the rotation vector with angle in [0, π]. At exactly θ = π the sign of
/// the axis is arbitrary (both are logarithms).
template <class S> inline Vector3<S> log(const SO3<S>& rot) {
  using std::atan2;
  const Eigen::Matrix<S, 4, 1> q = quaternion(rot);
  const Vector3<S> qv = q.template tail<3>();
  const S n = qv.norm();
  const S w = q(0);
  // θ = 2 atan2(|q_v|, w); ω = θ q_v / |q_v|. For small |q_v|, θ/|q_v| = (2/w)(1 − n²/(3w²) + …).
  S scale;
  if (n < detail::small_angle<S>()) {
    const S r2 = n * n / (w * w);
    scale = S(2) / w * (S(1) - r2 / S(3) + r2 * r2 / S(5));
  } else {
    scale = S(2) * atan2(n, w) / n;
  }
  return scale * qv;
}

}  // namespace reuleaux
