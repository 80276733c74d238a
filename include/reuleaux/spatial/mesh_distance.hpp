// Distance to a triangle mesh through CGAL's AABB tree (only mesh_distance_cgal.cpp includes
// CGAL).
#pragma once

#include <reuleaux/geometry/surface_distance.hpp>
#include <reuleaux/geometry/surface.hpp>

namespace reuleaux::spatial {

/// Exact Euclidean distance from each query to the nearest face. The tree is built once and
/// shared by the returned function.
SurfaceDistance mesh_distance(const TriangleMesh& mesh);

}  // namespace reuleaux::spatial
