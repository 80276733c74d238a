#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/spatial/point_tree.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace reuleaux::spatial {

namespace {

/// The foot of q on a local plane's disc (centre c, unit normal n, radius `reach`): on the plane
/// within the disc, on its rim beyond it. False, outside the support, for a query beyond the rim
/// and more along the plane than off it: nothing is known of the surface there. The rule of both
/// distances here.
bool foot_on_disc(const Eigen::Vector3d& q, const Eigen::Vector3d& c, const Eigen::Vector3d& n, double reach, Eigen::Vector3d& foot) {
  const Eigen::Vector3d r = q - c;
  const double h = n.dot(r);
  const Eigen::Vector3d t = r - h * n;
  const double tangent = t.norm(), beyond = tangent - reach;
  if (beyond > 0 && std::abs(h) < tangent) return false;
  foot = beyond > 0 ? Eigen::Vector3d(c + t * (reach / tangent)) : Eigen::Vector3d(q - h * n);
  return true;
}

}  // namespace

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
      // Farther along the surface than twice the sample's own share reaches, and more along it than
      // off it: the query left the sampled support (beside a scan's edge), where nothing is known of
      // the surface. Off it as much as along it, it is that far from the surface.
      Eigen::Vector3d foot;
      d(i) = foot_on_disc(q.col(i), points.col(j), index->normals.col(j), 2 * index->reach(j), foot) ? (q.col(i) - foot).norm()
                                                                                                     : std::numeric_limits<double>::quiet_NaN();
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

namespace {

/// The local mean planes of averaged_surface, built at the first query.
class MeanPlanes {
 public:
  /// `queries_are_samples`: a query may be one of the samples, to be measured without itself (the
  /// whole set's distance); not for the floor's halves, whose queries are the other half's centres.
  MeanPlanes(const SurfaceSamples& samples, std::size_t anchors, bool queries_are_samples)
      : samples_(samples), anchors_(std::max<std::size_t>(anchors, 1)), queries_are_samples_(queries_are_samples) {}

  /// The foot of q on the surface and the normal there: on the plane nearest q (not one anchored at
  /// q when queries are samples), or on the rim of its disc for a query beyond it. NaN in both for a query outside
  /// the support; infinite for a non-finite query.
  void foot(const Eigen::Vector3d& q, Eigen::Vector3d& foot, Eigen::Vector3d& normal) const {
    std::call_once(built_, [this] { build(); });
    constexpr double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    // A sample is not measured by the plane anchored at it: a query is nearer its own plane's
    // centre than a moved query is to any, and the plane's tilt and curvature would matter less
    // for it. (The other planes lie as independently of it as of any point.)
    thread_local std::vector<Eigen::Index> near;
    thread_local std::vector<double> near_d2;
    const int found = plane_tree_->neighbours(q, 2, near, near_d2);
    Eigen::Index j = found > 0 ? near[0] : -1;
    if (j >= 0 && queries_are_samples_ && planes_[std::size_t(j)].anchor == q) j = found > 1 ? near[1] : -1;
    if (j < 0) {
      foot.setConstant(inf), normal.setConstant(nan);
      return;
    }
    const Plane& p = planes_[std::size_t(j)];
    if (!p.interior) {
      foot.setConstant(nan), normal.setConstant(nan);
      return;
    }
    // A query that is one of the plane's samples is measured without it (leave-one-out).
    Eigen::Vector3d sum_points = p.sum_points, sum_normals = p.sum_normals;
    int count = p.count;
    double self = 0;
    const Eigen::Index s = queries_are_samples_ ? sample_tree_->nearest(q, &self) : -1;
    if (s >= 0 && self == 0 && count > 3 && samples_.usable(s) && member(p, samples_.points.col(s))) {
      const Eigen::Vector3d ns = samples_.normals.col(s);
      sum_points -= samples_.points.col(s);
      sum_normals -= ns.dot(sum_normals) < 0 ? -ns : ns;
      --count;
    }
    normal = sum_normals.normalized();
    if (!foot_on_disc(q, sum_points / count, normal, p.reach, foot)) foot.setConstant(nan), normal.setConstant(nan);
  }

  /// The centres of the planes inside the support: the samples with their noise averaged out.
  Eigen::Matrix3Xd centres() const {
    std::call_once(built_, [this] { build(); });
    std::vector<Eigen::Index> inside;
    for (std::size_t k = 0; k < planes_.size(); ++k)
      if (planes_[k].interior) inside.push_back(Eigen::Index(k));
    Eigen::Matrix3Xd out(3, Eigen::Index(inside.size()));
    for (std::size_t k = 0; k < inside.size(); ++k) out.col(Eigen::Index(k)) = plane_tree_->points().col(inside[k]);
    return out;
  }

 private:
  // Each plane keeps its sums, so that a query which is one of its samples can be taken out.
  struct Plane {
    Eigen::Vector3d anchor, normal, sum_points = Eigen::Vector3d::Zero(), sum_normals = Eigen::Vector3d::Zero();
    int count = 0;
    double reach = 0;
    bool interior = false;
  };

  /// A plane's samples lie in a cylinder about its anchor's normal, `radius` across and `depth`
  /// either side: a ball of the noise's size would hold the samples whose noise is like the
  /// anchor's, and its mean would keep some of the anchor's own noise.
  bool member(const Plane& p, const Eigen::Vector3d& x) const {
    const Eigen::Vector3d r = x - p.anchor;
    const double h = p.normal.dot(r);
    return std::abs(h) <= depth_ && (r - h * p.normal).squaredNorm() <= radius_ * radius_;
  }

  void build() const {
    const Eigen::Index n = samples_.points.cols();
    sample_tree_ = std::make_unique<PointTree>(samples_.points);
    const double area = samples_.areas.sum();
    const double spacing = n > 0 ? std::sqrt(area / double(n)) : 0;
    const std::vector<Eigen::Index> chosen = samples_.thinned_indices(anchors_);
    const double anchor_spacing = chosen.empty() ? 0 : std::sqrt(area / double(chosen.size()));
    radius_ = std::max({2 * samples_.position_noise, 3 * spacing, 1.5 * anchor_spacing});
    depth_ = 4 * samples_.position_noise + 0.5 * radius_;
    planes_.resize(chosen.size());
#pragma omp parallel for schedule(dynamic, 64)
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      thread_local std::vector<Eigen::Index> near;
      const Eigen::Index a = chosen[k];
      Plane& p = planes_[k];
      p.anchor = samples_.points.col(a);
      if (!samples_.usable(a)) continue;
      p.normal = samples_.normals.col(a);
      sample_tree_->within(p.anchor, std::hypot(radius_, depth_), near);
      near.erase(std::remove_if(near.begin(), near.end(), [&](Eigen::Index i) { return !samples_.usable(i) || !member(p, samples_.points.col(i)); }),
                 near.end());
      for (const Eigen::Index i : near) {
        const Eigen::Vector3d ni = samples_.normals.col(i);
        p.sum_points += samples_.points.col(i);
        p.sum_normals += ni.dot(p.normal) < 0 ? -ni : ni;
      }
      p.count = int(near.size());
      if (p.count < 3) {
        p.count = 0;
        continue;
      }
      // The support: the radius of a disc with the members' RMS distance from the centre.
      const Eigen::Vector3d c = p.sum_points / p.count, m = p.sum_normals.normalized();
      double t2 = 0;
      for (const Eigen::Index i : near) {
        const Eigen::Vector3d r = samples_.points.col(i) - c;
        t2 += (r - m.dot(r) * m).squaredNorm();
      }
      p.reach = std::sqrt(2 * t2 / p.count);
      // A plane at the support's edge holds a part of a disc: its centre lies off its anchor along
      // the surface, a half disc's by 0.42 of the radius, a whole one's by chance alone by
      // radius / sqrt(2 count) RMS. Its mean is biased by the missing part, and queries beside it
      // may lie beyond what was sampled, so it answers nothing.
      const Eigen::Vector3d off = c - p.anchor;
      const double chance = 4 * radius_ / std::sqrt(2.0 * p.count);
      p.interior = (off - m.dot(off) * m).norm() < std::min(0.3 * radius_, std::max(0.2 * radius_, chance));
    }
    planes_.erase(std::remove_if(planes_.begin(), planes_.end(), [](const Plane& p) { return p.count == 0; }), planes_.end());
    Eigen::Matrix3Xd centres(3, Eigen::Index(planes_.size()));
    for (std::size_t k = 0; k < planes_.size(); ++k) centres.col(Eigen::Index(k)) = planes_[k].sum_points / planes_[k].count;
    plane_tree_ = std::make_unique<PointTree>(std::move(centres));
  }

  SurfaceSamples samples_;
  std::size_t anchors_;
  bool queries_are_samples_;
  mutable std::once_flag built_;
  mutable std::unique_ptr<PointTree> sample_tree_, plane_tree_;
  mutable std::vector<Plane> planes_;
  mutable double radius_ = 0, depth_ = 0;
};

}  // namespace

namespace {

SurfaceNearest nearest_on(std::shared_ptr<const MeanPlanes> planes) {
  return [planes](const Eigen::Matrix3Xd& q) {
    NearestOnSurface out;
    out.points.resize(3, q.cols()), out.normals.resize(3, q.cols());
#pragma omp parallel for schedule(static)
    for (Eigen::Index i = 0; i < q.cols(); ++i) {
      Eigen::Vector3d f, n;
      planes->foot(q.col(i), f, n);
      out.points.col(i) = f, out.normals.col(i) = n;
    }
    return out;
  };
}

/// Every other sample (from `first`), each standing for twice its area.
SurfaceSamples half(const SurfaceSamples& s, Eigen::Index first) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = first; i < s.points.cols(); i += 2) keep.push_back(i);
  SurfaceSamples out = s.select(keep);
  out.areas *= 2;
  return out;
}

}  // namespace

AveragedSurface averaged_surface(const SurfaceSamples& samples, std::size_t anchors) {
  const auto whole = std::make_shared<const MeanPlanes>(samples, anchors, true);
  AveragedSurface out;
  out.nearest = nearest_on(whole);
  out.distance = [nearest = out.nearest](const Eigen::Matrix3Xd& q) -> Eigen::VectorXd {
    return (q - nearest(q).points).colwise().norm().transpose();  // NaN and ∞ pass through
  };
  // The floor from two independent halves: the points are the plane centres of the odd samples,
  // the surface the planes of the even ones. A centre of the whole set would share samples with
  // the planes beside it and lie nearer them than any moved point does.
  const auto odd = std::make_shared<const MeanPlanes>(half(samples, 1), anchors / 2, false);
  out.floor.points = [odd] { return odd->centres(); };
  out.floor.nearest = nearest_on(std::make_shared<const MeanPlanes>(half(samples, 0), anchors, false));
  return out;
}

}  // namespace reuleaux::spatial
