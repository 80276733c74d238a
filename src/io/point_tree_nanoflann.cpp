// The k-d tree behind PointTree and sample_distance: nanoflann over the points' own storage.
#include <reuleaux/io/point_tree.hpp>
#include <reuleaux/io/point_cloud.hpp>

#include <nanoflann.hpp>

#include <cmath>
#include <limits>
#include <mutex>

namespace reuleaux::io {

namespace {

/// nanoflann's dataset interface over a 3 × N matrix.
struct Columns {
  Eigen::Matrix3Xd points;
  std::size_t kdtree_get_point_count() const { return std::size_t(points.cols()); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points(Eigen::Index(d), Eigen::Index(i)); }
  template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Columns>, Columns, 3, std::size_t>;

}  // namespace

struct PointTree::Impl {
  Columns data;
  std::unique_ptr<Tree> tree;
};

PointTree::PointTree(Eigen::Matrix3Xd points) {
  auto impl = std::make_shared<Impl>();
  impl->data.points = std::move(points);
  if (impl->data.points.cols() > 0) impl->tree = std::make_unique<Tree>(3, impl->data, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  impl_ = impl;
}

const Eigen::Matrix3Xd& PointTree::points() const { return impl_->data.points; }

Eigen::Index PointTree::nearest(const Eigen::Vector3d& q, double* squared_distance) const {
  if (!impl_->tree || !q.allFinite()) return -1;
  std::size_t index = 0;
  double d2 = std::numeric_limits<double>::infinity();
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &d2);
  impl_->tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
  if (squared_distance) *squared_distance = d2;
  return Eigen::Index(index);
}

int PointTree::neighbours(const Eigen::Vector3d& q, int k, std::vector<Eigen::Index>& index, std::vector<double>& squared_distance) const {
  index.resize(std::size_t(std::max(k, 0)));
  squared_distance.resize(index.size());
  if (!impl_->tree || !q.allFinite() || k <= 0) return 0;
  std::vector<std::size_t> found(index.size());
  const auto n = impl_->tree->knnSearch(q.data(), std::size_t(k), found.data(), squared_distance.data());
  for (std::size_t i = 0; i < n; ++i) index[i] = Eigen::Index(found[i]);
  return int(n);
}

int PointTree::within(const Eigen::Vector3d& q, double radius, std::vector<Eigen::Index>& index) const {
  index.clear();
  if (!impl_->tree || !q.allFinite() || !(radius > 0)) return 0;
  std::vector<std::pair<std::size_t, double>> found;
  nanoflann::SearchParams params;
  params.sorted = false;
  impl_->tree->radiusSearch(q.data(), radius * radius, found, params);  // the L2 adaptor compares squared distances
  index.reserve(found.size());
  for (const auto& f : found) index.push_back(Eigen::Index(f.first));
  return int(index.size());
}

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
      d(i) = beyond > 0 && std::abs(normal) < tangent ? std::numeric_limits<double>::quiet_NaN()
                                                       : std::sqrt(normal * normal + beyond * beyond);
    }
    return d;
  };
}

}  // namespace reuleaux::io
