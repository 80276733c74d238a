// The distance from points to a surface, as the finite-motion check and contact queries consume
// it; implemented in spatial/ (mesh_distance: CGAL's AABB tree; sample_distance: the k-d tree)
// and by analytic surfaces in tests.
#pragma once

#include <Eigen/Core>

#include <functional>

namespace reuleaux {

/// Distance from each query point to the surface (input units). NaN means the query landed
/// outside the sampled support (beside an open scan's edge), where the surface is unknown: the
/// check does not count it.
using SurfaceDistance = std::function<Eigen::VectorXd(const Eigen::Matrix3Xd& queries)>;

}  // namespace reuleaux

namespace reuleaux {

/// A point of the surface near each query (the nearest sample of a sampled surface) and the
/// surface's unit normal there (columns in query order; NaN in both for a query with no answer).
/// What point-to-plane registration consumes: the symmetry-group search screens and refines its
/// candidate transforms with it, and measures the survivors with a SurfaceDistance.
struct NearestOnSurface {
  Eigen::Matrix3Xd points, normals;
};
using SurfaceNearest = std::function<NearestOnSurface(const Eigen::Matrix3Xd& queries)>;

/// A sampled surface with its noise averaged out, for the finite-motion check's comparison with
/// the noise floor: points on it (each the mean of many samples), and the nearest point of the
/// surface to a query, built from other samples than the points, so that the unmoved points
/// measure the floor as moved ones do.
struct FloorSurface {
  std::function<Eigen::Matrix3Xd()> points;
  SurfaceNearest nearest;
  explicit operator bool() const { return bool(points) && bool(nearest); }
};

}  // namespace reuleaux
