// Chasles's theorem: every rigid motion is a screw motion, a rotation by θ about a line together
// with a translation along it. Pitch is translation per full turn (2π), positive right-handed.
#pragma once

#include <reuleaux/lie/se3.hpp>

namespace reuleaux {

/// A finite screw motion: unit axis direction, the point of the axis nearest the origin, the
/// rotation angle θ ∈ [0, π] and the pitch. A pure translation (θ = 0) has `translation = true`,
/// `direction` along the motion, `distance` its length, and no meaningful axis point or pitch.
template <class S>
struct Screw {
  Vector3<S> direction = Vector3<S>::UnitZ();
  Vector3<S> point = Vector3<S>::Zero();
  S angle = S(0);
  S pitch = S(0);
  bool translation = false;
  S distance = S(0);  ///< pure translation only

  /// The unit twist (|ω| = 1, or |v| = 1 for a translation) of this screw.
  Twist<S> unit_twist() const { return translation ? Twist<S>::translation(direction) : Twist<S>::screw(direction, point, pitch); }
  /// Translation along the axis: pitch · θ / 2π (or the distance for a pure translation).
  S advance() const { return translation ? distance : pitch * angle / S(2 * M_PI); }
};

/// Axis, pitch and nearest-to-origin point of a twist with ω ≠ 0 (docs/maths.md §1): direction ω/|ω|,
/// h = ω·v/|ω|², pitch = 2πh, u = ω × v / |ω|².
template <class S>
inline Screw<S> screw_of_twist(const Twist<S>& s, S translation_tolerance = S(0)) {
  Screw<S> out;
  const Vector3<S> w = s.omega();
  const Vector3<S> v = s.v();
  const S theta = w.norm();
  if (theta <= translation_tolerance * v.norm() || theta == S(0)) {
    out.translation = true;
    out.distance = v.norm();
    out.direction = out.distance > S(0) ? Vector3<S>(v / out.distance) : Vector3<S>::UnitZ();
    return out;
  }
  out.direction = w / theta;
  out.angle = theta;
  out.pitch = S(2 * M_PI) * w.dot(v) / (theta * theta);
  out.point = w.cross(v) / (theta * theta);
  return out;
}

/// Chasles: the screw of a rigid motion, via the logarithm (θ ∈ [0, π]).
template <class S>
inline Screw<S> to_screw(const SE3<S>& g) {
  return screw_of_twist(log(g));
}

/// Chasles, the other way: the rigid motion of a screw, e^{θ S}.
template <class S>
inline SE3<S> to_transform(const Screw<S>& sc) {
  if (sc.translation) return SE3<S>::translation(sc.direction.normalized() * sc.distance);
  return exp(sc.unit_twist() * sc.angle);
}

/// The one-parameter subgroup θ ↦ e^{θ S} of a twist, evaluated at θ.
template <class S>
inline SE3<S> one_parameter(const Twist<S>& s, S theta) {
  return exp(s * theta);
}

}  // namespace reuleaux
