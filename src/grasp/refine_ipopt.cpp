#include <reuleaux/grasp/refine.hpp>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <Eigen/LU>

#include <limits>

namespace reuleaux {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class GraspProgram : public Ipopt::TNLP {
 public:
  GraspProgram(const TriangleMesh& mesh, std::vector<SurfacePoint> start, std::vector<WrenchFacet> facets, double inward, double L,
               const Eigen::Vector3d& origin, double min_distance, double t0)
      : mesh_(mesh),
        points_(std::move(start)),
        facets_(std::move(facets)),
        inward_(inward),
        L_(L),
        origin_(origin),
        d2_(min_distance * min_distance),
        t0_(t0) {
    k_ = int(points_.size());
    if (min_distance > 0)
      for (int a = 0; a < k_; ++a)
        for (int b = a + 1; b < k_; ++b) pairs_.push_back({a, b});
  }
  const std::vector<SurfacePoint>& solution() const { return points_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = 2 * k_ + 1;
    m = Index(facets_.size() + std::size_t(k_) + pairs_.size());
    nnz_jac = m * n;  // dense: small
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i + 1 < n; ++i) xl[i] = 0, xu[i] = 1;
    xl[n - 1] = -2e19, xu[n - 1] = 2e19;
    Index r = 0;
    for (std::size_t f = 0; f < facets_.size(); ++f, ++r) gl[r] = 0, gu[r] = 2e19;  // offset_f − t ≥ 0
    for (int i = 0; i < k_; ++i, ++r) gl[r] = -2e19, gu[r] = 1;                     // b1 + b2 ≤ 1
    for (std::size_t p = 0; p < pairs_.size(); ++p, ++r) gl[r] = 0, gu[r] = 2e19;   // |pa − pb|² − d² ≥ 0
    return r == m;
  }
  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (int i = 0; i < k_; ++i) x[2 * i] = points_[std::size_t(i)].b1, x[2 * i + 1] = points_[std::size_t(i)].b2;
    x[2 * k_] = t0_;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = -x[n - 1];
    return true;
  }
  bool eval_grad_f(Index n, const Number*, bool, Number* g) override {
    for (Index i = 0; i < n; ++i) g[i] = 0;
    g[n - 1] = -1;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    update(x);
    Index r = 0;
    for (const WrenchFacet& f : facets_) g[r++] = facet_offset(W_, f) - x[2 * k_];
    for (int i = 0; i < k_; ++i) g[r++] = x[2 * i] + x[2 * i + 1];
    for (const auto& [a, b] : pairs_) g[r++] = (moving_[std::size_t(a)].contact.point - moving_[std::size_t(b)].contact.point).squaredNorm() - d2_;
    // A facet through the origin has no finite offset: tell Ipopt to step back.
    return r == m && Eigen::Map<const Eigen::VectorXd>(g, m).allFinite();
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* row, Index* col, Number* values) override {
    if (!values) {
      for (Index r = 0, e = 0; r < m; ++r)
        for (Index c = 0; c < n; ++c, ++e) row[e] = r, col[e] = c;
      return true;
    }
    update(x);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(values, m, n);
    J.setZero();
    Index r = 0;
    for (const WrenchFacet& f : facets_) {
      Eigen::Matrix<double, 6, 6> grad;
      facet_offset(W_, f, &grad);
      for (int s = 0; s < 6; ++s) {
        const int i = f.vertices[std::size_t(s)];
        J.block<1, 2>(r, 2 * i) = grad.col(s).transpose() * moving_[std::size_t(i)].dwrench;
      }
      J(r++, n - 1) = -1;
    }
    for (int i = 0; i < k_; ++i, ++r) J(r, 2 * i) = J(r, 2 * i + 1) = 1;
    for (const auto& [a, b] : pairs_) {
      const Eigen::Vector3d d = moving_[std::size_t(a)].contact.point - moving_[std::size_t(b)].contact.point;
      J.block<1, 2>(r, 2 * a) = 2 * d.transpose() * moving_[std::size_t(a)].dpoint;
      J.block<1, 2>(r, 2 * b) = -2 * d.transpose() * moving_[std::size_t(b)].dpoint;
      ++r;
    }
    return r == m;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    for (int i = 0; i < k_; ++i) {
      // Back onto the closed triangle (Ipopt may end a hair outside a bound).
      double b1 = std::clamp(x[2 * i], 0.0, 1.0), b2 = std::clamp(x[2 * i + 1], 0.0, 1.0);
      if (b1 + b2 > 1) {
        const double s = b1 + b2;
        b1 /= s, b2 /= s;
      }
      points_[std::size_t(i)].b1 = b1, points_[std::size_t(i)].b2 = b2;
    }
  }

 private:
  void update(const Number* x) {
    moving_.clear();
    W_.resize(6, k_);
    for (int i = 0; i < k_; ++i) {
      moving_.push_back(moving_contact(mesh_, {points_[std::size_t(i)].face, x[2 * i], x[2 * i + 1]}, inward_, L_, origin_));
      W_.col(i) = moving_.back().wrench;
    }
  }

  const TriangleMesh& mesh_;
  std::vector<SurfacePoint> points_;
  std::vector<WrenchFacet> facets_;
  double inward_, L_;
  Eigen::Vector3d origin_;
  double d2_, t0_;
  int k_ = 0;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<MovingContact> moving_;
  WrenchMatrix W_;
};

}  // namespace

Grasp refine_grasp(const TriangleMesh& mesh, const Grasp& start, const GraspOptions& opt, int max_rounds, RefineReport* report) {
  Grasp best = start;
  if (start.contacts.empty()) return best;
  for (const Contact& c : start.contacts)
    if (c.face < 0 || c.face >= mesh.faces.cols()) return best;  // not on this mesh: nothing to slide along
  const double L = start.torque_scale, inward = inward_sign(mesh);
  const Eigen::Vector3d& origin = start.torque_origin;
  const Eigen::Matrix3Xi neighbours = face_neighbours(mesh);
  const std::vector<bool> excluded = face_mask(mesh, opt.excluded_faces);
  auto contacts_at = [&](const std::vector<SurfacePoint>& at) {
    std::vector<Contact> cs;
    for (const SurfacePoint& s : at) cs.push_back(contact_at(mesh, s, inward));
    return cs;
  };

  std::vector<SurfacePoint> points;
  for (const Contact& c : start.contacts) points.push_back(locate(mesh, c.face, c.point));
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-9);
  app->Options()->SetNumericValue("bound_relax_factor", 0);
  app->Options()->SetIntegerValue("max_iter", 300);
  if (app->Initialize() != Ipopt::Solve_Succeeded) return best;

  RefineReport rep;
  int stale = 0;
  for (int round = 0; round < max_rounds && stale < 3; ++round) {
    const WrenchMatrix W = contact_wrenches(contacts_at(points), L, origin);
    const std::vector<WrenchFacet> facets = wrench_hull_facets(W);
    if (facets.empty()) break;
    double t0 = std::numeric_limits<double>::infinity();
    for (const WrenchFacet& f : facets) t0 = std::min(t0, f.offset);
    Ipopt::SmartPtr<GraspProgram> nlp = new GraspProgram(mesh, points, facets, inward, L, origin, opt.min_distance, t0);
    app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    ++rep.rounds;
    points = nlp->solution();
    const std::vector<Contact> moved = contacts_at(points);
    const GraspQuality q = grasp_quality(moved, L, origin);
    // Ipopt meets the distance constraints to its tolerance, hence the relative 1e-9.
    if (q.epsilon > best.quality.epsilon + 1e-9 * std::abs(best.quality.epsilon) && fingers_apart(moved, opt.min_distance * (1 - 1e-9))) {
      best.contacts = moved, best.quality = q, stale = 0;
    } else {
      ++stale;
    }
    // Contacts on an edge with a smooth continuation cross it.
    bool crossed = false;
    for (SurfacePoint& s : points)
      if (cross_smooth_edge(mesh, neighbours, excluded, s)) crossed = true, ++rep.crossings;
    if (!crossed) break;
  }
  best.found = best.quality.form_closure;
  if (report) *report = rep;
  return best;
}

}  // namespace reuleaux
