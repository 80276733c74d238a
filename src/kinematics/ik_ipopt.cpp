#include <reuleaux/kinematics/ik_ipopt.hpp>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <vector>

namespace reuleaux {
namespace {

using Ipopt::Index;
using Ipopt::Number;

/// min ½ w |q − seed|² subject to e_k(q) = 0 for every task row k the task constrains (the pose's
/// six, or the position's three) and lower ≤ q ≤ upper; the constraint Jacobian is −A of
/// task_jacobian, the Hessian a limited-memory approximation.
class NearestSolution : public Ipopt::TNLP {
 public:
  NearestSolution(const Chain& c, const SE3<double>& g, const Eigen::VectorXd& start, const Eigen::VectorXd& seed, const IkOptions& o)
      : chain_(c), goal_(g), start_(start), seed_(seed), o_(o), best_(start) {
    for (int k = 0; k < 6; ++k)
      if (o.position_only ? k >= 3 : o.weights(k) != 0) rows_.push_back(k);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = Index(chain_.dof()), m = Index(rows_.size()), nnz_jac_g = n * m, nnz_h_lag = 0, style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* lo, Number* hi, Index m, Number* g_lo, Number* g_hi) override {
    for (Index i = 0; i < n; ++i) {
      const Joint& j = chain_.joints[std::size_t(i)];
      lo[i] = j.continuous || !std::isfinite(j.lower) ? -2e19 : j.lower;
      hi[i] = j.continuous || !std::isfinite(j.upper) ? 2e19 : j.upper;
    }
    for (Index k = 0; k < m; ++k) g_lo[k] = g_hi[k] = 0;
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = start_(i);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = 0.5 * o_.seed_weight * (Eigen::Map<const Eigen::VectorXd>(x, n) - seed_).squaredNorm();
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    Eigen::Map<Eigen::VectorXd>(g, n) = o_.seed_weight * (Eigen::Map<const Eigen::VectorXd>(x, n) - seed_);
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    const Vector6<double> e = task_error(goal_, forward_kinematics(chain_, Eigen::Map<const Eigen::VectorXd>(x, n)), o_);
    for (std::size_t k = 0; k < rows_.size(); ++k) g[k] = e(rows_[k]);
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* row, Index* col, Number* values) override {
    if (!values) {
      for (Index k = 0; k < m; ++k)
        for (Index i = 0; i < n; ++i) row[k * n + i] = k, col[k * n + i] = i;
      return true;
    }
    Eigen::Matrix<double, 6, Eigen::Dynamic> J, A;
    const SE3<double> T = forward_kinematics(chain_, Eigen::Map<const Eigen::VectorXd>(x, n), J);
    Twist<double> pose;
    task_error(goal_, T, o_, &pose);
    task_jacobian(pose, T, J, o_, A);
    for (Index k = 0; k < m; ++k)
      for (Index i = 0; i < n; ++i) values[k * n + i] = -A(rows_[std::size_t(k)], i);  // de/dq = −A
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    best_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  const Eigen::VectorXd& solution() const { return best_; }

 private:
  const Chain& chain_;
  SE3<double> goal_;
  Eigen::VectorXd start_, seed_;
  const IkOptions& o_;
  std::vector<int> rows_;
  Eigen::VectorXd best_;
};

}  // namespace

IkResult ik_ipopt(const Chain& chain, const SE3<double>& goal, const Eigen::VectorXd& seed, const IkOptions& opt) {
  // An exact solution first (Newton with its restarts and seed table, in the same budget); Ipopt
  // then moves it, along the solutions, to the one nearest the seed. A solution is never traded
  // for nearness: Ipopt's answer is taken only when it still meets the tolerance.
  IkResult r = ik_newton(chain, goal, seed, opt);
  r.method = "ipopt";
  if (!r.success || !(opt.seed_weight > 0)) return r;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetNumericValue("constr_viol_tol", 0.1 * opt.max_residual);
  app->Options()->SetIntegerValue("max_iter", opt.max_iterations * 2);
  if (opt.timeout_ms > 0) app->Options()->SetNumericValue("max_cpu_time", std::max(1e-3, opt.timeout_ms / 1000));
  if (app->Initialize() != Ipopt::Solve_Succeeded) return r;
  const Eigen::VectorXd preferred = clamp_to_limits(chain, seed);
  Ipopt::SmartPtr<NearestSolution> nlp = new NearestSolution(chain, goal, r.q, preferred, opt);
  app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats)) r.iterations += stats->IterationCount();
  // Ipopt meets the constraints to its own tolerance; a few Newton steps from its answer bring
  // the residual back to the tolerance asked (they move it by about that residual, not along
  // the solutions).
  IkOptions polish = opt;
  polish.restarts = 0, polish.table = nullptr, polish.table_on_failure = false;
  const IkResult near = ik_newton(chain, goal, clamp_to_limits(chain, nlp->solution()), polish);
  r.iterations += near.iterations;
  if (near.success && (near.q - preferred).squaredNorm() < (r.q - preferred).squaredNorm()) r.q = near.q, r.residual = near.residual;
  return r;
}

}  // namespace reuleaux
