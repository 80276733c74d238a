#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/spatial/point_tree.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace reuleaux::spatial {

SurfaceDistance sample_distance(const SurfaceSamples& samples) {
  // The tree is built at the first query: a caller whose check has nothing to check (no symmetry
  // claimed) pays nothing for it.
  struct Index {
    Eigen::Matrix3Xd points;  // until the tree is built, which then holds them
    Eigen::Matrix3Xd normals;
    Eigen::VectorXd reach;  // radius of each sample's share of the surface, sqrt(a / π)
    std::once_flag built;
    std::unique_ptr<PointTree> tree;
  };
  auto index = std::make_shared<Index>();
  index->points = samples.points;
  index->normals = samples.normals;
  index->reach = (samples.areas / M_PI).cwiseSqrt();
  return [index](const Eigen::Matrix3Xd& q) {
    std::call_once(index->built, [&] { index->tree = std::make_unique<PointTree>(std::move(index->points)); });
    const PointTree& tree = *index->tree;
    const Eigen::Matrix3Xd& points = tree.points();
    Eigen::VectorXd d(q.cols());
#pragma omp parallel for schedule(static)
    for (Eigen::Index i = 0; i < q.cols(); ++i) {
      // A query moved to infinity by a wild twist is nowhere near the surface.
      const Eigen::Index j = tree.nearest(q.col(i));
      if (j < 0) {
        d(i) = std::numeric_limits<double>::infinity();
        continue;
      }
      const Eigen::Vector3d r = q.col(i) - points.col(j);
      const double normal = index->normals.col(j).dot(r);
      const double tangent = (r - normal * index->normals.col(j)).norm();
      // Farther along the surface than the sample's own share reaches, and more along it than off it:
      // the query left the sampled support (beside a scan's edge), where nothing is known of the
      // surface. Off it as much as along it, it is that far from the surface.
      const double beyond = std::max(0.0, tangent - 2 * index->reach(j));
      d(i) = beyond > 0 && std::abs(normal) < tangent ? std::numeric_limits<double>::quiet_NaN() : std::sqrt(normal * normal + beyond * beyond);
    }
    return d;
  };
}

SurfaceNearest sample_nearest(const SurfaceSamples& samples) {
  struct Index {
    PointTree tree;
    Eigen::Matrix3Xd normals;
    Eigen::VectorXd reach;  // radius of each sample's share of the surface, sqrt(a / π)
  };
  auto index = std::make_shared<Index>(Index{PointTree(samples.points), samples.normals, (samples.areas / M_PI).cwiseSqrt()});
  return [index](const Eigen::Matrix3Xd& q) {
    NearestOnSurface out;
    out.points.setConstant(3, q.cols(), std::numeric_limits<double>::quiet_NaN());
    out.normals = out.points;
#pragma omp parallel for schedule(static) if (q.cols() > 4096)
    for (Eigen::Index i = 0; i < q.cols(); ++i) {
      const Eigen::Index j = index->tree.nearest(q.col(i));
      if (j < 0) continue;
      // The foot on the sample's tangent plane while within twice its share, else the sample itself.
      const Eigen::Vector3d p = index->tree.points().col(j), n = index->normals.col(j), r = q.col(i) - p;
      const Eigen::Vector3d foot = q.col(i) - n.dot(r) * n;
      out.points.col(i) = (foot - p).norm() <= 2 * index->reach(j) ? foot : p;
      out.normals.col(i) = n;
    }
    return out;
  };
}

}  // namespace reuleaux::spatial
