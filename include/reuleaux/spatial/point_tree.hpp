// Nearest-neighbour queries over points (a k-d tree from nanoflann; only
// src/spatial/point_tree_nanoflann.cpp includes it), and the distance to sampled surfaces built on them.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <memory>
#include <vector>

namespace reuleaux::spatial {

/// Every column index once, in an order in which consecutive points are close in space (Morton /
/// Z-curve order over the bounding box; non-finite points first). Processing a cloud in this order
/// keeps neighbourhood queries and their points in cache.
std::vector<Eigen::Index> spatial_order(const Eigen::Matrix3Xd& points);

/// A k-d tree over a copy of the points (kept in a space-filling-curve order inside). Non-finite
/// points are never found. Queries are const and may run in parallel.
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
  /// The points as given; indices returned by the queries are columns of this.
  const Eigen::Matrix3Xd& points() const;
  /// The points within `radius` of q summed about q, without listing them: the count, Σ d and
  /// Σ d dᵀ with d = p − q (what a PCA of the ball needs: its covariance is
  /// (Σ d dᵀ − Σ d Σ dᵀ / count) / count).
  struct Moments {
    int count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    void add(const Eigen::Vector3d& d) { ++count, sum += d, outer.noalias() += d * d.transpose(); }
  };
  Moments ball_moments(const Eigen::Vector3d& q, double radius) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace reuleaux::spatial
