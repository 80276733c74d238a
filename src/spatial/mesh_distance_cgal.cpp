#include <reuleaux/spatial/mesh_distance.hpp>

#include "triangle_tree_cgal.hpp"

#include <cmath>
#include <limits>

namespace reuleaux::spatial {

SurfaceDistance mesh_distance(const TriangleMesh& mesh) {
  using detail::K;
  const auto index = detail::triangle_tree(mesh);
  if (!index) return {};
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

}  // namespace reuleaux::spatial
