// SE(3): rigid motions, twists, wrenches, the exponential and logarithm, the adjoint actions.
//
// Conventions used throughout Reuleaux:
//   twist  s = (ω, v), ω first; a point p moves with velocity ω × p + v.
//   wrench w = (m, f), moment first; it pairs with a twist by the plain dot product w·s = m·ω + f·v.
//   The normal line through p with direction n is the wrench (p × n, n); w·s = n·(ω × p + v).
#pragma once

#include <reuleaux/lie/so3.hpp>

namespace reuleaux {

/// A twist s = (ω, v) ∈ se(3).
template <class S>
struct Twist {
  Vector6<S> coeffs = Vector6<S>::Zero();

  Twist() = default;
  explicit Twist(const Vector6<S>& c) : coeffs(c) {}
  Twist(const Vector3<S>& omega, const Vector3<S>& v) {
    coeffs.template head<3>() = omega;
    coeffs.template tail<3>() = v;
  }

  auto omega() { return coeffs.template head<3>(); }
  auto omega() const { return coeffs.template head<3>(); }
  auto v() { return coeffs.template tail<3>(); }
  auto v() const { return coeffs.template tail<3>(); }

  /// Velocity of the point p under this twist: ω × p + v.
  Vector3<S> velocity(const Vector3<S>& p) const { return omega().cross(p) + v(); }

  /// Unit-speed rotation about the line through `point` along `direction` (normalised).
  static Twist rotation(const Vector3<S>& direction, const Vector3<S>& point) {
    const Vector3<S> w = direction.normalized();
    return Twist(w, point.cross(w));
  }
  /// Unit-speed translation along `direction` (normalised).
  static Twist translation(const Vector3<S>& direction) { return Twist(Vector3<S>::Zero(), direction.normalized()); }
  /// Unit-angular-speed screw about the line through `point` along `direction`, advancing
  /// `pitch` per full turn (right-handed when positive): v = u × ω + (p / 2π) ω.
  static Twist screw(const Vector3<S>& direction, const Vector3<S>& point, S pitch) {
    const Vector3<S> w = direction.normalized();
    return Twist(w, point.cross(w) + pitch / S(2 * M_PI) * w);
  }

  Twist operator+(const Twist& o) const { return Twist(Vector6<S>(coeffs + o.coeffs)); }
  Twist operator-(const Twist& o) const { return Twist(Vector6<S>(coeffs - o.coeffs)); }
  Twist operator-() const { return Twist(Vector6<S>(-coeffs)); }
  Twist operator*(S k) const { return Twist(Vector6<S>(coeffs * k)); }
  friend Twist operator*(S k, const Twist& s) { return s * k; }
  template <class T>
  Twist<T> cast() const {
    return Twist<T>(coeffs.template cast<T>());
  }
};

/// A wrench w = (m, f) ∈ se(3)*, moment first.
template <class S>
struct Wrench {
  Vector6<S> coeffs = Vector6<S>::Zero();

  Wrench() = default;
  explicit Wrench(const Vector6<S>& c) : coeffs(c) {}
  Wrench(const Vector3<S>& moment, const Vector3<S>& force) {
    coeffs.template head<3>() = moment;
    coeffs.template tail<3>() = force;
  }

  auto moment() const { return coeffs.template head<3>(); }
  auto force() const { return coeffs.template tail<3>(); }

  /// The normal line through p along n (a unit force along n): (p × n, n).
  static Wrench normal_line(const Vector3<S>& p, const Vector3<S>& n) { return Wrench(p.cross(n), n); }
};

/// The pairing of a wrench and a twist: power = m·ω + f·v.
template <class S>
inline S dot(const Wrench<S>& w, const Twist<S>& s) {
  return w.coeffs.dot(s.coeffs);
}

/// A rigid motion g = (R, t): p ↦ R p + t.
template <class S>
struct SE3 {
  Matrix3<S> R = Matrix3<S>::Identity();
  Vector3<S> t = Vector3<S>::Zero();

  SE3() = default;
  SE3(const Matrix3<S>& rotation, const Vector3<S>& translation) : R(rotation), t(translation) {}
  SE3(const SO3<S>& rotation, const Vector3<S>& translation) : R(rotation.R), t(translation) {}
  explicit SE3(const Matrix4<S>& m) : R(m.template topLeftCorner<3, 3>()), t(m.template topRightCorner<3, 1>()) {}

  static SE3 identity() { return SE3(); }
  static SE3 translation(const Vector3<S>& t) { return SE3(Matrix3<S>::Identity(), t); }

  SE3 operator*(const SE3& o) const { return SE3(R * o.R, R * o.t + t); }
  /// Action on a point.
  Vector3<S> operator*(const Vector3<S>& p) const { return R * p + t; }
  /// Action on a free vector (a direction or a velocity): rotation only.
  Vector3<S> rotate(const Vector3<S>& x) const { return R * x; }
  SE3 inverse() const { return SE3(Matrix3<S>(R.transpose()), Vector3<S>(-(R.transpose() * t))); }
  SO3<S> rotation() const { return SO3<S>(R); }

  Matrix4<S> matrix() const {
    Matrix4<S> m = Matrix4<S>::Identity();
    m.template topLeftCorner<3, 3>() = R;
    m.template topRightCorner<3, 1>() = t;
    return m;
  }
  template <class T>
  SE3<T> cast() const {
    return SE3<T>(R.template cast<T>(), t.template cast<T>());
  }
};

/// The 4×4 matrix of a twist, [[ω]×, v; 0, 0].
template <class S>
inline Matrix4<S> hat(const Twist<S>& s) {
  Matrix4<S> m = Matrix4<S>::Zero();
  m.template topLeftCorner<3, 3>() = hat(s.omega());
  m.template topRightCorner<3, 1>() = s.v();
  return m;
}

/// Inverse of hat on se(3) matrices.
template <class S>
inline Twist<S> vee(const Matrix4<S>& m) {
  return Twist<S>(vee3(m.template topLeftCorner<3, 3>()), Vector3<S>(m.template topRightCorner<3, 1>()));
}

/// exp: se(3) → SE(3). With θ = |ω|: R = I + a[ω] + b[ω]², t = (I + b[ω] + c[ω]²) v, where
/// a = sin θ/θ, b = (1 − cos θ)/θ², c = (θ − sin θ)/θ³ (Selig's lecture, §9 4×4 closed form,
/// e^S = I + S + b S² + c S³, read off block by block).
template <class S>
inline SE3<S> exp(const Twist<S>& s) {
  const Vector3<S> w = s.omega();
  const Vector3<S> v = s.v();
  const S t2 = w.squaredNorm();
  const auto k = detail::exp_coefficients(std::sqrt(t2));
  // [ω]² v = ω (ω·v) − θ² v: no 3×3 products, in t as in R (detail::rodrigues).
  const S wv = w.dot(v);
  const Vector3<S> wxv = w.cross(v);
  return SE3<S>(detail::rodrigues(w, t2, k.a, k.b), Vector3<S>((S(1) - k.c * t2) * v + k.b * wxv + (k.c * wv) * w));
}

/// e^{q S} for a joint's screw S = (ω, v) with |ω| = 1 (revolute, helical) or ω = 0
/// (prismatic), in the product-of-exponentials form of Murray, Li and Sastry (1994), eq. 2.36:
/// R = I + sin q [ω] + (1 − cos q) [ω]², t = (I − R)(ω × v) + ω (ω·v) q; for ω = 0, (I, q v).
/// The same motion as exp(q S), with one sine and cosine (detail::sin_cos) and no division or
/// square root.
/// Precondition: |ω| = 1 to rounding, or ω = 0 (Twist::rotation, ::screw, ::translation).
template <class S>
inline SE3<S> exp_unit_screw(const Twist<S>& screw, S q) {
  const Vector3<S> w = screw.omega();
  const Vector3<S> v = screw.v();
  if (w.squaredNorm() < S(0.5)) return SE3<S>(Matrix3<S>::Identity(), Vector3<S>(q * v));
  S s, c;
  detail::sin_cos(q, s, c);
  const Matrix3<S> R = detail::rodrigues(w, S(1), s, S(1) - c);
  const Vector3<S> wxv = w.cross(v);
  return SE3<S>(R, Vector3<S>(wxv - R * wxv + (w.dot(v) * q) * w));
}

/// log: SE(3) → se(3), with θ = |ω| ∈ [0, π]. v = V⁻¹ t, where
/// V⁻¹ = I − ½[ω] + ((1 − (θ/2) cot(θ/2)) / θ²) [ω]² (detail::rotation_log gives ω and the
/// coefficient).
template <class S>
inline Twist<S> log(const SE3<S>& g) {
  const auto r = detail::rotation_log(g.R);
  const Vector3<S> wt = r.omega.cross(g.t);
  return Twist<S>(r.omega, Vector3<S>(g.t - S(0.5) * wt + r.v_coefficient * r.omega.cross(wt)));
}

/// Ad(g) acting on twists (ω first): [[R, 0], [[t]× R, R]]. Ad(g) s is the twist s seen after
/// moving space by g: g e^{S} g⁻¹ = e^{Ad(g) S}.
template <class S>
inline Matrix6<S> Ad(const SE3<S>& g) {
  Matrix6<S> m;
  m.template topLeftCorner<3, 3>() = g.R;
  m.template topRightCorner<3, 3>().setZero();
  m.template bottomLeftCorner<3, 3>() = hat(g.t) * g.R;
  m.template bottomRightCorner<3, 3>() = g.R;
  return m;
}

/// Ad(g) s without forming the matrix.
template <class S>
inline Twist<S> transform(const SE3<S>& g, const Twist<S>& s) {
  const Vector3<S> w = g.R * s.omega();
  return Twist<S>(w, Vector3<S>(g.t.cross(w) + g.R * s.v()));
}

/// The coadjoint action on wrenches, Ad(g)^{-T} = [[R, [t]× R], [0, R]]: it moves a wrench with
/// the body so that the pairing is invariant, dot(transform(g, w), transform(g, s)) = dot(w, s).
/// A normal line (p × n, n) becomes the normal line through g p along R n.
template <class S>
inline Wrench<S> transform(const SE3<S>& g, const Wrench<S>& w) {
  const Vector3<S> f = g.R * w.force();
  return Wrench<S>(Vector3<S>(g.R * w.moment() + g.t.cross(f)), f);
}

/// ad(s) = [[[ω]×, 0], [[v]×, [ω]×]], the matrix of the bracket: ad(s₁) s₂ = [s₁, s₂].
template <class S>
inline Matrix6<S> ad(const Twist<S>& s) {
  Matrix6<S> m;
  const Matrix3<S> W = hat(s.omega());
  m.template topLeftCorner<3, 3>() = W;
  m.template topRightCorner<3, 3>().setZero();
  m.template bottomLeftCorner<3, 3>() = hat(s.v());
  m.template bottomRightCorner<3, 3>() = W;
  return m;
}

/// The Lie bracket [s₁, s₂] = (ω₁ × ω₂, ω₁ × v₂ − ω₂ × v₁), the twist of S₁S₂ − S₂S₁.
template <class S>
inline Twist<S> bracket(const Twist<S>& a, const Twist<S>& b) {
  return Twist<S>(Vector3<S>(a.omega().cross(b.omega())), Vector3<S>(a.omega().cross(b.v()) - b.omega().cross(a.v())));
}

// Active versus passive use of the same g = T_AB (frame B's pose in frame A):
//  * active:  g * p moves the point p (given in A) rigidly; transform(g, s) moves a twist.
//  * passive: a fixed point or twist known in A has coordinates in B given by the inverse map.
/// Coordinates in frame B of the point with coordinates p in frame A, where T_AB is B's pose in A.
template <class S>
inline Vector3<S> coordinates_in(const SE3<S>& T_AB, const Vector3<S>& p_A) {
  return T_AB.R.transpose() * (p_A - T_AB.t);
}
/// Coordinates in frame B of the twist with coordinates s in frame A: Ad(T_AB⁻¹) s.
template <class S>
inline Twist<S> coordinates_in(const SE3<S>& T_AB, const Twist<S>& s_A) {
  return transform(T_AB.inverse(), s_A);
}
/// Coordinates in frame B of the wrench with coordinates w in frame A: Ad(T_AB)ᵀ w.
template <class S>
inline Wrench<S> coordinates_in(const SE3<S>& T_AB, const Wrench<S>& w_A) {
  return transform(T_AB.inverse(), w_A);
}

}  // namespace reuleaux
