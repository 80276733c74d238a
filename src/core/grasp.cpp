#include <reuleaux/grasp.hpp>

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <random>

namespace reuleaux {
namespace {

Vector6<double> contact_wrench(const Contact& c, double L) {
  Vector6<double> w;
  w << c.point.cross(c.normal) / L, c.normal;
  return w;
}

}  // namespace

GraspQuality grasp_quality(const std::vector<Contact>& contacts, double L) {
  GraspQuality q;
  const auto k = Eigen::Index(contacts.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> W(6, k);
  for (Eigen::Index i = 0; i < k; ++i) W.col(i) = contact_wrench(contacts[std::size_t(i)], L);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(W, Eigen::ComputeFullU);
  const Eigen::VectorXd s = svd.singularValues();
  q.rank = int((s.array() > 1e-9 * std::max(1.0, s(0))).count());
  if (q.rank < 6) {
    // A twist orthogonal to every wrench: all contacts allow it (to first order, both ways).
    q.escape = Twist<double>(Vector6<double>(svd.matrixU().col(5)));
    q.epsilon = 0;
    return q;
  }
  if (k != 7) return q;  // the simplex formula needs exactly 7
  Eigen::Matrix<double, 7, 7> M;
  M.topRows<6>() = W;
  M.row(6).setOnes();
  const Eigen::FullPivLU<Eigen::Matrix<double, 7, 7>> lu(M);
  if (!lu.isInvertible()) return q;
  const Eigen::Matrix<double, 7, 7> Minv = lu.inverse();
  q.multipliers = Minv.col(6);  // λ(0)
  q.form_closure = (q.multipliers.array() > 0).all();
  double eps = std::numeric_limits<double>::infinity();
  Eigen::Index worst = 0;
  for (Eigen::Index j = 0; j < 7; ++j) {
    const double d = Minv(j, 6) / Minv.row(j).head<6>().norm();
    if (d < eps) eps = d, worst = j;
  }
  q.epsilon = eps;
  if (!q.form_closure) {
    // The origin lies beyond facet j (λ_j(0) = b < 0). With λ_j(x) = a·x + b, every wrench has
    // λ_j ≥ 0, so a·wᵢ ≥ −b > 0: the twist a moves every contact off its finger.
    Vector6<double> g = Minv.row(worst).head<6>().transpose();
    g.head<3>() /= L;  // back from scaled torques to a twist in input units
    q.escape = Twist<double>(Vector6<double>(g.normalized()));
  }
  return q;
}

Grasp synthesise_grasp(const TriangleMesh& mesh, const Symmetry& symmetry, double L, const GraspOptions& opt) {
  Grasp g;
  g.torque_scale = L;
  if (opt.fingers != 7) {
    g.reason = "only 7-finger grasps are synthesised (the 6-simplex case)";
    return g;
  }
  if (symmetry.pair == LowerPair::insufficient) {
    g.reason = "the surface could not be analysed: " + symmetry.reason;
    return g;
  }
  if (symmetry.dof() > 0) {
    g.reason = std::string("the part is ") + to_string(symmetry.pair) + ": " + describe(symmetry.twists[0], 4, symmetry.pair == LowerPair::spherical ? symmetry.center : symmetry.axis_point) +
               " slides the surface along itself, so no frictionless fingers can stop it";
    return g;
  }
  // Candidates by area, with outward normals from the winding; the signed volume says whether the
  // winding is outward.
  double volume = 0, total = 0;
  std::vector<double> cdf(mesh.num_faces());
  std::vector<bool> excluded(mesh.num_faces(), false);
  for (int f : opt.excluded_faces)
    if (f >= 0 && std::size_t(f) < excluded.size()) excluded[std::size_t(f)] = true;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)), c = mesh.vertices.col(mesh.faces(2, f));
    volume += a.dot(b.cross(c)) / 6;
    if (!excluded[std::size_t(f)]) total += 0.5 * (b - a).cross(c - a).norm();  // excluded faces get no candidates
    cdf[std::size_t(f)] = total;
  }
  if (!(total > 0)) {
    g.reason = "every face is excluded";
    return g;
  }
  const double inward = volume > 0 ? -1 : 1;
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Contact> cand;
  for (int i = 0; i < opt.candidates; ++i) {
    const auto f = Eigen::Index(std::lower_bound(cdf.begin(), cdf.end(), U(rng) * total) - cdf.begin());
    double r1 = U(rng), r2 = U(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)), c = mesh.vertices.col(mesh.faces(2, f));
    const Eigen::Vector3d n = inward * (b - a).cross(c - a).normalized();
    cand.push_back({a + r1 * (b - a) + r2 * (c - a), n, int(f)});
  }
  // Torques about the centroid of the candidates (the quality is not frame-invariant).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& c : cand) centre += c.point;
  centre /= double(cand.size());
  auto quality = [&](const std::vector<int>& idx) {
    std::vector<Contact> cs;
    for (int i : idx) cs.push_back({cand[std::size_t(i)].point - centre, cand[std::size_t(i)].normal, cand[std::size_t(i)].face});
    for (std::size_t a = 0; a < cs.size(); ++a)
      for (std::size_t b = a + 1; b < cs.size(); ++b)
        if ((cs[a].point - cs[b].point).norm() < opt.min_distance) return -1e9;
    return grasp_quality(cs, L).epsilon;
  };
  std::uniform_int_distribution<int> pick(0, int(cand.size()) - 1);
  std::vector<int> best(7);
  double best_eps = -1e18;
  for (int t = 0; t < opt.random_sets; ++t) {
    std::vector<int> idx(7);
    for (int& i : idx) i = pick(rng);
    const double e = quality(idx);
    if (e > best_eps) best_eps = e, best = idx;
  }
  g.best_random_epsilon = best_eps;
  // Local search: move one finger to one of its 12 nearest candidates when that raises ε.
  const int near = std::min<int>(12, int(cand.size()) - 1);
  std::vector<std::vector<int>> neighbours(cand.size());
  for (std::size_t i = 0; i < cand.size(); ++i) {
    std::vector<std::pair<double, int>> d;
    for (std::size_t j = 0; j < cand.size(); ++j)
      if (j != i) d.push_back({(cand[i].point - cand[j].point).squaredNorm(), int(j)});
    std::partial_sort(d.begin(), d.begin() + near, d.end());
    for (int k = 0; k < near; ++k) neighbours[i].push_back(d[std::size_t(k)].second);
  }
  for (int round = 0; round < opt.refine_rounds; ++round) {
    bool improved = false;
    for (int f = 0; f < 7; ++f)
      for (int nb : neighbours[std::size_t(best[std::size_t(f)])]) {
        std::vector<int> trial = best;
        trial[std::size_t(f)] = nb;
        const double e = quality(trial);
        if (e > best_eps) best_eps = e, best = trial, improved = true;
      }
    if (!improved) break;
  }
  for (int i : best) g.contacts.push_back(cand[std::size_t(i)]);
  std::vector<Contact> centred = g.contacts;
  for (auto& c : centred) c.point -= centre;
  g.quality = grasp_quality(centred, L);
  g.found = g.quality.form_closure;
  if (!g.found) g.reason = "no form-closure set among the candidates (try more --candidates)";
  return g;
}

}  // namespace reuleaux
