// Nearest-neighbour queries over points (a k-d tree from nanoflann; only
// src/io/point_tree_nanoflann.cpp includes it), and the distance to sampled surfaces built on them.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <memory>
#include <vector>

namespace reuleaux::io {

/// A k-d tree over a copy of the points. Queries are const and may run in parallel.
class PointTree {
 public:
  explicit PointTree(Eigen::Matrix3Xd points);
  /// The nearest point's index and squared distance; index −1 for a non-finite query or no points.
  Eigen::Index nearest(const Eigen::Vector3d& q, double* squared_distance = nullptr) const;
  /// The k nearest points (the query's own point among them when it is one of the points), nearest
  /// first, into `index` and `squared_distance` (resized to k); returns how many were found.
  int neighbours(const Eigen::Vector3d& q, int k, std::vector<Eigen::Index>& index, std::vector<double>& squared_distance) const;
  /// Every point within `radius` of q, in no particular order, into `index`; returns how many. For
  /// large neighbourhoods this is much cheaper than neighbours(), which keeps its k sorted.
  int within(const Eigen::Vector3d& q, double radius, std::vector<Eigen::Index>& index) const;
  const Eigen::Matrix3Xd& points() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace reuleaux::io
