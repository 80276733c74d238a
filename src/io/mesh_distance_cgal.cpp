#include <reuleaux/io/mesh_distance.hpp>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace reuleaux::io {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

struct Index {
  std::vector<Triangle> triangles;  // must outlive the tree, which refers to it
  Tree tree;
};

}  // namespace

SurfaceDistance mesh_distance(const TriangleMesh& mesh) {
  auto index = std::make_shared<Index>();
  index->triangles.reserve(mesh.num_faces());
  auto P = [&](int v) { return K::Point_3(mesh.vertices(0, v), mesh.vertices(1, v), mesh.vertices(2, v)); };
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    Triangle t(P(mesh.faces(0, f)), P(mesh.faces(1, f)), P(mesh.faces(2, f)));
    if (!t.is_degenerate()) index->triangles.push_back(t);
  }
  if (index->triangles.empty()) return {};
  index->tree.insert(index->triangles.cbegin(), index->triangles.cend());
  index->tree.build();
  index->tree.accelerate_distance_queries();
  return [index](const Eigen::Matrix3Xd& q) {
    Eigen::VectorXd d(q.cols());
    // A non-finite query (moved by a wild twist) is nowhere near the surface; CGAL's traversal
    // must not see it.
    for (Eigen::Index i = 0; i < q.cols(); ++i)
      d(i) = q.col(i).allFinite() ? std::sqrt(index->tree.squared_distance(K::Point_3(q(0, i), q(1, i), q(2, i))))
                                  : std::numeric_limits<double>::infinity();
    return d;
  };
}

}  // namespace reuleaux::io
