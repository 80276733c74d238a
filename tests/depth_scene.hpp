// A depth camera's view of boxes and cans on a table, ray cast, for the tests: the truth of every
// pixel (which surface its ray hit, that surface's normal or axis) comes from the geometry, not
// from the engine. The camera's error is a Kinect's: depth quantised along the rays (steps of
// 2.85e-3 z² m), a smooth distortion over the image, noise correlated over a few pixels and white
// noise before quantising.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace reuleaux::test {

/// A box standing on the table (world z = 0 up), turned by `yaw` about the vertical.
struct DepthBox {
  Eigen::Vector2d centre;
  Eigen::Vector3d half;  ///< half extents along its own x, y, z
  double yaw = 0;
};

/// A can standing on the table: a cylinder about the vertical through `centre`, with its lid.
struct DepthCan {
  Eigen::Vector2d centre;
  double radius = 0.04, height = 0.12;
};

struct DepthScene {
  Eigen::Matrix3Xd points;  ///< camera frame, camera at the origin looking along +z
  /// Per point: 0 the table; 1 + 6 b + f face f of box b (f = 0…5: −x, +x, −y, +y, −z, +z of the
  /// box's own frame); 1000 + 2 c the side of can c, 1001 + 2 c its lid.
  std::vector<int> surface;
  Eigen::Matrix3d world_to_camera = Eigen::Matrix3d::Identity();
  Eigen::Vector3d camera_in_world = Eigen::Vector3d::Zero();
  /// A world direction in the camera frame.
  Eigen::Vector3d direction(const Eigen::Vector3d& w) const { return world_to_camera * w; }
};

/// The view of `boxes` and `cans` on a table 1 m × 0.8 m from a camera 0.55 m above it and 0.6 m
/// back, looking down at its centre (the mOSD set-up), `width` × 3/4 · `width` pixels over 57°.
inline DepthScene depth_scene(const std::vector<DepthBox>& boxes, const std::vector<DepthCan>& cans, std::mt19937_64& rng, int width = 320,
                              double bend = 0.001, double white = 0.0005, double correlated = 0.001) {
  DepthScene out;
  const Eigen::Vector3d eye(0, -0.6, 0.55), target(0, 0.05, 0);
  const Eigen::Vector3d forward = (target - eye).normalized(), right = forward.cross(Eigen::Vector3d::UnitZ()).normalized(),
                        down = forward.cross(right);
  Eigen::Matrix3d camera_to_world;
  camera_to_world << right, down, forward;  // camera x right, y down, z forward
  out.world_to_camera = camera_to_world.transpose(), out.camera_in_world = eye;
  const int w = width, h = 3 * width / 4;
  const double f = (w / 2) / std::tan(28.5 * M_PI / 180);
  std::normal_distribution<double> noise(0, white), unit(0, 1);
  // Noise correlated over a few pixels (a Gaussian blur of σ = 3 px of white noise, scaled to
  // `correlated` RMS): the camera's error is smoothed over its matching window.
  std::vector<double> field(std::size_t(w * h)), blurred(field.size(), 0.0);
  for (double& x : field) x = unit(rng);
  {
    std::vector<double> kernel;
    for (int k = -9; k <= 9; ++k) kernel.push_back(std::exp(-k * k / 18.0));
    std::vector<double> rows(field.size(), 0.0);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        for (int k = -9; k <= 9; ++k)
          rows[std::size_t(v * w + u)] += kernel[std::size_t(k + 9)] * field[std::size_t(v * w + std::clamp(u + k, 0, w - 1))];
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        for (int k = -9; k <= 9; ++k)
          blurred[std::size_t(v * w + u)] += kernel[std::size_t(k + 9)] * rows[std::size_t(std::clamp(v + k, 0, h - 1) * w + u)];
    double ss = 0;
    for (double x : blurred) ss += x * x;
    const double scale = correlated / std::sqrt(ss / double(blurred.size()));
    for (double& x : blurred) x *= scale;
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray_c((u - w / 2 + 0.5) / f, (v - h / 2 + 0.5) / f, 1);  // z = 1: t is the depth
      const Eigen::Vector3d ray = camera_to_world * ray_c;
      double best = inf;
      int hit = -1;
      auto offer = [&](double t, int what) {
        if (t > 0.05 && t < best) best = t, hit = what;
      };
      // The table.
      if (ray.z() < 0) {
        const double t = -eye.z() / ray.z();
        const Eigen::Vector3d x = eye + t * ray;
        if (std::abs(x.x()) < 0.5 && std::abs(x.y()) < 0.4) offer(t, 0);
      }
      // Boxes: the slabs of the box's frame.
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        const DepthBox& B = boxes[b];
        const Eigen::Matrix3d R = Eigen::AngleAxisd(B.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Vector3d o = R.transpose() * (eye - Eigen::Vector3d(B.centre.x(), B.centre.y(), B.half.z())), d = R.transpose() * ray;
        double t0 = -inf, t1 = inf;
        int face = -1;
        for (int a = 0; a < 3; ++a) {
          if (std::abs(d(a)) < 1e-15) {
            if (std::abs(o(a)) > B.half(a)) t0 = inf;
            continue;
          }
          double ta = (-B.half(a) - o(a)) / d(a), tb = (B.half(a) - o(a)) / d(a);
          int fa = 2 * a, fb = 2 * a + 1;
          if (ta > tb) std::swap(ta, tb), std::swap(fa, fb);
          if (ta > t0) t0 = ta, face = fa;
          t1 = std::min(t1, tb);
        }
        if (t0 <= t1 && face >= 0) offer(t0, 1 + 6 * int(b) + face);
      }
      // Cans: the side (a quadratic across the vertical) and the lid.
      for (std::size_t c = 0; c < cans.size(); ++c) {
        const DepthCan& C = cans[c];
        const Eigen::Vector2d o(eye.x() - C.centre.x(), eye.y() - C.centre.y()), d(ray.x(), ray.y());
        const double A = d.squaredNorm(), Bq = 2 * o.dot(d), Cq = o.squaredNorm() - C.radius * C.radius, disc = Bq * Bq - 4 * A * Cq;
        if (disc > 0) {
          const double t = (-Bq - std::sqrt(disc)) / (2 * A), z = eye.z() + t * ray.z();
          if (z > 0 && z < C.height) offer(t, 1000 + 2 * int(c));
        }
        if (ray.z() < 0) {
          const double t = (C.height - eye.z()) / ray.z();
          const Eigen::Vector3d x = eye + t * ray;
          if (Eigen::Vector2d(x.x() - C.centre.x(), x.y() - C.centre.y()).norm() < C.radius) offer(t, 1001 + 2 * int(c));
        }
      }
      if (hit < 0) continue;
      double z = best + bend * (std::sin(2 * M_PI * u / (0.375 * w)) + std::cos(2 * M_PI * v / (0.39 * h))) / 2 + blurred[std::size_t(v * w + u)] +
                 noise(rng);
      z = 1 / (2.85e-3 * std::round(1 / (2.85e-3 * z)));  // integer disparity ∝ 1/z: steps of 2.85e-3 z²
      points.push_back(ray_c * z);
      out.surface.push_back(hit);
    }
  out.points.resize(3, Eigen::Index(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) out.points.col(Eigen::Index(i)) = points[i];
  return out;
}

/// The world normal of face f (0…5) of box B.
inline Eigen::Vector3d box_face_normal(const DepthBox& B, int f) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n(f / 2) = f % 2 ? 1 : -1;
  return Eigen::AngleAxisd(B.yaw, Eigen::Vector3d::UnitZ()) * n;
}

}  // namespace reuleaux::test
