// The symmetry group up to details (group.hpp). The search, in the order it runs:
//   1. the continuous pair the decision found, kept when its finite motions pass the deviation
//      bound; on a part the decision calls none, a rotation about the weakest motion's axis (or the
//      axis of a near-degenerate inertia) tried at generic angles: a body of revolution up to details;
//   2. finite rotations about candidate axes through the centroid (inertia axes, peaks of the
//      normals' distribution, directions to the farthest points, the decision's weak motions, hint
//      axes), screened on a few samples, refined by point-to-plane registration of the surface onto
//      itself (the Gauss-Newton step solves with the moment matrix of the moved samples' normal
//      lines, Σ w wᵀ: the same algebra as the decision), snapped back to a rotation of the exact
//      angle 2π/N about a line, and measured; half-turns across the main axis by a scan;
//   3. the group generated, by closure in SO(3) about the common centre, every new element refined
//      and measured on its own, a generator whose closure is not a finite rotation group or whose
//      elements fail rejected;
//   4. one improper element (a mirror, rotoreflection or the inversion), then its coset h·G, each
//      element refined and measured.
#include <reuleaux/symmetry/group.hpp>
#include <reuleaux/lie/se3.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace reuleaux {
namespace {

using Map = Eigen::Matrix4d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Map make_map(const Mat3& R, const Vec3& t) {
  Map g = Map::Identity();
  g.topLeftCorner<3, 3>() = R, g.topRightCorner<3, 1>() = t;
  return g;
}
Mat3 linear(const Map& g) { return g.topLeftCorner<3, 3>(); }
Vec3 offset(const Map& g) { return g.topRightCorner<3, 1>(); }
/// A map that fixes c with linear part R: x ↦ R (x − c) + c.
Map about_point(const Mat3& R, const Vec3& c) { return make_map(R, c - R * c); }
Mat3 rotation_matrix(const Vec3& a, double angle) { return Eigen::AngleAxisd(angle, a.normalized()).toRotationMatrix(); }
Mat3 mirror_matrix(const Vec3& n) { return Mat3::Identity() - 2 * n.normalized() * n.normalized().transpose(); }

Map element_map(ElementKind kind, const Vec3& direction, const Vec3& point, double angle) {
  switch (kind) {
    case ElementKind::rotation: return about_point(rotation_matrix(direction, angle), point);
    case ElementKind::mirror: return about_point(mirror_matrix(direction), point);
    case ElementKind::rotoreflection: return about_point(rotation_matrix(direction, angle) * mirror_matrix(direction), point);
    case ElementKind::inversion: return about_point(-Mat3::Identity(), point);
  }
  return Map::Identity();
}

Eigen::Matrix3Xd apply(const Map& g, const Eigen::Matrix3Xd& x) { return (linear(g) * x).colwise() + offset(g); }

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = std::size_t(std::clamp(q * double(v.size() - 1), 0.0, double(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

/// The rational p/N nearest a fraction of a turn, N ≤ max_order; N (the order of the rotation by
/// that angle) or 0 when nothing is within 1e-4 turns.
int order_of_turn(double turns, int max_order) {
  for (int n = 1; n <= max_order; ++n)
    if (std::abs(turns * n - std::round(turns * n)) < 1e-4 * n) return n;
  return 0;
}

/// The point on the line (p, a) nearest q.
Vec3 nearest_on_line(const Vec3& p, const Vec3& a, const Vec3& q) { return p + (q - p).dot(a) * a; }

/// The axis (unit) and angle in [0, π] of a rotation matrix.
std::pair<Vec3, double> axis_and_angle(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return {aa.axis(), aa.angle()};
}
/// A point of the fixed line of a proper rotation g (angle > 0) with axis a: (I − R) c = t − (a·t) a
/// in least squares, moved along the axis to be nearest `near`.
Vec3 fixed_point(const Map& g, const Vec3& a, const Vec3& near) {
  const Mat3 R = linear(g);
  const Vec3 t = offset(g);
  const Mat3 A = Mat3::Identity() - R;
  Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(1e-8);
  Vec3 c = svd.solve(a.isZero() ? t : Vec3(t - t.dot(a) * a));
  return a.isZero() ? c : nearest_on_line(c, a, near);
}

/// Unit directions along a Fibonacci spiral over the sphere.
std::vector<Vec3> sphere_directions(int n) {
  std::vector<Vec3> out;
  for (int k = 0; k < n; ++k) {
    const double z = 1 - 2 * (k + 0.5) / n, r = std::sqrt(std::max(0.0, 1 - z * z)), phi = k * M_PI * (3 - std::sqrt(5.0));
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

}  // namespace

const char* to_string(ElementKind k) {
  switch (k) {
    case ElementKind::rotation: return "rotation";
    case ElementKind::mirror: return "mirror";
    case ElementKind::rotoreflection: return "rotoreflection";
    case ElementKind::inversion: return "inversion";
  }
  return "rotation";
}

SymmetryElement describe_isometry(const Map& g, const Vec3& near, int max_order) {
  SymmetryElement e;
  e.transform = g;
  const Mat3 R = linear(g);
  if (R.determinant() > 0) {
    const auto [a, angle] = axis_and_angle(R);
    e.kind = ElementKind::rotation, e.direction = a, e.angle = angle;
    e.point = fixed_point(g, a, near);
    e.order = order_of_turn(angle / (2 * M_PI), max_order);
    return e;
  }
  // −R is proper: the half-turn about n for a mirror of normal n, the identity for the inversion,
  // a rotation by π + φ about a for the rotoreflection by φ about a.
  const auto [a, psi] = axis_and_angle(Mat3(-R));
  // Within a milliradian: what a refined map of either kind comes out as.
  if (psi > M_PI - 1e-3) {
    e.kind = ElementKind::mirror, e.direction = a, e.order = 2;
    const double d = a.dot(offset(g)) / 2;  // x ↦ x − 2 (n·x − d) n
    e.point = near - (a.dot(near) - d) * a;
  } else if (psi < 1e-3) {
    e.kind = ElementKind::inversion, e.order = 2, e.point = offset(g) / 2;
  } else {
    e.kind = ElementKind::rotoreflection, e.direction = -a, e.angle = M_PI - psi;
    e.point = (Mat3::Identity() - R).inverse() * offset(g);
    const int n = order_of_turn(e.angle / (2 * M_PI), max_order);
    e.order = n == 0 ? 0 : std::lcm(2, n);
  }
  return e;
}

double point_set_diameter(const Eigen::Matrix3Xd& points) {
  const Eigen::Index n = points.cols();
  if (n < 2) return 0;
  // Extremes along 400 directions (200 lines, both ends), then every pair of them.
  std::vector<Eigen::Index> extreme;
  for (const Vec3& d : sphere_directions(400)) {
    Eigen::Index hi = 0;
    (points.transpose() * d).maxCoeff(&hi);
    extreme.push_back(hi);
  }
  std::sort(extreme.begin(), extreme.end());
  extreme.erase(std::unique(extreme.begin(), extreme.end()), extreme.end());
  double best = 0;
  Eigen::Index ia = 0, ib = 0;
  for (std::size_t i = 0; i < extreme.size(); ++i)
    for (std::size_t j = i + 1; j < extreme.size(); ++j)
      if (const double d = (points.col(extreme[i]) - points.col(extreme[j])).squaredNorm(); d > best) best = d, ia = extreme[i], ib = extreme[j];
  // Polish: the farthest point from either end, while that lengthens the pair.
  for (int round = 0; round < 4; ++round) {
    Eigen::Index fa = 0, fb = 0;
    const double da = (points.colwise() - points.col(ia)).colwise().squaredNorm().maxCoeff(&fa);
    const double db = (points.colwise() - points.col(ib)).colwise().squaredNorm().maxCoeff(&fb);
    if (da <= best && db <= best) break;
    if (da >= db)
      best = da, ib = fa;
    else
      best = db, ia = fb;
  }
  return std::sqrt(best);
}

Deviation measure_deviation(const Map& g, const Eigen::Matrix3Xd& points, const SurfaceDistance& distance, double diameter,
                            Eigen::VectorXd* distances) {
  Deviation d;
  if (points.cols() == 0 || diameter <= 0) return d;
  const Eigen::VectorXd dist = distance(apply(g, points));
  if (distances) *distances = dist;
  std::vector<double> v;
  v.reserve(std::size_t(dist.size()));
  double sq = 0;
  for (Eigen::Index i = 0; i < dist.size(); ++i)
    if (!std::isnan(dist(i))) v.push_back(dist(i)), sq += dist(i) * dist(i);
  d.judged = double(v.size()) / double(dist.size());
  if (v.empty()) return d;
  d.rms = std::sqrt(sq / double(v.size())) / diameter;
  d.max = *std::max_element(v.begin(), v.end()) / diameter;
  d.p99 = quantile(std::move(v), 0.99) / diameter;
  return d;
}

namespace {

/// A candidate rotation axis: a line and the highest order worth trying on it.
struct Candidate {
  Vec3 point, direction;
  int max_order = 6;
};

/// The points a deviation is measured on: samples spread by area (the first `area_count`, which
/// the breaking regions are made of; `area_index` their indices in the samples) and a mesh's
/// vertices after them.
struct Measure {
  Eigen::Matrix3Xd points;
  Eigen::Index area_count = 0;
  std::vector<Eigen::Index> area_index;
};

Measure make_measure(const SurfaceSamples& samples, const Eigen::Matrix3Xd& vertices, std::size_t n) {
  Measure m;
  m.area_index = samples.thinned_indices(n);
  m.area_count = Eigen::Index(m.area_index.size());
  const Eigen::Index nv = std::min<Eigen::Index>(vertices.cols(), Eigen::Index(n));
  m.points.resize(3, m.area_count + nv);
  for (Eigen::Index k = 0; k < m.area_count; ++k) m.points.col(k) = samples.points.col(m.area_index[std::size_t(k)]);
  for (Eigen::Index k = 0; k < nv; ++k) m.points.col(m.area_count + k) = vertices.col(Eigen::Index(double(k) * double(vertices.cols()) / double(nv)));
  return m;
}

int most_common(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  int best = -1;
  std::size_t best_count = 0;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j < v.size() && v[j] == v[i]) ++j;
    if (j - i > best_count) best = v[i], best_count = j - i;
    i = j;
  }
  return best;
}

struct Assessment {
  Deviation deviation;
  std::vector<BreakingRegion> breaking;
};

/// Everything the search shares.
class Search {
 public:
  Search(const SurfaceSamples& samples, const Eigen::Matrix3Xd& vertices, const SurfaceDistance& distance, const SurfaceNearest& nearest,
         const GroupOptions& o, const std::vector<int>& sample_patch)
      : distance_(distance), nearest_(nearest), o_(o), sample_patch_(sample_patch) {
    search_ = samples.thinned(o.search_points);
    // Interleaved, so that the first 16 screening points already spread over the surface.
    screen_ = reorder_spread(samples.thinned(64).points);
    measure_ = make_measure(samples, vertices, o.measure_points);
    element_measure_ = make_measure(samples, vertices, o.element_points);
    diameter_ = point_set_diameter(vertices.cols() > 0 ? vertices : samples.points);
    total_area_ = samples.areas.sum();
    centroid_ = (samples.points * samples.areas) / total_area_;
    const double noise = std::max(o.position_noise, samples.position_noise);
    bound_ = o.max_deviation + (diameter_ > 0 ? 4 * noise / diameter_ : 0);
  }

  double diameter() const { return diameter_; }
  double bound() const { return bound_; }
  const Vec3& centroid() const { return centroid_; }
  const SurfaceSamples& search_samples() const { return search_; }
  std::size_t screened() const { return screened_; }

  /// Whether g is worth refining: the 90th percentile of the moved screening points' distances to
  /// the nearest samples' tangent planes within 1.5 bounds (at least 2 % of the diameter, above the
  /// planes' own floor beside creases; first
  /// on 16 of them, then on all 64). A map that holds to the bound on 99 % of the surface has its
  /// 90th percentile under it, even a few degrees off; a median test would pass nearly any
  /// rotation of a compact part at a loose bound.
  bool screen(const Map& g, double* score = nullptr) {
    ++screened_;
    const double limit = std::max(1.5 * bound_, 0.02) * diameter_;
    for (const Eigen::Index count : {Eigen::Index(16), screen_.cols()}) {
      const Eigen::Matrix3Xd y = apply(g, screen_.leftCols(std::min(count, screen_.cols())));
      const NearestOnSurface nn = nearest_(y);
      std::vector<double> v;
      for (Eigen::Index i = 0; i < y.cols(); ++i)
        if (const double d = (y.col(i) - nn.points.col(i)).norm(); std::isfinite(d)) v.push_back(d);
      const double p90 = quantile(v, 0.9);
      if (double(v.size()) < 0.5 * double(y.cols()) || p90 > limit) return false;
      if (score) *score = p90;
    }
    return true;
  }

  /// Whether a refined g is worth measuring in full: first the 90th percentile of the search
  /// samples' distances to the nearest samples' tangent planes within 3 bounds (cheap, also far off
  /// the surface, where the exact distance is slow), then the 95th percentile of the exact
  /// distances of 128 measure points within 1.5 bounds (the tangent planes are no measure at this
  /// precision: beside a crease the nearest sample may lie across it).
  bool promising(const Map& g) const {
    {
      const Eigen::Matrix3Xd y = apply(g, search_.points);
      const NearestOnSurface nn = nearest_(y);
      std::vector<double> v;
      for (Eigen::Index i = 0; i < y.cols(); ++i)
        if (const double d = (y.col(i) - nn.points.col(i)).norm(); std::isfinite(d)) v.push_back(d);
      if (double(v.size()) < 0.5 * double(y.cols()) || quantile(v, 0.9) > 3 * bound_ * diameter_) return false;
    }
    const Measure& m = element_measure_;
    const Eigen::Index n = std::min<Eigen::Index>(m.area_count, 128);
    if (n == 0) return false;
    Eigen::Matrix3Xd probe(3, n);  // spread over the surface: every (count / n)-th
    for (Eigen::Index k = 0; k < n; ++k) probe.col(k) = m.points.col(k * m.area_count / n);
    const Eigen::VectorXd d = distance_(apply(g, probe));
    std::vector<double> v;
    for (Eigen::Index i = 0; i < d.size(); ++i)
      if (!std::isnan(d(i))) v.push_back(d(i));
    return double(v.size()) >= 0.5 * double(n) && quantile(v, 0.95) <= 1.5 * bound_ * diameter_;
  }

  /// Point-to-plane registration of the surface onto itself from g, each step snapped back to
  /// an element of the given kind and angle (the angle of rotations and rotoreflections is
  /// fixed; axes, normals and centres move). Returns false when the map degenerates.
  bool refine(Map& g, ElementKind kind, double angle) const {
    const double L = std::max(diameter_ / 2, 1e-300);
    for (int iteration = 0; iteration < 8; ++iteration) {
      const Eigen::Matrix3Xd y = apply(g, search_.points);
      const NearestOnSurface nn = nearest_(y);
      std::vector<double> gap(std::size_t(y.cols()));
      for (Eigen::Index i = 0; i < y.cols(); ++i) {
        const double d = (y.col(i) - nn.points.col(i)).norm();
        gap[std::size_t(i)] = std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
      }
      // Trimmed: samples much farther than the rest are details the symmetry does not hold for.
      const double trim = std::max(3 * quantile(gap, 0.5), 0.5 * bound_ * diameter_);
      Matrix6<double> H = Matrix6<double>::Zero();
      Vector6<double> b = Vector6<double>::Zero();
      for (Eigen::Index i = 0; i < y.cols(); ++i) {
        if (!(gap[std::size_t(i)] <= trim) || !nn.normals.col(i).allFinite()) continue;
        const Vec3 m = nn.normals.col(i);
        const Vec3 yn = (y.col(i) - centroid_) / L;
        Vector6<double> w;
        w << yn.cross(m), m;  // the normal line at the moved sample, in the normalised frame
        const double r = m.dot(y.col(i) - nn.points.col(i)) / L;
        H.noalias() += w * w.transpose(), b += w * r;
      }
      if (H.trace() <= 0) return false;
      // Levenberg damping: the directions the surface leaves free (its continuous symmetries)
      // stay where they are.
      H.diagonal().array() += 1e-6 * H.trace();
      const Vector6<double> xi = -H.ldlt().solve(b);
      if (!xi.allFinite()) return false;
      const Twist<double> step(Vec3(xi.head<3>()), Vec3(L * xi.tail<3>() - xi.head<3>().cross(centroid_)));
      g = exp(step).matrix() * g;
      if (!snap(g, kind, angle)) return false;
      if (xi.norm() < 1e-7) break;
    }
    return true;
  }

  /// How far g moves the surface and the regions it moves farther than the rest: area samples
  /// beyond max(¼ max_deviation, 4 × median), linked when within three sample spacings. `full`:
  /// the full measure (generators, continuous motions), else the smaller element measure.
  Assessment assess(const Map& g, bool full) const {
    const Measure& m = full ? measure_ : element_measure_;
    Assessment out;
    const Eigen::Index n = m.area_count;
    Eigen::VectorXd distances;
    out.deviation = measure_deviation(g, m.points, distance_, diameter_, &distances);
    if (!holds(out.deviation) || n == 0) return out;
    const Eigen::VectorXd moved_by = distances.head(n).unaryExpr([](double d) { return std::isnan(d) ? 0.0 : d; });
    std::vector<double> area_distances;
    for (Eigen::Index i = 0; i < n; ++i)
      if (!std::isnan(distances(i))) area_distances.push_back(distances(i));
    const double cut = std::max(0.25 * o_.max_deviation * diameter_, 4 * quantile(area_distances, 0.5));
    std::vector<Eigen::Index> far;
    for (Eigen::Index i = 0; i < n; ++i)
      if (moved_by(i) > cut) far.push_back(i);
    if (far.empty()) return out;
    // Keep the clustering quadratic in a bounded count; each kept sample then stands for more.
    const double weight = double(far.size()) / double(std::min<std::size_t>(far.size(), 2000)) / double(n);
    if (far.size() > 2000) {
      std::vector<Eigen::Index> kept;
      for (std::size_t k = 0; kept.size() < 2000; ++k) kept.push_back(far[k * far.size() / 2000]);
      far.swap(kept);
    }
    const double link = 3 * std::sqrt(total_area_ / double(n));
    std::vector<std::size_t> parent(far.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto root = [&](std::size_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    for (std::size_t i = 0; i < far.size(); ++i)
      for (std::size_t j = i + 1; j < far.size(); ++j)
        if ((m.points.col(far[i]) - m.points.col(far[j])).squaredNorm() < link * link) parent[root(i)] = root(j);
    std::vector<std::vector<Eigen::Index>> members(far.size());
    for (std::size_t i = 0; i < far.size(); ++i) members[root(i)].push_back(far[i]);
    for (const auto& region : members) {
      if (region.empty()) continue;
      BreakingRegion r;
      Vec3 c = Vec3::Zero();
      std::vector<int> patches;
      for (Eigen::Index k : region) {
        c += m.points.col(k), r.deviation = std::max(r.deviation, moved_by(k) / diameter_);
        if (!sample_patch_.empty()) patches.push_back(sample_patch_[std::size_t(m.area_index[std::size_t(k)])]);
      }
      r.center = c / double(region.size());
      for (Eigen::Index k : region) r.radius = std::max(r.radius, (m.points.col(k) - r.center).norm());
      r.area_fraction = weight * double(region.size());
      r.patch = most_common(patches);
      out.breaking.push_back(r);
    }
    std::sort(out.breaking.begin(), out.breaking.end(),
              [](const BreakingRegion& a, const BreakingRegion& b) { return a.area_fraction > b.area_fraction; });
    if (out.breaking.size() > 5) out.breaking.resize(5);
    return out;
  }
  /// Several maps (a continuous motion's finite steps): each on the element measure, then the worst
  /// of them, when all hold, on the full measure.
  Assessment assess_worst(const std::vector<Map>& maps) const {
    // The worst: the largest p99, ties (within a millionth of the bound) to the least judged share,
    // so that rounding never picks another step.
    std::size_t worst = 0;
    Deviation w;
    w.p99 = -1;
    for (std::size_t k = 0; k < maps.size(); ++k) {
      const Deviation d = assess(maps[k], false).deviation;
      if (!holds(d)) return Assessment{d, {}};
      const bool tie = std::abs(d.p99 - w.p99) <= 1e-6 * bound_;
      if ((!tie && d.p99 > w.p99) || (tie && d.judged < w.judged - 1e-9)) w = d, worst = k;
    }
    return assess(maps[worst], true);
  }
  bool holds(const Deviation& d) const { return d.judged >= 0.5 && d.p99 <= bound_; }

 private:
  /// Snaps g to the nearest map of the kind: a rotation by `angle` about g's axis through g's
  /// fixed line (its slide along the axis dropped), a mirror in g's plane, and so on.
  bool snap(Map& g, ElementKind kind, double angle) const {
    if (!g.allFinite()) return false;
    // Re-orthogonalise first: the composed steps drift.
    Eigen::JacobiSVD<Mat3> svd(linear(g), Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Mat3 R = svd.matrixU() * svd.matrixV().transpose();
    const Vec3 t = offset(g);
    if ((R.determinant() > 0) != (kind == ElementKind::rotation)) return false;
    switch (kind) {
      case ElementKind::rotation: {
        const auto [a, turned] = axis_and_angle(R);
        if (turned < 1e-3) return false;
        g = element_map(kind, a, fixed_point(make_map(R, t), a, centroid_), angle);
        return true;
      }
      case ElementKind::mirror: {
        // The normal: R's eigenvector of eigenvalue −1; the plane n·x = n·t / 2.
        Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (R + R.transpose()));
        const Vec3 n = es.eigenvectors().col(0);
        g = element_map(kind, n, Vec3(centroid_ - (n.dot(centroid_) - n.dot(t) / 2) * n), 0);
        return true;
      }
      case ElementKind::rotoreflection: {
        // −R is the rotation by π − angle about −direction (describe_isometry).
        const Vec3 a = -axis_and_angle(Mat3(-R)).first;
        g = element_map(kind, a, Vec3((Mat3::Identity() - R).fullPivLu().solve(t)), angle);
        return true;
      }
      case ElementKind::inversion: g = element_map(kind, Vec3::Zero(), Vec3(t / 2), 0); return true;
    }
    return false;
  }

  /// Bit-reversed order, so that every prefix spreads along the (spatially ordered) samples.
  static Eigen::Matrix3Xd reorder_spread(const Eigen::Matrix3Xd& p) {
    const Eigen::Index n = p.cols();
    std::vector<std::pair<unsigned, Eigen::Index>> key;
    for (Eigen::Index i = 0; i < n; ++i) {
      unsigned x = unsigned(i), r = 0;
      for (int b = 0; b < 16; ++b) r = (r << 1) | ((x >> b) & 1u);
      key.emplace_back(r, i);
    }
    std::sort(key.begin(), key.end());
    Eigen::Matrix3Xd out(3, n);
    for (Eigen::Index k = 0; k < n; ++k) out.col(k) = p.col(key[std::size_t(k)].second);
    return out;
  }

  const SurfaceDistance& distance_;
  const SurfaceNearest& nearest_;
  const GroupOptions& o_;
  const std::vector<int>& sample_patch_;
  SurfaceSamples search_;
  Eigen::Matrix3Xd screen_;
  Measure measure_, element_measure_;
  double diameter_ = 0, total_area_ = 0, bound_ = 0;
  Vec3 centroid_ = Vec3::Zero();
  std::size_t screened_ = 0;
};

/// Directions worth trying as axes: principal axes of the area's second moment (with whether the
/// other two moments nearly agree, which any axis of order ≥ 3 forces), the peaks of the
/// distribution of normals (faces of a polyhedron), and directions to the farthest samples
/// (its corners, a gear's teeth).
struct Directions {
  std::vector<std::pair<Vec3, bool>> principal;  ///< (axis, degenerate pair about it)
  std::vector<Vec3> normal_peaks, extremes;
};

Directions candidate_directions(const SurfaceSamples& s, const Vec3& c) {
  Directions out;
  Mat3 M = Mat3::Zero();
  double A = 0;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const Vec3 y = s.points.col(i) - c;
    M += s.areas(i) * y * y.transpose(), A += s.areas(i);
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es(M / A);
  const Eigen::Vector3d ev = es.eigenvalues();
  const double scale = std::max(ev.maxCoeff(), 1e-300);
  for (int k = 0; k < 3; ++k) {
    const double a = ev((k + 1) % 3), b = ev((k + 2) % 3);
    out.principal.emplace_back(es.eigenvectors().col(k), std::abs(a - b) < 0.05 * scale);
  }

  // Normals binned over a hemisphere (n and −n are one direction), peaks kept by weight.
  const std::vector<Vec3> bins = sphere_directions(1200);
  std::vector<double> weight(bins.size(), 0);
  std::vector<int> bin_of(std::size_t(s.points.cols()), -1);
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const Vec3 n = s.normals.col(i);
    int best = 0;
    double best_dot = -1;
    for (std::size_t b = 0; b < bins.size(); ++b)
      if (const double d = std::abs(bins[b].dot(n)); d > best_dot) best_dot = d, best = int(b);
    weight[std::size_t(best)] += s.areas(i), bin_of[std::size_t(i)] = best;
  }
  std::vector<std::size_t> order(bins.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weight[a] > weight[b]; });
  const double cone = std::cos(12 * M_PI / 180);
  for (std::size_t b : order) {
    if (weight[b] < 0.01 * A || out.normal_peaks.size() >= 10) break;
    bool local_max = true;
    for (std::size_t o = 0; o < bins.size() && local_max; ++o)
      if (o != b && std::abs(bins[o].dot(bins[b])) > cone && weight[o] > weight[b]) local_max = false;
    if (!local_max) continue;
    // The peak's direction: the principal direction of the normals near it.
    Mat3 N = Mat3::Zero();
    for (Eigen::Index i = 0; i < s.points.cols(); ++i)
      if (std::abs(bins[std::size_t(bin_of[std::size_t(i)])].dot(bins[b])) > cone) N += s.areas(i) * s.normals.col(i) * s.normals.col(i).transpose();
    Eigen::SelfAdjointEigenSolver<Mat3> ns(N);
    out.normal_peaks.push_back(ns.eigenvectors().col(2));
  }

  // The farthest samples, as directions from the centre, at least 15° apart.
  std::vector<std::pair<double, Eigen::Index>> far;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) far.emplace_back((s.points.col(i) - c).norm(), i);
  std::sort(far.begin(), far.end(), std::greater<>());
  const double apart = std::cos(15 * M_PI / 180);
  for (std::size_t k = 0; k < far.size() && k < far.size() / 5 + 1 && out.extremes.size() < 10; ++k) {
    const Vec3 d = (s.points.col(far[k].second) - c).normalized();
    if (!d.allFinite()) continue;
    if (std::none_of(out.extremes.begin(), out.extremes.end(), [&](const Vec3& e) { return std::abs(e.dot(d)) > apart; })) out.extremes.push_back(d);
  }
  return out;
}

/// The finite rotation group generated, in SO(3): the closure under products, or empty when it
/// exceeds 60 elements (no finite rotation group of the kinds sought is larger).
std::vector<Mat3> closure(const std::vector<Mat3>& generators) {
  std::vector<Mat3> group = {Mat3::Identity()};
  auto known = [&](const Mat3& R) { return std::any_of(group.begin(), group.end(), [&](const Mat3& G) { return (G - R).norm() < 0.08; }); };
  for (std::size_t i = 0; i < group.size(); ++i)
    for (const Mat3& g : generators) {
      const Mat3 p = group[i] * g;
      if (!known(p)) {
        group.push_back(p);
        if (group.size() > 60) return {};
      }
    }
  return group;
}

/// The name of a finite rotation group from its elements' orders and axes, or empty when it is
/// none of C_N, D_N, T, O, I (then the generators disagree).
std::string group_name(const std::vector<Mat3>& group) {
  const std::size_t n = group.size();
  if (n == 1) return "C1";
  std::vector<Vec3> axes;
  int order2 = 0, order3 = 0, order4 = 0, order5 = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const auto [a, angle] = axis_and_angle(group[i]);
    const int k = order_of_turn(angle / (2 * M_PI), 120);
    order2 += k == 2, order3 += k == 3, order4 += k == 4, order5 += k == 5;
    if (std::none_of(axes.begin(), axes.end(), [&](const Vec3& b) { return std::abs(b.dot(a)) > 0.999; })) axes.push_back(a);
  }
  if (axes.size() == 1) return "C" + std::to_string(n);
  if (n == 12 && order3 == 8 && order2 == 3) return "T";
  if (n == 24 && order4 == 6) return "O";
  if (n == 60 && order5 == 24) return "I";
  if (n % 2 == 0 && n >= 4 && order2 >= int(n / 2)) return "D" + std::to_string(n / 2);
  return {};
}

}  // namespace

SymmetryGroup find_symmetry_group(const SurfaceSamples& samples, const Eigen::Matrix3Xd& vertices, const Analysis& analysis,
                                  const SurfaceDistance& distance, const SurfaceNearest& nearest, const GroupOptions& o, const GroupHints& hints) {
  SymmetryGroup group;
  if (samples.size() < 4 || !distance || !nearest) return group;
  Search search(samples, vertices, distance, nearest, o, hints.sample_patch);
  group.diameter = search.diameter();
  group.bound = search.bound();
  const Vec3 c0 = search.centroid();
  group.center = c0;
  if (!(group.diameter > 0)) return group;

  // 1. The continuous part: the decision's pair, measured at finite motions.
  ContinuousSymmetry& cont = group.continuous;
  const Symmetry& sym = analysis.symmetry();
  const std::vector<double> turns = {0.1, 0.25, 0.382, 0.5};  // fractions of a turn: generic, a quarter, golden, a half
  // About an axis outside the part (farther than half the diameter from the centroid: an arc of a
  // large ring, a scan's sheet) a fraction of a turn carries the part bodily off itself; there the
  // rotation is measured as the translations and screws below are, by steps that move the centroid
  // by up to 1 % of the diameter (what an open end leaves behind).
  auto rotation_maps = [&](const Vec3& a, const Vec3& p) {
    std::vector<Map> maps;
    const Vec3 r = c0 - p, d = a.normalized();
    const double reach = (r - r.dot(d) * d).norm();
    if (reach > 0.5 * group.diameter) {
      for (double f : {0.25, 0.5, 1.0}) maps.push_back(element_map(ElementKind::rotation, a, p, f * 0.01 * group.diameter / reach));
    } else {
      for (double f : turns) maps.push_back(element_map(ElementKind::rotation, a, p, 2 * M_PI * f));
    }
    return maps;
  };
  auto translation = [&](const Vec3& d) { return make_map(Mat3::Identity(), 0.01 * group.diameter * d.normalized()); };
  std::vector<Map> continuous_maps;
  switch (sym.pair) {
    case LowerPair::revolute:
    case LowerPair::cylindrical:
      cont.direction = sym.axis_direction, cont.point = nearest_on_line(sym.axis_point, sym.axis_direction, c0);
      continuous_maps = rotation_maps(cont.direction, cont.point);
      if (sym.pair == LowerPair::cylindrical) continuous_maps.push_back(translation(cont.direction));
      break;
    case LowerPair::helical:
      cont.direction = sym.axis_direction, cont.point = nearest_on_line(sym.axis_point, sym.axis_direction, c0), cont.pitch = sym.pitch;
      // Screws that move the fastest point (at most half the diameter from the axis) by up to 1 % of
      // the diameter, as the translations below: a finite thread's or spring's ends move along
      // the helix by that much, whatever else holds.
      for (double f : {0.25, 0.5, 1.0}) {
        const double speed = std::hypot(group.diameter / 2, sym.pitch / (2 * M_PI));  // per rad
        const double angle = f * 0.01 * group.diameter / speed;
        Map g = element_map(ElementKind::rotation, cont.direction, cont.point, angle);
        g.topRightCorner<3, 1>() += angle / (2 * M_PI) * sym.pitch * cont.direction;
        continuous_maps.push_back(g);
      }
      break;
    case LowerPair::spherical:
      cont.point = sym.center;
      for (int k = 0; k < 3; ++k)
        continuous_maps.push_back(element_map(ElementKind::rotation, Mat3::Identity().col(k), sym.center, 2 * M_PI * turns[std::size_t(k)]));
      break;
    case LowerPair::prismatic:
      cont.direction = sym.direction, cont.point = c0;
      continuous_maps.push_back(translation(sym.direction));
      break;
    case LowerPair::planar: {
      cont.direction = sym.normal, cont.point = nearest_on_line(sym.point, sym.normal, c0);
      const auto [e1, e2] = perpendicular_basis(Vec3(sym.normal));
      continuous_maps = rotation_maps(cont.direction, cont.point);
      continuous_maps.push_back(translation(e1)), continuous_maps.push_back(translation(e2));
      break;
    }
    default: break;
  }
  if (!continuous_maps.empty()) {
    const Assessment a = search.assess_worst(continuous_maps);
    if (search.holds(a.deviation)) {
      cont.pair = sym.pair, cont.exact = true, cont.deviation = a.deviation, cont.breaking = a.breaking;
    } else {  // the decision's pair fails its finite motions at this bound
      group.rejected = cont;
      group.rejected.pair = sym.pair, group.rejected.exact = true, group.rejected.deviation = a.deviation, group.rejected.breaking = a.breaking;
      cont = ContinuousSymmetry{};
    }
  }

  // Candidate axes. Those that may carry high orders: the decision's weak rotations, the hints, a
  // principal axis about which the other two moments agree (any axis of order ≥ 3 forces that).
  const Directions dirs = candidate_directions(search.search_samples(), c0);
  std::vector<Candidate> primary, secondary;
  for (const WeakMotion& w : analysis.classification.weak_motions) {
    if (w.corrected > 0.25 || w.twist.omega().norm() < 1e-9) continue;  // near-symmetries: 0.07–0.22 rad on the household and industrial parts tried
    const Vec3 a = w.twist.omega().normalized();
    const Vec3 p = a.cross(Vec3(w.twist.v())) / w.twist.omega().norm();  // the screw axis's point nearest the origin
    const Vec3 q = nearest_on_line(p, a, c0);
    if ((q - c0).norm() < 0.25 * group.diameter) primary.push_back({q, a, o.max_order});
    if (primary.size() >= 2) break;
  }
  for (const auto& [p, a] : hints.axes)
    if (a.norm() > 0) primary.push_back({nearest_on_line(p, a.normalized(), c0), a.normalized(), o.max_order});
  for (const auto& [a, degenerate] : dirs.principal) (degenerate ? primary : secondary).push_back({c0, a, degenerate ? o.max_order : 6});
  for (const Vec3& a : dirs.normal_peaks) secondary.push_back({c0, a, 6});
  for (const Vec3& a : dirs.extremes) secondary.push_back({c0, a, 6});
  std::vector<Candidate> candidates;  // without repeats: within 3° and 1 % of the diameter of one before
  for (const auto* list : {&primary, &secondary})
    for (const Candidate& c : *list)
      if (std::none_of(candidates.begin(), candidates.end(), [&](const Candidate& d) {
            return std::abs(d.direction.dot(c.direction)) > std::cos(3 * M_PI / 180) &&
                   (nearest_on_line(d.point, d.direction, c.point) - c.point).norm() < 0.01 * group.diameter;
          }))
        candidates.push_back(c);

  // On a part the decision calls none: a rotation up to details about a primary axis.
  if (cont.pair == LowerPair::none)
    for (const Candidate& c : primary) {
      std::vector<Map> maps = rotation_maps(c.direction, c.point);
      if (!std::all_of(maps.begin(), maps.end(), [&](const Map& g) { return search.screen(g); })) continue;
      Map g = element_map(ElementKind::rotation, c.direction, c.point, M_PI / 2);
      if (!search.refine(g, ElementKind::rotation, M_PI / 2) || !search.promising(g)) continue;
      const SymmetryElement e = describe_isometry(g, c0);
      maps = rotation_maps(e.direction, e.point);
      const Assessment a = search.assess_worst(maps);
      if (!search.holds(a.deviation)) continue;
      cont.pair = LowerPair::revolute, cont.exact = false, cont.direction = e.direction, cont.point = e.point;
      cont.deviation = a.deviation, cont.breaking = a.breaking;
      break;
    }
  const bool rotation_continuous = cont.pair == LowerPair::revolute || cont.pair == LowerPair::cylindrical || cont.pair == LowerPair::helical;

  // 2. Finite rotations, each generator refined and measured on the full measure.
  struct Found {
    Map map;  // the rotation by 2π / order
    int order;
    Assessment assessment;
  };
  std::vector<Found> found;
  // A rotation by 2π / order holds only if all its powers do: near a true order (a 64-gon) the
  // rotation by 2π / 70 is nearly a symmetry itself, but its 35th power is not.
  auto try_rotation = [&](const Vec3& a, const Vec3& p, int order) {
    const double angle = 2 * M_PI / order;
    Map g = element_map(ElementKind::rotation, a, p, angle);
    if (!search.screen(g) || !search.refine(g, ElementKind::rotation, angle) || !search.promising(g)) return false;
    const SymmetryElement e = describe_isometry(g, c0);
    for (const int k : {2, 3, order / 3, order / 2})  // the closure measures every power later
      if (k >= 2 && k < order && !search.promising(element_map(ElementKind::rotation, e.direction, e.point, k * angle))) return false;
    if (!search.holds(search.assess(g, false).deviation)) return false;
    Assessment assessment = search.assess(g, true);
    if (!search.holds(assessment.deviation)) return false;
    found.push_back({g, order, std::move(assessment)});
    return true;
  };
  // Half-turns across an axis of order N repeat every π / N about it: 16 directions over that span,
  // the two best refined.
  auto perpendicular_scan = [&](const Vec3& axis, const Vec3& point, int order) {
    const auto [e1, e2] = perpendicular_basis(axis);
    std::vector<std::pair<double, Vec3>> scored;
    for (int k = 0; k < 16; ++k) {
      const double phi = M_PI / order * k / 16;
      const Vec3 u = std::cos(phi) * e1 + std::sin(phi) * e2;
      const Map g = element_map(ElementKind::rotation, u, point, M_PI);
      if (double score = 0; search.screen(g, &score)) scored.emplace_back(score, u);
    }
    std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 0; k < scored.size() && k < 2; ++k)
      if (try_rotation(scored[k].second, point, 2)) return;
  };
  if (rotation_continuous) {
    perpendicular_scan(cont.direction, cont.point, 1);
  } else if (cont.pair != LowerPair::spherical) {
    // Per axis, every order screened first; the eight that screen best (the exact ones score
    // nearly 0, ties to the higher order) refined and measured, until one holds.
    for (const Candidate& c : candidates) {
      std::vector<std::pair<double, int>> passing;
      for (int order = c.max_order; order >= 2; --order)
        if (double score = 0; search.screen(element_map(ElementKind::rotation, c.direction, c.point, 2 * M_PI / order), &score))
          passing.emplace_back(score, order);
      std::stable_sort(passing.begin(), passing.end(),
                       [&](const auto& a, const auto& b) { return a.first < b.first - 1e-3 * group.bound * group.diameter; });
      for (std::size_t k = 0; k < passing.size() && k < 8; ++k)
        if (try_rotation(c.direction, c.point, passing[k].second)) break;
    }
    const auto main = std::max_element(found.begin(), found.end(), [](const Found& a, const Found& b) { return a.order < b.order; });
    if (main != found.end()) {
      const SymmetryElement e = describe_isometry(main->map, c0);
      perpendicular_scan(e.direction, e.point, main->order);
    }
  }

  // 3. The group they generate. The centre every element fixes: nearest all the generators' axes
  // in least squares, pulled to the centroid along what they leave free (a single axis).
  {
    Mat3 A = 1e-6 * Mat3::Identity();
    Vec3 b = 1e-6 * c0;
    for (const Found& f : found) {
      const SymmetryElement e = describe_isometry(f.map, c0);
      const Mat3 P = Mat3::Identity() - e.direction * e.direction.transpose();
      A += P, b += P * e.point;
    }
    if (!found.empty()) group.center = A.ldlt().solve(b);
    if (rotation_continuous) group.center = nearest_on_line(cont.point, cont.direction, c0);
  }
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    return a.order != b.order ? a.order > b.order : a.assessment.deviation.p99 < b.assessment.deviation.p99;
  });
  auto in = [](const std::vector<Mat3>& set, const Mat3& R) {
    return std::any_of(set.begin(), set.end(), [&](const Mat3& G) { return (G - R).norm() < 0.08; });
  };
  std::vector<Mat3> accepted, current = {Mat3::Identity()};
  for (const Found& f : found) {
    const Mat3 R = linear(f.map);
    if (in(current, R)) continue;
    std::vector<Mat3> generators = accepted;
    generators.push_back(R);
    const std::vector<Mat3> closed = closure(generators);
    if (closed.empty() || group_name(closed).empty()) continue;
    // Every new element refined about the centre and measured on its own.
    std::vector<SymmetryElement> added;
    bool all = true;
    for (const Mat3& G : closed) {
      if (in(current, G)) continue;
      Map g = about_point(G, group.center);
      const double angle = axis_and_angle(G).second;
      Assessment assessment;
      if (search.refine(g, ElementKind::rotation, angle) && search.promising(g)) assessment = search.assess(g, false);
      if (!search.holds(assessment.deviation)) {
        all = false;
        break;
      }
      SymmetryElement e = describe_isometry(g, c0, o.max_order);
      e.deviation = assessment.deviation, e.breaking = assessment.breaking;
      added.push_back(std::move(e));
    }
    if (!all) continue;
    accepted.push_back(R), current = closed;
    for (auto& e : added) group.elements.push_back(std::move(e));
    const SymmetryElement ge = describe_isometry(f.map, c0);
    group.generators.push_back({ge.direction, ge.point, f.order});
  }
  group.order = int(current.size());

  // 4. Improper elements: the best one the search finds, then its coset h·G (a finite group), or
  // each mirror that holds (across a continuous rotation: the plane across it and one through it).
  if (o.improper && cont.pair != LowerPair::spherical) {
    Vec3 main_axis = cont.pair != LowerPair::none ? cont.direction
                     : group.generators.empty()   ? dirs.principal[2].first
                                                  : group.generators[0].direction;
    if (main_axis.isZero()) main_axis = dirs.principal[2].first;
    const int main_order = rotation_continuous || group.generators.empty() ? 1 : group.generators[0].order;
    std::vector<std::pair<ElementKind, std::pair<Vec3, double>>> tries;  // kind, (direction, angle)
    const auto [e1, e2] = perpendicular_basis(main_axis);
    tries.push_back({ElementKind::mirror, {main_axis, 0}});
    // Planes through the main axis; across a continuous rotation they are all one up to details,
    // and only the one that screens best is refined.
    std::pair<double, Vec3> best_through = {std::numeric_limits<double>::infinity(), e1};
    for (int k = 0; k < 16; ++k) {
      const double phi = M_PI / main_order * k / 16;
      const Vec3 n = std::cos(phi) * e1 + std::sin(phi) * e2;
      if (!rotation_continuous) {
        tries.push_back({ElementKind::mirror, {n, 0}});
      } else if (double score = 0; search.screen(element_map(ElementKind::mirror, n, group.center, 0), &score) && score < best_through.first) {
        best_through = {score, n};
      }
    }
    if (rotation_continuous) tries.push_back({ElementKind::mirror, {best_through.second, 0}});
    if (!rotation_continuous) {
      for (const auto& [a, degenerate] : dirs.principal) tries.push_back({ElementKind::mirror, {a, 0}});
      for (const auto& g : group.generators) tries.push_back({ElementKind::mirror, {g.direction, 0}});
      for (const Vec3& a : dirs.normal_peaks) tries.push_back({ElementKind::mirror, {a, 0}});
      for (const Vec3& a : dirs.extremes) tries.push_back({ElementKind::mirror, {a, 0}});
      tries.push_back({ElementKind::inversion, {Vec3::UnitZ(), 0}});
      if (main_order >= 2) tries.push_back({ElementKind::rotoreflection, {main_axis, M_PI / main_order}});
      if (main_order >= 3) tries.push_back({ElementKind::rotoreflection, {main_axis, 2 * M_PI / main_order}});
    }
    std::vector<std::pair<Map, Assessment>> passing;
    for (const auto& [kind, da] : tries) {
      Map g = element_map(kind, da.first, group.center, da.second);
      if (!search.screen(g) || !search.refine(g, kind, da.second) || !search.promising(g)) continue;
      if (!search.holds(search.assess(g, false).deviation)) continue;
      Assessment a = search.assess(g, true);
      if (!search.holds(a.deviation)) continue;
      const bool repeat =
          std::any_of(passing.begin(), passing.end(), [&](const auto& p) { return (p.first - g).norm() < 0.08 * (1 + group.diameter); });
      if (!repeat) passing.emplace_back(g, std::move(a));
      if (!rotation_continuous && passing.back().second.deviation.p99 < 0.25 * group.bound) break;
    }
    if (rotation_continuous || cont.pair == LowerPair::planar) {
      for (auto& [g, a] : passing) {
        SymmetryElement e = describe_isometry(g, c0, o.max_order);
        e.deviation = a.deviation, e.breaking = a.breaking;
        group.improper.push_back(std::move(e));
        if (group.improper.size() == 2) break;
      }
    } else if (!passing.empty()) {
      const auto best = std::min_element(passing.begin(), passing.end(),
                                         [](const auto& a, const auto& b) { return a.second.deviation.p99 < b.second.deviation.p99; });
      for (const Mat3& G : current) {
        Map g = best->first * about_point(G, group.center);
        SymmetryElement e = describe_isometry(g, c0, o.max_order);
        if (!search.refine(g, e.kind, e.angle) || !search.promising(g)) continue;
        const Assessment a = search.assess(g, false);
        if (!search.holds(a.deviation)) continue;
        e = describe_isometry(g, c0, o.max_order);
        e.deviation = a.deviation, e.breaking = a.breaking;
        group.improper.push_back(std::move(e));
      }
    }
  }

  std::string finite = group_name(current);
  if (finite.empty()) finite = "C1";
  switch (cont.pair) {
    case LowerPair::none: group.name = finite; break;
    case LowerPair::revolute: group.name = group.elements.empty() ? "C∞" : "D∞"; break;
    case LowerPair::spherical: group.name = "SO(3)"; break;
    default: group.name = std::string(to_string(cont.pair)) + (finite == "C1" ? "" : "+" + finite); break;
  }
  group.candidates = search.screened();
  return group;
}

}  // namespace reuleaux
