// The k-d tree behind PointTree: nanoflann over the points' own storage.
#include <reuleaux/spatial/point_tree.hpp>

#include "radix_sort.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <limits>
#include <mutex>

namespace reuleaux::spatial {

namespace {

/// nanoflann's dataset interface over a 3 × N matrix.
struct Columns {
  Eigen::Matrix3Xd points;
  std::size_t kdtree_get_point_count() const { return std::size_t(points.cols()); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points(Eigen::Index(d), Eigen::Index(i)); }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

constexpr std::size_t kLeafSize = 16;  // points per leaf (measured on 200k scans: builds a third faster than 10, queries as fast)
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Columns>, Columns, 3, std::size_t>;

/// 63-bit Morton code of a point quantised to 21 bits per axis in [lo, lo + extent].
std::uint64_t morton(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, double inv_extent) {
  const auto spread = [](std::uint64_t x) {  // the 21 low bits of x to every third bit
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffff;
    x = (x | x << 16) & 0x1f0000ff0000ff;
    x = (x | x << 8) & 0x100f00f00f00f00f;
    x = (x | x << 4) & 0x10c30c30c30c30c3;
    x = (x | x << 2) & 0x1249249249249249;
    return x;
  };
  std::uint64_t code = 0;
  for (int d = 0; d < 3; ++d) {
    const double t = (p(d) - lo(d)) * inv_extent;
    code |= spread(std::uint64_t((t > 0 ? std::min(t, 1.0) : 0.0) * 2097151.0)) << d;  // NaN → 0
  }
  return code;
}

}  // namespace

struct PointTree::Impl {
  Eigen::Matrix3Xd points;          // as given
  Columns data;                     // the same points in Morton order, which the tree indexes
  std::vector<Eigen::Index> order;  // data column j is points column order[j]
  std::unique_ptr<Tree> tree;
};

std::vector<Eigen::Index> spatial_order(const Eigen::Matrix3Xd& points) {
  const Eigen::Index n = points.cols();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index i = 0; i < n; ++i)
    if (points.col(i).allFinite()) lo = lo.cwiseMin(points.col(i)), hi = hi.cwiseMax(points.col(i));
  if (n == 0 || !(hi - lo).allFinite()) return order;
  const double extent = (hi - lo).maxCoeff();
  const double inv = extent > 0 ? 1 / extent : 0;
  std::vector<std::uint64_t> key(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) key[std::size_t(i)] = morton(points.col(i), lo, inv);  // NaN clamps to a corner
  // Points already in this order (estimate_normals hands its tree a sorted cloud) are not sorted again.
  return std::is_sorted(key.begin(), key.end()) ? order : stable_order(key);
}

// Points are stored and indexed in Morton (Z-curve) order: neighbours in space are neighbours in
// memory, so a query touches few cache lines however the input was ordered (scans come in scan
// lines, samplers in random order).
PointTree::PointTree(Eigen::Matrix3Xd points) {
  auto impl = std::make_shared<Impl>();
  impl->points = std::move(points);
  impl->order = spatial_order(impl->points);
  // Non-finite points are left out of the tree (a NaN coordinate would corrupt its splits).
  impl->order.erase(std::remove_if(impl->order.begin(), impl->order.end(), [&](Eigen::Index i) { return !impl->points.col(i).allFinite(); }),
                    impl->order.end());
  const Eigen::Index m = Eigen::Index(impl->order.size());
  impl->data.points.resize(3, m);
  for (Eigen::Index j = 0; j < m; ++j) impl->data.points.col(j) = impl->points.col(impl->order[std::size_t(j)]);
  if (m > 0) impl->tree = std::make_unique<Tree>(3, impl->data, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  impl_ = impl;
}

const Eigen::Matrix3Xd& PointTree::points() const { return impl_->points; }

Eigen::Index PointTree::nearest(const Eigen::Vector3d& q, double* squared_distance) const {
  if (!impl_->tree || !q.allFinite()) return -1;
  std::size_t index = 0;
  double d2 = std::numeric_limits<double>::infinity();
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &d2);
  impl_->tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
  if (squared_distance) *squared_distance = d2;
  return impl_->order[index];
}

int PointTree::neighbours(const Eigen::Vector3d& q, int k, std::vector<Eigen::Index>& index, std::vector<double>& squared_distance) const {
  index.resize(std::size_t(std::max(k, 0)));
  squared_distance.resize(index.size());
  if (!impl_->tree || !q.allFinite() || k <= 0) return 0;
  std::vector<std::size_t> found(index.size());
  const auto n = impl_->tree->knnSearch(q.data(), std::size_t(k), found.data(), squared_distance.data());
  for (std::size_t i = 0; i < n; ++i) index[i] = impl_->order[found[i]];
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
  for (const auto& f : found) index.push_back(impl_->order[f.first]);
  return int(index.size());
}

namespace {

/// A nanoflann result set that sums the points within the radius instead of listing them.
struct MomentsInBall {
  double radius2;
  const Eigen::Matrix3Xd& points;
  Eigen::Vector3d q;
  PointTree::Moments& m;
  bool full() const { return true; }
  double worstDist() const { return radius2; }
  bool addPoint(double d2, std::size_t index) {
    if (d2 < radius2) m.add(points.col(Eigen::Index(index)) - q);
    return true;
  }
};

}  // namespace

PointTree::Moments PointTree::ball_moments(const Eigen::Vector3d& q, double radius) const {
  Moments m;
  if (!impl_->tree || !q.allFinite() || !(radius > 0)) return m;
  MomentsInBall result{radius * radius, impl_->data.points, q, m};
  impl_->tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
  return m;
}

}  // namespace reuleaux::spatial
