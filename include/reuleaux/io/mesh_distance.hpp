// Distance to a triangle mesh through CGAL's AABB tree (only src/adapters/cgal_distance.cpp
// includes CGAL).
#pragma once

#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/geometry/surface.hpp>

namespace reuleaux::io {

/// Exact Euclidean distance from each query to the nearest face. The tree is built once and
/// shared by the returned function.
SurfaceDistance mesh_distance(const TriangleMesh& mesh);

}  // namespace reuleaux::io
