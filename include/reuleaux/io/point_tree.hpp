// Nearest-neighbour queries over points (a k-d tree from nanoflann; only
// src/io/point_tree_nanoflann.cpp includes it), and the distance to sampled surfaces built on them.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <memory>

namespace reuleaux::io {

/// A k-d tree over a copy of the points. Queries are const and may run in parallel.
class PointTree {
 public:
  explicit PointTree(Eigen::Matrix3Xd points);
  /// The nearest point's index and squared distance; index −1 for a non-finite query or no points.
  Eigen::Index nearest(const Eigen::Vector3d& q, double* squared_distance = nullptr) const;
  const Eigen::Matrix3Xd& points() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace reuleaux::io
