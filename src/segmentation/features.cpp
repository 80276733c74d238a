// Patches grouped by a shared symmetry: coaxial, threads, coplanar, cospherical, prisms and N-fold
// patterns of congruent patches; and the common subalgebra of several symmetries.
#include <reuleaux/segmentation/features.hpp>

#include "graph.hpp"
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <complex>
#include <cmath>
#include <numeric>
#include <queue>

namespace reuleaux {
namespace {

using namespace detail;

bool has_axis(LowerPair p) { return p == LowerPair::revolute || p == LowerPair::cylindrical || p == LowerPair::helical; }

double line_distance(const Vec3& u1, const Vec3& d1, const Vec3& u2) {
  const Vec3 r = u2 - u1;
  return (r - r.dot(d1) * d1).norm();
}

Feature make_feature(const FeatureContext& c, const std::string& relation, const std::vector<int>& members) {
  Feature f;
  f.relation = relation;
  f.patches = members;
  MomentSums u = c.patches[std::size_t(members[0])].sums;
  for (std::size_t i = 1; i < members.size(); ++i) u += c.patches[std::size_t(members[i])].sums;
  f.symmetry = classify_sums(u, c.g, c.o.classify).symmetry;
  return f;
}

/// Greedy grouping: each patch that satisfies `eligible` joins the first group whose first
/// member it is `related` to.
template <class Eligible, class Related>
std::vector<std::vector<int>> group(const std::vector<Patch>& patches, Eligible eligible, Related related) {
  std::vector<std::vector<int>> groups;
  for (const Patch& p : patches) {
    if (!eligible(p)) continue;
    auto it = std::find_if(groups.begin(), groups.end(), [&](const std::vector<int>& g) { return related(patches[std::size_t(g[0])], p); });
    if (it == groups.end())
      groups.push_back({p.id});
    else
      it->push_back(p.id);
  }
  return groups;
}

/// The direction a congruent patch is oriented by: the axis, the extrusion direction or the normal.
Vec3 orientation(const Patch& p) {
  const Symmetry& s = p.symmetry;
  if (has_axis(s.pair)) return s.axis_direction;
  if (s.pair == LowerPair::prismatic) return s.direction;
  if (s.pair == LowerPair::planar) return s.normal;
  return Vec3::Zero();
}

/// A circular pattern: congruent patches (one class and surface, areas within 3 %) that a rotation
/// by 2π/N about one axis maps onto each other. The axis runs along the direction orthogonal to
/// the members' normals (planes) or along their common direction (axes, extrusions), through the
/// mean of their centroids.
void find_patterns(const FeatureContext& c, std::vector<Feature>& out) {
  const double cos_tol = std::cos(c.o.feature_angle_deg * M_PI / 180);
  auto congruent = [&](const Patch& a, const Patch& b) {
    return a.symmetry.pair == b.symmetry.pair && a.surface == b.surface && std::abs(a.area - b.area) <= 0.03 * std::max(a.area, b.area) &&
           std::abs(a.symmetry.radius - b.symmetry.radius) <= 0.02 * std::max(a.symmetry.radius, b.symmetry.radius) + 1e-12;
  };
  const auto groups = group(
      c.patches, [](const Patch& p) { return p.symmetry.dof() > 0 && p.area_fraction > 0; }, congruent);
  for (const auto& members : groups) {
    const int N = int(members.size());
    if (N < 3) continue;
    Eigen::MatrixXd dirs(3, N);
    Vec3 mean = Vec3::Zero();
    for (int i = 0; i < N; ++i) {
      const Patch& p = c.patches[std::size_t(members[std::size_t(i)])];
      dirs.col(i) = orientation(p).normalized();
      mean += p.centroid / N;
    }
    Vec3 axis;
    if (c.patches[std::size_t(members[0])].symmetry.pair == LowerPair::planar) {
      // The axis is orthogonal to every normal: the least singular vector of the normals.
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(dirs.transpose(), Eigen::ComputeFullV);
      axis = svd.matrixV().col(2);
    } else {
      // Parallel members: their common direction (signs aligned to the first).
      axis = Vec3::Zero();
      for (int i = 0; i < N; ++i) axis += dirs.col(i).dot(dirs.col(0)) >= 0 ? Vec3(dirs.col(i)) : Vec3(-dirs.col(i));
      axis.normalize();
    }
    if (!axis.allFinite() || axis.norm() < 0.5) continue;
    const Eigen::AngleAxisd step(2 * M_PI / N, axis);
    bool ok = true;
    for (int i = 0; i < N && ok; ++i) {
      const Patch& p = c.patches[std::size_t(members[std::size_t(i)])];
      const Vec3 moved = mean + step * (p.centroid - mean);
      const Vec3 dir = step * Vec3(dirs.col(i));
      ok = std::any_of(members.begin(), members.end(), [&](int m) {
        const Patch& q = c.patches[std::size_t(m)];
        return (q.centroid - moved).norm() <= c.o.feature_offset * c.size * 3 && std::abs(orientation(q).normalized().dot(dir)) >= cos_tol;
      });
      // The members must not lie on the axis (coaxial patches repeat trivially).
      ok = ok && line_distance(mean, axis, p.centroid) > c.o.feature_offset * c.size;
    }
    if (!ok) continue;
    Feature f = make_feature(c, "pattern", members);
    f.rotational_order = N;
    f.order_axis_direction = axis;
    f.order_axis_point = mean;
    out.push_back(f);
  }
}

}  // namespace

std::vector<Feature> find_features(const FeatureContext& c) {
  std::vector<Feature> out;
  const double cos_tol = std::cos(c.o.feature_angle_deg * M_PI / 180);
  const double offset = c.o.feature_offset * c.size * 2;  // RMS radius ≈ half the diagonal
  const auto& P = c.patches;
  auto parallel = [&](const Vec3& a, const Vec3& b) { return std::abs(a.normalized().dot(b.normalized())) >= cos_tol; };
  // Coaxial and threads.
  for (const auto& m : group(
           P, [](const Patch&p) { return has_axis(p.symmetry.pair); },
           [&](const Patch&a, const Patch&b) {
             return parallel(a.symmetry.axis_direction, b.symmetry.axis_direction) &&
                    line_distance(a.symmetry.axis_point, a.symmetry.axis_direction.normalized(), b.symmetry.axis_point) <= offset;
           })) {
    if (m.size() >= 2) out.push_back(make_feature(c, "coaxial", m));
    // A thread: the helical members of one pitch (within 2 %), with the coaxial cylinders they
    // touch (crest and root).
    std::vector<int> helical;
    for (int i : m)
      if (P[std::size_t(i)].symmetry.pair == LowerPair::helical) helical.push_back(i);
    std::vector<bool> taken(helical.size(), false);
    for (std::size_t a = 0; a < helical.size(); ++a) {
      if (taken[a]) continue;
      const double pitch = P[std::size_t(helical[a])].symmetry.pitch;
      std::vector<int> flanks;
      for (std::size_t b = a; b < helical.size(); ++b)
        if (!taken[b] && std::abs(P[std::size_t(helical[b])].symmetry.pitch - pitch) <= 0.02 * std::abs(pitch))
          taken[b] = true, flanks.push_back(helical[b]);
      std::vector<int> members = flanks;
      for (int i : m) {
        const Patch& q = P[std::size_t(i)];
        if (q.symmetry.pair != LowerPair::cylindrical) continue;
        const bool touches = std::any_of(flanks.begin(), flanks.end(), [&](int f) {
          const auto& nb = P[std::size_t(f)].neighbors;
          return std::find(nb.begin(), nb.end(), i) != nb.end();
        });
        if (touches) members.push_back(i);
      }
      Feature f = make_feature(c, "thread", members);
      if (f.symmetry.pair != LowerPair::helical) {
        // Faceted flanks whose pitch came from their positions: the thread has their common pitch.
        std::vector<double> pitches;
        for (int i : flanks) pitches.push_back(P[std::size_t(i)].symmetry.pitch);
        std::nth_element(pitches.begin(), pitches.begin() + std::ptrdiff_t(pitches.size() / 2), pitches.end());
        const Symmetry& first = P[std::size_t(flanks[0])].symmetry;
        f.symmetry = first;
        f.symmetry.pitch = pitches[pitches.size() / 2];
        f.symmetry.twists = {Twist<double>::screw(first.axis_direction, first.axis_point, f.symmetry.pitch)};
      }
      out.push_back(f);
    }
  }
  for (const auto& m : group(
           P, [](const Patch&p) { return p.symmetry.pair == LowerPair::planar; },
           [&](const Patch&a, const Patch&b) {
             return parallel(a.symmetry.normal, b.symmetry.normal) &&
                    std::abs(a.symmetry.normal.normalized().dot(b.symmetry.point - a.symmetry.point)) <= offset;
           }))
    if (m.size() >= 2) out.push_back(make_feature(c, "coplanar", m));
  for (const auto& m : group(
           P, [](const Patch&p) { return p.symmetry.pair == LowerPair::spherical; },
           [&](const Patch&a, const Patch&b) {
             return (a.symmetry.center - b.symmetry.center).norm() <= offset &&
                    std::abs(a.symmetry.radius - b.symmetry.radius) <= 0.02 * a.symmetry.radius;
           }))
    if (m.size() >= 2) out.push_back(make_feature(c, "cospherical", m));
  // Prisms: planes (normal ⊥ d) and extrusions (direction ∥ d) around a common direction d taken
  // from two touching planes, at least three members connected through each other. The largest
  // candidates are taken first and a patch joins one prism at most (a hex head's six sides form
  // one; the top, two opposite sides and the underside would form another around each pair).
  std::vector<std::vector<int>> candidates;
  for (const Patch& a : P) {
    if (a.symmetry.pair != LowerPair::planar) continue;
    for (int bid : a.neighbors) {
      const Patch& b = P[std::size_t(bid)];
      if (bid < a.id || b.symmetry.pair != LowerPair::planar || parallel(a.symmetry.normal, b.symmetry.normal)) continue;
      const Vec3 d = a.symmetry.normal.cross(b.symmetry.normal).normalized();
      auto along = [&](const Patch& p) {
        if (p.symmetry.pair == LowerPair::planar) return std::abs(p.symmetry.normal.normalized().dot(d)) <= std::sqrt(1 - cos_tol * cos_tol);
        if (p.symmetry.pair == LowerPair::prismatic) return parallel(p.symmetry.direction, d);
        if (p.symmetry.pair == LowerPair::cylindrical) return parallel(p.symmetry.axis_direction, d);
        return false;
      };
      std::vector<int> members{a.id};
      std::vector<bool> in(P.size(), false);
      in[std::size_t(a.id)] = true;
      for (std::size_t i = 0; i < members.size(); ++i)
        for (int q : P[std::size_t(members[i])].neighbors)
          if (!in[std::size_t(q)] && along(P[std::size_t(q)])) in[std::size_t(q)] = true, members.push_back(q);
      std::sort(members.begin(), members.end());
      if (members.size() >= 3 && std::find(candidates.begin(), candidates.end(), members) == candidates.end()) candidates.push_back(members);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
  std::vector<bool> used(P.size(), false);
  for (const auto& members : candidates) {
    if (std::any_of(members.begin(), members.end(), [&](int q) { return used[std::size_t(q)]; })) continue;
    Feature f = make_feature(c, "prism", members);
    if (f.symmetry.pair != LowerPair::prismatic) continue;
    for (int q : members) used[std::size_t(q)] = true;
    out.push_back(f);
  }
  find_patterns(c, out);
  return out;
}

std::vector<Twist<double>> common_motions(const std::vector<const Symmetry*>& symmetries, const Frame& frame, double tolerance) {
  // x lies in span(B) ⇔ (I − P_B) x = 0, P_B the orthogonal projector in normalised coordinates;
  // the intersection is the null space of the stacked (I − P_B).
  if (symmetries.empty()) return {};
  Eigen::MatrixXd stacked(6 * Index(symmetries.size()), 6);
  for (std::size_t i = 0; i < symmetries.size(); ++i) {
    const auto& twists = symmetries[i]->twists;
    Matrix6<double> residual = Matrix6<double>::Identity();
    if (!twists.empty()) {
      Eigen::MatrixXd B(6, Index(twists.size()));
      for (std::size_t k = 0; k < twists.size(); ++k) B.col(Index(k)) = frame.to_normalised(twists[k]).coeffs;
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(B);
      const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(6, B.cols());
      residual -= Q * Q.transpose();
    }
    stacked.middleRows(6 * Index(i), 6) = residual;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked, Eigen::ComputeFullV);
  std::vector<Twist<double>> out;
  const auto& sv = svd.singularValues();
  for (Index k = 0; k < 6; ++k)
    if (sv(k) < tolerance) out.push_back(frame.to_input(Twist<double>(Vector6<double>(svd.matrixV().col(k)))));
  return out;
}

}  // namespace reuleaux
