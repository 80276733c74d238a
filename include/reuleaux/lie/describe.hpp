// Motions in words: the one vector format of every message and report, and a twist told as a
// rotation, a translation or a screw about its axis (Chasles; screw.hpp).
#pragma once

#include <reuleaux/lie/screw.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace reuleaux {

/// "(x, y, z)" with `precision` significant digits (and no "-0"): the one vector format of every
/// message and report.
inline std::string format_vector(const Eigen::Vector3d& x, int precision = 6) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "(%.*g, %.*g, %.*g)", precision, x.x() == 0 ? 0.0 : x.x(), precision, x.y() == 0 ? 0.0 : x.y(), precision,
                x.z() == 0 ? 0.0 : x.z());
  return buf;
}

/// "rotation", "translation" or "screw": a screw whose advance per radian, |h| |ω|, is below 1e-9
/// of |v| is a rotation.
inline const char* motion_kind(const Twist<double>& s) {
  const double w = s.omega().norm();
  if (w == 0) return "translation";
  const double h = s.omega().dot(s.v()) / (w * w);
  return std::abs(h) * w <= 1e-9 * s.v().norm() + 1e-15 ? "rotation" : "screw";
}

/// Plain-language description of a twist in input coordinates, e.g. "rotation about the axis
/// through (1, 2, 3) along (0, 0, 1)". The axis point named is the one nearest `near` (the
/// part's centroid in reports, so that it matches the reported axis), the origin by default.
/// With the part's size `scale` (its RMS radius), a screw whose rotation moves the part's points
/// by under 1 % of its translation (|ω| scale < 0.01 |v + ω × near|) is told as the translation it
/// nearly is, with the distance to its far axis: the axis and pitch of such a screw are
/// ill-conditioned and say nothing a reader can use.
inline std::string describe(const Twist<double>& s, int precision = 4, const Eigen::Vector3d& near = Eigen::Vector3d::Zero(), double scale = 0) {
  const Screw<double> sc = screw_of_twist(s);
  if (sc.translation) return "translation along " + format_vector(sc.direction, precision);
  const Eigen::Vector3d point = sc.point + (near - sc.point).dot(sc.direction) * sc.direction;  // the axis point nearest `near`
  const Eigen::Vector3d at_near = s.v() + s.omega().cross(near);                                // the velocity of `near`
  if (scale > 0 && s.omega().norm() * scale < 0.01 * at_near.norm()) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " (nearly: a screw about an axis %.*g part sizes away)", 2, (point - near).norm() / scale);
    return "translation along " + format_vector(at_near.normalized(), precision) + buf;
  }
  const std::string axis = "the axis through " + format_vector(point, precision) + " along " + format_vector(sc.direction, precision);
  if (std::string(motion_kind(s)) == "rotation") return "rotation about " + axis;
  char buf[64];
  std::snprintf(buf, sizeof buf, ", pitch %.*g per turn (%s-handed)", precision, sc.pitch, sc.pitch > 0 ? "right" : "left");
  return "screw motion about " + axis + buf;
}

}  // namespace reuleaux
