// What the segmenter, the surface fit and the features share about the surface graph: an
// element's neighbours, area and samples, a region's sums classified, and when two fits have the
// same motions. Private to src/segmentation.
#pragma once

#include <reuleaux/segmentation/patch.hpp>

#include <cmath>
#include <vector>

namespace reuleaux::detail {

using Vec3 = Eigen::Vector3d;
using Index = Eigen::Index;

inline bool symmetric(const Classification& c) { return c.symmetry.dof() > 0; }

/// The neighbours of element e.
struct Neighbours {
  const Index* b;
  const Index* e;
  const Index* begin() const { return b; }
  const Index* end() const { return e; }
};
inline Neighbours neighbours(const SurfaceGraph& g, Index e) {
  return {g.adjacency.data() + g.adjacency_offsets[std::size_t(e)], g.adjacency.data() + g.adjacency_offsets[std::size_t(e) + 1]};
}
/// The elements e touches, across creases too.
inline Neighbours touching(const SurfaceGraph& g, Index e) {
  if (g.touching_offsets.size() != g.size() + 1) return neighbours(g, e);
  return {g.touching.data() + g.touching_offsets[std::size_t(e)], g.touching.data() + g.touching_offsets[std::size_t(e) + 1]};
}

inline double element_area(const SurfaceGraph& g, Index e) {
  double a = 0;
  for (Index j = g.first_sample[std::size_t(e)]; j < g.first_sample[std::size_t(e) + 1]; ++j) a += g.samples.areas(j);
  return a;
}

/// Appends the usable samples of element e to `out`.
inline void append_usable_samples(const SurfaceGraph& g, Index e, std::vector<Index>& out) {
  for (Index j = g.first_sample[std::size_t(e)]; j < g.first_sample[std::size_t(e) + 1]; ++j)
    if (g.samples.usable(j)) out.push_back(j);
}

inline void add_element(MomentAccumulator& acc, const SurfaceGraph& g, Index e) {
  acc.add(g.samples, g.first_sample[std::size_t(e)], g.first_sample[std::size_t(e) + 1]);
}

/// The largest angle (rad) between a sample's normal line and the velocity of any of the motions
/// there, as the sine |n·u| / |u|; u is floored at `near` so that points on a rotation axis, which
/// barely move, do not decide.
inline double deviation(const SurfaceGraph& g, Index e, const std::vector<Twist<double>>& motions, double near) {
  double worst = 0;
  for (Index j = g.first_sample[std::size_t(e)]; j < g.first_sample[std::size_t(e) + 1]; ++j) {
    if (!g.samples.usable(j)) continue;
    const Vec3 p = g.samples.points.col(j), n = g.samples.normals.col(j);
    for (const Twist<double>& s : motions) {
      const Vec3 u = s.velocity(p);
      worst = std::max(worst, std::abs(n.dot(u)) / std::max(u.norm(), near));
    }
  }
  return worst;
}

/// The noise allowance of an element: twice the RMS normal noise of its samples.
inline double element_noise(const SurfaceGraph& g, Index e) {
  if (g.samples.normal_variance.size() != g.samples.points.cols()) return 0;
  double v = 0;
  for (Index j = g.first_sample[std::size_t(e)]; j < g.first_sample[std::size_t(e) + 1]; ++j)
    if (std::isfinite(g.samples.normal_variance(j))) v = std::max(v, g.samples.normal_variance(j));
  return 2 * std::sqrt(v);
}

inline Classification classify_sums(const MomentSums& s, const SurfaceGraph& g, const ClassifyOptions& o) {
  return classify(moment_matrix(s, g.samples.position_noise), o);
}

/// Model identity for "did the class change": the pair, and for pairs with an axis or a normal,
/// that axis (a region that slides from one cylinder onto a coaxial one of another radius has
/// not changed its motions).
inline bool same_motions(const Symmetry& a, const Symmetry& b, double scale) {
  if (a.pair != b.pair) return false;
  const auto parallel = [](const Vec3& x, const Vec3& y) { return std::abs(x.normalized().dot(y.normalized())) > std::cos(0.05); };
  switch (a.pair) {
    case LowerPair::planar: return parallel(a.normal, b.normal);
    case LowerPair::prismatic: return parallel(a.direction, b.direction);
    case LowerPair::spherical: return (a.center - b.center).norm() < 0.05 * scale;
    case LowerPair::revolute:
    case LowerPair::cylindrical:
    case LowerPair::helical: {
      if (!parallel(a.axis_direction, b.axis_direction)) return false;
      const Vec3 d = a.axis_direction.normalized(), r = b.axis_point - a.axis_point;
      return (r - r.dot(d) * d).norm() < 0.05 * scale;
    }
    default: return true;
  }
}

}  // namespace reuleaux::detail
