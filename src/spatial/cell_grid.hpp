// Every point's neighbourhood from a uniform grid of cubes, cube by cube (issue #19).
//
// The normals visit every point of a cloud once, asking for its k nearest neighbours and then for
// the moments of a ball around it. A k-d tree answers each query from its root. Here the points are
// bucketed in cubes of side h, and for each occupied cube the points of the 3 × 3 × 3 cubes around
// it are gathered once, as offsets from the cube's centre in structure-of-arrays form, for all the
// cube's own points. A point q of the cube lies within h/2 of its centre along each axis, so the
// gathered block holds every point within reach(q) = min over axes of (3h/2 − |q − centre|) ≥ h of
// it: a query whose answer lies within its reach is answered exactly from the block, by a loop over
// contiguous arrays the compiler vectorises. Queries that reach farther (sparse regions, stray
// points) are left to the caller's tree. Only cloud_normals.cpp uses it.
#pragma once

#include <reuleaux/spatial/point_tree.hpp>

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace reuleaux::spatial {

/// One occupied cube and the points of the 27 cubes around it (itself included).
struct CellBlock {
  Eigen::Vector3d centre;
  std::vector<Eigen::Index> members;  ///< the cube's own points: columns of the input
  /// The block's points as offsets from `centre` (x, y, z in separate arrays; padded past
  /// index.size() to a multiple of 4 with far points), and their columns.
  std::vector<double> x, y, z;
  std::vector<Eigen::Index> index;
  double half_block = 0;  ///< 3h/2

  /// How far from q (an offset from the centre, inside the cube) every point is in the block.
  double reach(const Eigen::Vector3d& q) const { return half_block - q.cwiseAbs().maxCoeff(); }
  /// |p − q|² for every point p of the block (q an offset from the centre), into d2 (resized).
  void squared_distances(const Eigen::Vector3d& q, std::vector<double>& d2) const;
  /// The block's points p with |p − q|² < r2 summed about q, as PointTree::ball_moments sums them
  /// (exact when √r2 ≤ reach(q)).
  PointTree::Moments moments_within(const Eigen::Vector3d& q, double r2) const;
};

/// Calls visit(block, thread) for every cube of side `cell` that holds a finite point, the cubes
/// spread over `threads` OpenMP threads (thread in [0, threads)). Non-finite points are in no cube.
/// Returns false, visiting nothing, when the grid cannot be built: `cell` not positive and finite,
/// or more than 2²¹ cubes along an axis.
bool for_each_cell(const Eigen::Matrix3Xd& points, double cell, int threads, const std::function<void(const CellBlock& block, int thread)>& visit);

}  // namespace reuleaux::spatial
