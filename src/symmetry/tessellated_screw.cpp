#include <reuleaux/symmetry/tessellated_screw.hpp>
#include <reuleaux/symmetry/decision.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <vector>

namespace reuleaux {
namespace {

using Vec3 = Eigen::Vector3d;

/// The rigid motion taking the points `from` onto `to` in least squares (Eigen's Umeyama fit
/// without scaling: Kabsch, the reflection removed).
SE3<double> fit_rigid(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  const auto n = Eigen::Index(from.size());
  return SE3<double>(Eigen::Matrix4d(Eigen::umeyama(Eigen::Map<const Eigen::Matrix3Xd>(from.data()->data(), 3, n),
                                                    Eigen::Map<const Eigen::Matrix3Xd>(to.data()->data(), 3, n), false)));
}

/// Points hashed by cells of side `cell`: which of them lies within `cell` of a query.
class VertexGrid {
 public:
  VertexGrid(const Eigen::Matrix3Xd& v, double cell) : v_(v), cell_(cell) {
    for (Eigen::Index i = 0; i < v.cols(); ++i) cells_[key(v.col(i))].push_back(i);
  }
  bool has_near(const Vec3& q) const {
    const auto k = key(q);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == cells_.end()) continue;
          for (const Eigen::Index i : it->second)
            if ((v_.col(i) - q).norm() <= cell_) return true;
        }
    return false;
  }

 private:
  using Key = std::array<long long, 3>;
  struct Hash {
    std::size_t operator()(const Key& k) const { return std::size_t(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL); }
  };
  Key key(const Vec3& p) const {
    return {(long long)std::floor(p(0) / cell_), (long long)std::floor(p(1) / cell_), (long long)std::floor(p(2) / cell_)};
  }
  const Eigen::Matrix3Xd& v_;
  double cell_;
  std::unordered_map<Key, std::vector<Eigen::Index>, Hash> cells_;
};

}  // namespace

TessellatedScrew tessellated_screw(const TriangleMesh& mesh, const Twist<double>& screw, double tolerance, double min_mapped) {
  TessellatedScrew out;
  const Eigen::Matrix3Xd& V = mesh.vertices;
  const double w = screw.omega().norm();
  if (V.cols() < 6 || mesh.faces.cols() == 0 || !(w > 0) || !V.allFinite()) return out;
  const Vec3 d = screw.omega() / w, u = d.cross(Vec3(screw.v())) / w;
  const double h0 = d.dot(screw.v()) / w;  // advance per radian (only its scale matters: the decision's may be far off)
  const double diagonal = (V.rowwise().maxCoeff() - V.rowwise().minCoeff()).norm();
  if (!(diagonal > 0)) return out;

  // Every edge once, oriented to turn positively about the axis: its turn and advance per turn.
  struct Edge {
    Eigen::Index a, b;
    double turn, per_turn;
  };
  std::vector<Edge> edges;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
    for (int k = 0; k < 3; ++k) {
      Eigen::Index a = mesh.faces(k, f), b = mesh.faces((k + 1) % 3, f);
      if (a > b) continue;  // each edge of a closed or open mesh appears once this way or in its twin
      const Vec3 ra = V.col(a) - u, rb = V.col(b) - u;
      const Vec3 pa = ra - ra.dot(d) * d, pb = rb - rb.dot(d) * d;
      if (pa.norm() < 1e-9 * diagonal || pb.norm() < 1e-9 * diagonal) continue;
      double turn = std::atan2(d.dot(pa.cross(pb)), pa.dot(pb));
      double rise = d.dot(rb - ra);
      if (turn < 0) std::swap(a, b), turn = -turn, rise = -rise;
      if (turn < 1e-4 || turn > M_PI / 3) continue;  // a profile edge, or more than a sixth of a turn
      // An edge that turns without advancing (a ring of a surface of revolution, of a grid in
      // angle and height) is not a screw's step.
      if (std::abs(rise) < 1e-4 * diagonal) continue;
      edges.push_back({a, b, turn, rise / turn});
    }
  if (edges.size() < 12) return out;

  // The step's edges: those whose turn and advance per turn agree with the most others. A sweep's
  // chords along the helices all share both; the diagonals of its quads share the turn only.
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.turn < y.turn; });
  const double rise_scale = std::max(std::abs(h0), 1e-3 * diagonal);
  std::size_t best = 0, best_count = 0;
  for (std::size_t i = 0, j = 0; i < edges.size(); i = j) {
    j = i;
    while (j < edges.size() && edges[j].turn <= edges[i].turn * 1.02) ++j;
    for (std::size_t k = i; k < j; k += std::max<std::size_t>(1, (j - i) / 64)) {  // a few candidates per turn
      std::size_t count = 0;
      for (std::size_t m = i; m < j; ++m) count += std::abs(edges[m].per_turn - edges[k].per_turn) <= 0.03 * rise_scale;
      if (count > best_count) best_count = count, best = k;
    }
    j = std::max(j, i + 1);
  }
  if (best_count < 12) return out;
  std::vector<Vec3> from, to;
  for (const Edge& e : edges)
    if (std::abs(e.turn / edges[best].turn - 1) <= 0.02 && std::abs(e.per_turn - edges[best].per_turn) <= 0.03 * rise_scale)
      from.push_back(V.col(e.a)), to.push_back(V.col(e.b));

  // The step, fitted to those pairs and refitted to the ones it maps within the tolerance.
  const double tol = tolerance * diagonal;
  SE3<double> g = fit_rigid(from, to);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Vec3> f2, t2;
    for (std::size_t i = 0; i < from.size(); ++i)
      if ((g.R * from[i] + g.t - to[i]).norm() <= std::max(tol, 1e-3 * diagonal / (pass + 1))) f2.push_back(from[i]), t2.push_back(to[i]);
    if (f2.size() < 12) return out;
    g = fit_rigid(f2, t2);
    from.swap(f2), to.swap(t2);
  }
  double sum = 0;
  for (std::size_t i = 0; i < from.size(); ++i) sum += (g.R * from[i] + g.t - to[i]).squaredNorm();
  out.residual = std::sqrt(sum / double(from.size()));

  // The step as a screw: its rotation's axis and angle, and the advance along the axis.
  const Twist<double> xi = log(g);
  const double angle = xi.omega().norm();
  if (!(angle > 1e-4) || angle > M_PI / 3 + 1e-9) return out;
  Vec3 axis = xi.omega() / angle;
  if (axis.dot(d) < 0) axis = -axis;  // the sign of the claim's axis; the pitch's sign follows
  const Vec3 v = xi.v() / angle * (xi.omega().dot(axis) > 0 ? 1.0 : -1.0);
  const double per_radian = axis.dot(v);
  const Vec3 centroid = V.rowwise().mean();
  const Vec3 p = axis.cross(v);  // the axis point nearest the origin
  out.axis_direction = axis;
  out.axis_point = p + axis * axis.dot(centroid - p);
  out.pitch = 2 * M_PI * per_radian;
  out.step_angle = angle;

  // How much of the mesh the step maps onto itself.
  const VertexGrid grid(V, std::max(tol, 10 * out.residual));
  Eigen::Index mapped = 0;
  for (Eigen::Index i = 0; i < V.cols(); ++i) mapped += grid.has_near(g.R * V.col(i) + g.t) || grid.has_near(g.R.transpose() * (V.col(i) - g.t));
  out.mapped = double(mapped) / double(V.cols());
  // A step that only turns is a discrete rotation (a gear's teeth), not a screw.
  const bool advances = std::abs(per_radian) * angle >= 1e-4 * diagonal;
  out.found = advances && out.mapped >= min_mapped && out.residual <= tol;
  return out;
}

bool take_tessellated_screw(const TriangleMesh& mesh, Analysis& a) {
  Symmetry& sym = a.classification.symmetry;
  Twist<double> screw;
  double weak = 0;
  if (sym.pair == LowerPair::helical) {
    screw = sym.twists[0];
  } else if (sym.pair == LowerPair::none && !a.classification.weak_motions.empty()) {
    const WeakMotion& w = a.classification.weak_motions[0];
    if (!(w.twist.omega().norm() > 0)) return false;
    screw = w.twist * (1 / w.twist.omega().norm());
    weak = w.corrected;
  } else {
    return false;
  }
  const TessellatedScrew t = tessellated_screw(mesh, screw);
  if (!t.found) return false;
  if (sym.pair == LowerPair::none && weak > 0.25 * t.step_angle) return false;
  char why[240];
  std::snprintf(
      why, sizeof why,
      "axis and pitch from the tessellation's own screw: a step of %.3g° and %.4g along the axis maps %.0f %% of the vertices onto vertices%s",
      t.step_angle * 180 / M_PI, t.pitch * t.step_angle / (2 * M_PI), 100 * t.mapped,
      sym.pair == LowerPair::none ? " (the facets' chords resist the continuous screw by what faceting at that step explains)" : "");
  if (sym.pair == LowerPair::none) {
    // The continuous check moved the facets, whose chords are what failed; the step replaces it.
    a.demoted_from.clear();
    a.checks.clear();
    a.checked = false;
  }
  sym.pair = LowerPair::helical;
  sym.axis_direction = t.axis_direction, sym.axis_point = t.axis_point, sym.pitch = t.pitch;
  sym.twists = {Twist<double>::screw(t.axis_direction, t.axis_point, t.pitch)};
  sym.twist_rms_angle = {twist_rms_angle(sym.twists[0], a.moments, ClassifyOptions())};
  sym.reason = why;
  return true;
}

}  // namespace reuleaux
