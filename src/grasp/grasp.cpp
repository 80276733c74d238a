#include <reuleaux/grasp/grasp.hpp>
#include <reuleaux/lie/describe.hpp>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace reuleaux {
namespace {

// Next six-subset of {0 … k−1} in lexicographic order; false after the last.
bool next_subset(std::array<int, 6>& c, int k) {
  for (int i = 5; i >= 0; --i)
    if (c[std::size_t(i)] < k - 6 + i) {
      ++c[std::size_t(i)];
      for (int j = i + 1; j < 6; ++j) c[std::size_t(j)] = c[std::size_t(j - 1)] + 1;
      return true;
    }
  return false;
}

// The six wrenches of a facet as the rows of a matrix.
Eigen::Matrix<double, 6, 6> facet_rows(const WrenchMatrix& W, const std::array<int, 6>& vertices) {
  Eigen::Matrix<double, 6, 6> A;
  for (int s = 0; s < 6; ++s) A.row(s) = W.col(vertices[std::size_t(s)]).transpose();
  return A;
}

// Quality of a 6-simplex (7 wrenches) from the inverse of [W; 1ᵀ]; see the header.
void simplex_quality(const WrenchMatrix& W, double L, const Eigen::Vector3d& origin, GraspQuality& q) {
  Eigen::Matrix<double, 7, 7> M;
  M.topRows<6>() = W;
  M.row(6).setOnes();
  const Eigen::FullPivLU<Eigen::Matrix<double, 7, 7>> lu(M);
  if (!lu.isInvertible()) return;  // affinely flat: no interior, ε = 0
  const Eigen::Matrix<double, 7, 7> Minv = lu.inverse();
  q.multipliers = Minv.col(6);  // λ(0)
  q.form_closure = (q.multipliers.array() > 0).all();
  Eigen::Index worst = 0;
  q.epsilon = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < 7; ++j) {
    const double d = Minv(j, 6) / Minv.row(j).head<6>().norm();
    if (d < q.epsilon) q.epsilon = d, worst = j;
  }
  // Without closure the origin lies beyond facet j (λ_j(0) = b < 0). With λ_j(x) = a·x + b every
  // wrench has λ_j ≥ 0, so a·wᵢ ≥ −b > 0: the twist a moves every contact off its finger.
  if (!q.form_closure) q.escape = unscaled_twist(Minv.row(worst).head<6>().transpose(), L, origin);
}

}  // namespace

Twist<double> unscaled_twist(const Vector6<double>& scaled, double L, const Eigen::Vector3d& origin) {
  const Eigen::Vector3d w = scaled.head<3>() / L;
  const Eigen::Vector3d v = scaled.tail<3>() - w.cross(origin);
  Vector6<double> s;
  s << w, v;
  return Twist<double>(Vector6<double>(s.normalized()));
}

WrenchMatrix contact_wrenches(const std::vector<Contact>& contacts, double L, const Eigen::Vector3d& origin) {
  WrenchMatrix W(6, Eigen::Index(contacts.size()));
  for (std::size_t i = 0; i < contacts.size(); ++i)
    W.col(Eigen::Index(i)) << (contacts[i].point - origin).cross(contacts[i].normal) / L, contacts[i].normal;
  return W;
}

int wrench_rank(const WrenchMatrix& W) {
  if (W.cols() == 0) return 0;
  // Rank-revealing QR of Wᵀ: |R_ii| decrease, and a column counts when above 1e-9 of the first.
  Eigen::ColPivHouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>> qr(W.transpose());
  qr.setThreshold(1e-9);
  return int(qr.rank());
}

Twist<double> null_twist(const WrenchMatrix& W, double L, const Eigen::Vector3d& origin) {
  return unscaled_twist(Eigen::JacobiSVD<Eigen::MatrixXd>(W, Eigen::ComputeFullU).matrixU().col(5), L, origin);
}

bool hyperplane_through(const Eigen::Matrix<double, 6, 6>& A, Vector6<double>& u, double& h) {
  const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(A);
  const Vector6<double> pivots = lu.matrixLU().diagonal().cwiseAbs();  // a cheap conditioning proxy
  if (pivots.minCoeff() > 1e-10 * pivots.maxCoeff()) {
    const Vector6<double> y = lu.solve(Vector6<double>::Ones());
    h = 1 / y.norm(), u = y * h;
    return true;
  }
  Eigen::Matrix<double, 6, 7> Ah;
  Ah << A, -Vector6<double>::Ones();
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 7>> full(Ah);
  if (full.rank() < 6) return false;
  const Eigen::Matrix<double, 7, 1> z = full.kernel().col(0);
  const double len = z.head<6>().norm();
  u = z.head<6>() / len, h = z(6) / len;
  return true;
}

std::vector<WrenchFacet> wrench_hull_facets(const WrenchMatrix& W) {
  std::vector<WrenchFacet> facets;
  const int k = int(W.cols());
  if (k < 7 || k > max_fingers) return facets;
  const double tol = 1e-11 * std::max(1.0, W.cwiseAbs().maxCoeff());
  std::array<int, 6> c = {0, 1, 2, 3, 4, 5};
  do {
    Vector6<double> u;
    double h;
    if (!hyperplane_through(facet_rows(W, c), u, h)) continue;  // affinely dependent: no facet
    bool above = false, below = false;
    for (int j = 0; j < k && !(above && below); ++j) {
      const double d = u.dot(W.col(j)) - h;
      above |= d > tol, below |= d < -tol;
    }
    // A supporting hyperplane has every wrench on one side; orient it outward. A hull flat in R⁶
    // (all wrenches on the plane) gets both orientations, hence ε = −|h| ≤ 0.
    if (!above) facets.push_back({c, u, h});
    if (!below) facets.push_back({c, -u, -h});
  } while (next_subset(c, k));
  return facets;
}

double facet_offset(const WrenchMatrix& W, const WrenchFacet& f, Eigen::Matrix<double, 6, 6>* gradient) {
  const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(facet_rows(W, f.vertices));
  const Vector6<double> y = lu.solve(Vector6<double>::Ones());
  const double r = y.norm();
  const double sign = f.normal.dot(y) >= 0 ? 1 : -1;  // the outward normal is ±y/|y|
  if (gradient) {
    const Vector6<double> z = lu.transpose().solve(y);  // zᵀ = yᵀA⁻¹
    for (int s = 0; s < 6; ++s) gradient->col(s) = sign * z(s) / (r * r * r) * y;
  }
  return sign / r;
}

GraspQuality grasp_quality(const std::vector<Contact>& contacts, double L, const Eigen::Vector3d& origin) {
  GraspQuality q;
  const auto k = Eigen::Index(contacts.size());
  if (k == 0) return q;
  if (k > max_fingers) throw std::invalid_argument("grasp_quality: " + std::to_string(k) + " contacts; at most " + std::to_string(max_fingers));
  const WrenchMatrix W = contact_wrenches(contacts, L, origin);
  q.rank = wrench_rank(W);
  if (q.rank < 6) {
    // A twist orthogonal to every wrench: all contacts allow it (to first order, both ways).
    q.escape = null_twist(W, L, origin);
    return q;
  }
  if (k == 7) {
    simplex_quality(W, L, origin, q);
  } else if (k > 7) {
    const std::vector<WrenchFacet> facets = wrench_hull_facets(W);
    if (!facets.empty()) {
      const auto worst =
          std::min_element(facets.begin(), facets.end(), [](const WrenchFacet& a, const WrenchFacet& b) { return a.offset < b.offset; });
      q.epsilon = worst->offset;
      q.form_closure = q.epsilon > 0;
      // Every wrench has u·w ≤ offset ≤ 0 for the worst facet: the twist −u is allowed by all.
      if (!q.form_closure) q.escape = unscaled_twist(-worst->normal, L, origin);
    }
  }
  if (!q.form_closure && q.escape.coeffs.isZero()) {
    // No separating facet: six contacts, or wrenches on one hyperplane that misses the origin.
    // Then the twist with wᵢ·s = 1 for all i exists and lifts every finger off at once.
    const Vector6<double> s = W.transpose().colPivHouseholderQr().solve(Eigen::VectorXd::Ones(k));
    if ((W.transpose() * s).minCoeff() > 0.5) q.escape = unscaled_twist(s, L, origin);
  }
  return q;
}

double inward_sign(const TriangleMesh& mesh) {
  double volume = 0;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
    volume += mesh.vertices.col(mesh.faces(0, f)).dot(mesh.vertices.col(mesh.faces(1, f)).cross(mesh.vertices.col(mesh.faces(2, f))));
  return volume > 0 ? -1 : 1;
}

std::vector<bool> face_mask(const TriangleMesh& mesh, const std::vector<int>& faces) {
  std::vector<bool> mask(std::size_t(mesh.faces.cols()), false);
  for (int f : faces)
    if (f >= 0 && f < mesh.faces.cols()) mask[std::size_t(f)] = true;
  return mask;
}

bool fingers_apart(const std::vector<Contact>& cs, double d) {
  for (std::size_t a = 0; a < cs.size(); ++a)
    for (std::size_t b = a + 1; b < cs.size(); ++b)
      if ((cs[a].point - cs[b].point).norm() < d) return false;
  return true;
}

Contact contact_at(const TriangleMesh& mesh, const SurfacePoint& s, double inward) {
  return {point_at(mesh, s), inward * normal_at(mesh, s), int(s.face)};
}

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> sharp_edges(const TriangleMesh& mesh, double angle_deg) {
  const Eigen::Matrix3Xi across = face_neighbours(mesh);  // −1 at an open or non-manifold edge
  auto normal = [&](Eigen::Index f) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)), c = mesh.vertices.col(mesh.faces(2, f));
    return Eigen::Vector3d((b - a).cross(c - a).normalized());
  };
  const double cos_sharp = std::cos(angle_deg * M_PI / 180);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
    for (int s = 0; s < 3; ++s) {
      const int g = across(s, f);
      if (g >= 0 && g < f) continue;  // an edge between two faces, taken from the first of them
      // |n₁·n₂| and not n₁·n₂: a face wound against its neighbour is not an edge of the shape.
      if (g < 0 || std::abs(normal(f).dot(normal(g))) < cos_sharp)
        out.emplace_back(mesh.vertices.col(mesh.faces(s, f)), mesh.vertices.col(mesh.faces((s + 1) % 3, f)));
    }
  return out;
}

namespace {

/// The same surface point with its barycentric coordinates taken over the face's corners in the
/// order of their vertex indices: a draw lands on the same point however the face is wound (a
/// mesh re-wound outward by the loader gave another grasp).
SurfacePoint winding_free(const TriangleMesh& mesh, const SurfacePoint& s) {
  const int v[3] = {mesh.faces(0, s.face), mesh.faces(1, s.face), mesh.faces(2, s.face)};
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return v[a] < v[b]; });
  const double drawn[3] = {1 - s.b1 - s.b2, s.b1, s.b2};  // weights of the sorted corners
  double w[3] = {0, 0, 0};
  for (int r = 0; r < 3; ++r) w[order[r]] = drawn[r];
  return {s.face, w[1], w[2]};
}

double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

}  // namespace

Grasp synthesise_grasp(const TriangleMesh& mesh, const Symmetry& symmetry, const Frame& torques, const GraspOptions& opt) {
  Grasp g;
  const double L = torques.scale;
  g.torque_scale = L;
  g.torque_origin = torques.centroid;
  const int k = opt.fingers;
  if (k < 7 || k > max_fingers) {
    g.reason = "fingers must be between 7 (the least for frictionless form closure in 3D) and " + std::to_string(max_fingers);
    return g;
  }
  if (symmetry.pair == LowerPair::insufficient) {
    g.reason = "the surface could not be analysed: " + symmetry.reason;
    return g;
  }
  if (symmetry.dof() > 0) {
    g.reason = std::string("the part is ") + to_string(symmetry.pair) + ": " +
               describe(symmetry.twists[0], 4, symmetry.pair == LowerPair::spherical ? symmetry.center : symmetry.axis_point) +
               " slides the surface along itself, so no frictionless fingers can stop it";
    return g;
  }
  const AreaSampler sampler(mesh, face_mask(mesh, opt.excluded_faces));
  if (!(sampler.area() > 0)) {
    g.reason = "every face is excluded";
    return g;
  }
  const double inward = inward_sign(mesh);
  std::mt19937_64 rng(opt.seed);
  std::vector<Contact> cand;
  const auto edges = opt.edge_clearance > 0 ? sharp_edges(mesh, opt.sharp_edge_deg) : std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>();
  auto clear_of_edges = [&](const Eigen::Vector3d& p) {
    for (const auto& [a, b] : edges)
      if (segment_distance(p, a, b) < opt.edge_clearance) return false;
    return true;
  };
  // Candidates by area over the allowed faces, away from edges; the share kept estimates the
  // allowed surface. Drawing stops after 20 draws per candidate wanted.
  std::size_t drawn = 0;
  while (int(cand.size()) < opt.candidates && drawn < 20 * std::size_t(opt.candidates)) {
    ++drawn;
    const Contact c = contact_at(mesh, winding_free(mesh, sampler.draw(rng)), inward);
    if (clear_of_edges(c.point)) cand.push_back(c);
  }
  const double whole = surface_area(mesh);
  g.allowed_area_fraction = whole > 0 ? sampler.area() / whole * double(cand.size()) / double(std::max<std::size_t>(drawn, 1)) : 0;
  if (int(cand.size()) < k) {
    g.reason = "no room for " + std::to_string(k) + " fingers: the surface clear of the excluded faces and of the edges (option edge_clearance) is " +
               std::to_string(100 * g.allowed_area_fraction) + " % of the part";
    return g;
  }
  auto quality = [&](const std::vector<int>& idx) {
    std::vector<Contact> cs;
    for (int i : idx) cs.push_back(cand[std::size_t(i)]);
    return fingers_apart(cs, opt.min_distance) ? grasp_quality(cs, L, g.torque_origin).epsilon : -1e9;
  };
  std::uniform_int_distribution<int> pick(0, int(cand.size()) - 1);
  // The best `starts` random sets (ε, indices), best first.
  std::vector<std::pair<double, std::vector<int>>> starts;
  const auto keep = static_cast<std::size_t>(std::max(1, opt.starts));
  for (int t = 0; t < opt.random_sets; ++t) {
    std::vector<int> idx(static_cast<std::size_t>(k));
    for (int& i : idx) i = pick(rng);
    const double e = quality(idx);
    if (starts.size() < keep || e > starts.back().first) {
      starts.emplace_back(e, idx);
      std::sort(starts.begin(), starts.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      if (starts.size() > keep) starts.pop_back();
    }
  }
  g.best_random_epsilon = starts.front().first;
  // Local search from each start: move one finger to one of its 12 nearest candidates when that
  // raises ε; the best local optimum wins.
  const int near = std::min<int>(12, int(cand.size()) - 1);
  std::vector<std::vector<int>> neighbours(cand.size());
  for (std::size_t i = 0; i < cand.size(); ++i) {
    std::vector<std::pair<double, int>> d;
    for (std::size_t j = 0; j < cand.size(); ++j)
      if (j != i) d.push_back({(cand[i].point - cand[j].point).squaredNorm(), int(j)});
    std::partial_sort(d.begin(), d.begin() + near, d.end());
    for (int n = 0; n < near; ++n) neighbours[i].push_back(d[std::size_t(n)].second);
  }
  std::vector<int> best;
  double best_eps = -std::numeric_limits<double>::infinity();
  for (auto& [eps, set] : starts) {
    for (int round = 0; round < opt.refine_rounds; ++round) {
      bool improved = false;
      for (int f = 0; f < k; ++f)
        for (int nb : neighbours[std::size_t(set[std::size_t(f)])]) {
          std::vector<int> trial = set;
          trial[std::size_t(f)] = nb;
          const double e = quality(trial);
          if (e > eps) eps = e, set = trial, improved = true;
        }
      if (!improved) break;
    }
    if (eps > best_eps) best_eps = eps, best = set;
  }
  for (int i : best) g.contacts.push_back(cand[std::size_t(i)]);
  g.quality = grasp_quality(g.contacts, L, g.torque_origin);
  g.searched_epsilon = g.quality.epsilon;
  g.found = g.quality.form_closure;
  if (!g.found) {
    // Do the places fingers may go hold the part at all? All candidates together leave a motion
    // free when their wrenches do not span R⁶; then no choice among them can, and that motion is
    // the escape.
    const WrenchMatrix all = contact_wrenches(cand, L, g.torque_origin);
    if (wrench_rank(all) < 6)
      g.reason = "the surface fingers may touch (" + std::to_string(int(100 * g.allowed_area_fraction + 0.5)) +
                 " % of the part: outside the excluded faces and the edge clearance) cannot hold it: " +
                 describe(null_twist(all, L, g.torque_origin), 4, g.torque_origin) + " stays free";
    else
      g.reason = "no form-closure set found among the " + std::to_string(cand.size()) +
                 " candidates (more candidates or random sets may find one: option candidates)";
  }
  return g;
}

}  // namespace reuleaux
