// CGAL's AABB tree over a mesh's triangles, shared by the CGAL adapters of io/ (the distance for
// the finite-motion check, contact between parts). Internal: only *_cgal.cpp files include it.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <memory>
#include <vector>

namespace reuleaux::spatial::detail {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using TreeTraits = CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, TriangleIterator>>;
using Tree = CGAL::AABB_tree<TreeTraits>;

struct TriangleTree {
  std::vector<Triangle> triangles;       // must outlive the tree, which refers to it
  std::vector<Eigen::Vector3d> normals;  // unit, by winding, one per triangle
  Tree tree;
};

/// The tree over the mesh's non-degenerate faces, built, and with distance queries accelerated when
/// asked (ray and segment queries do not need it); null when no face is left.
inline std::shared_ptr<TriangleTree> triangle_tree(const TriangleMesh& mesh, bool distance_queries = true) {
  auto index = std::make_shared<TriangleTree>();
  index->triangles.reserve(mesh.num_faces());
  auto P = [&](int v) { return K::Point_3(mesh.vertices(0, v), mesh.vertices(1, v), mesh.vertices(2, v)); };
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Triangle t(P(mesh.faces(0, f)), P(mesh.faces(1, f)), P(mesh.faces(2, f)));
    if (t.is_degenerate()) continue;
    index->triangles.push_back(t);
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)), c = mesh.vertices.col(mesh.faces(2, f));
    index->normals.push_back((b - a).cross(c - a).normalized());
  }
  if (index->triangles.empty()) return nullptr;
  index->tree.insert(index->triangles.cbegin(), index->triangles.cend());
  index->tree.build();
  if (distance_queries) index->tree.accelerate_distance_queries();
  return index;
}

}  // namespace reuleaux::spatial::detail
