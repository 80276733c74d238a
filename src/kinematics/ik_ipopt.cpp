#include <reuleaux/kinematics/ik_ipopt.hpp>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <random>

namespace reuleaux {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class IkProgram : public Ipopt::TNLP {
 public:
  IkProgram(const Chain& c, const SE3<double>& g, const Eigen::VectorXd& start, const Eigen::VectorXd& pref, double w)
      : chain_(c), goal_(g), start_(start), pref_(pref), w_(w), best_(start) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = Index(chain_.dof()), m = 0, nnz_jac_g = 0, nnz_h_lag = 0, style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* lo, Number* hi, Index, Number*, Number*) override {
    for (Index i = 0; i < n; ++i) {
      const Joint& j = chain_.joints[std::size_t(i)];
      lo[i] = j.continuous || !std::isfinite(j.lower) ? -2e19 : j.lower;
      hi[i] = j.continuous || !std::isfinite(j.upper) ? 2e19 : j.upper;
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = start_(i);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    const Eigen::Map<const Eigen::VectorXd> q(x, n);
    const Twist<double> e = pose_error(goal_, forward_kinematics(chain_, q));
    f = 0.5 * e.coeffs.squaredNorm() + 0.5 * w_ * (q - pref_).squaredNorm();
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> q(x, n);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    const Twist<double> e = pose_error(goal_, forward_kinematics(chain_, q, J));
    // de/dq = −dexp(−e)⁻¹ J (see pose_error).
    const Eigen::VectorXd grad = -(dexp_right_inverse(e) * J).transpose() * e.coeffs + w_ * (q - pref_);
    Eigen::Map<Eigen::VectorXd>(g, n) = grad;
    return true;
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    best_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  const Eigen::VectorXd& solution() const { return best_; }

 private:
  const Chain& chain_;
  SE3<double> goal_;
  Eigen::VectorXd start_, pref_;
  double w_;
  Eigen::VectorXd best_;
};

}  // namespace

IkResult ik_ipopt(const Chain& chain, const SE3<double>& goal, const Eigen::VectorXd& seed, const IkOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  IkResult r;
  r.method = "ipopt";
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-14);
  app->Options()->SetIntegerValue("max_iter", opt.max_iterations * 2);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.q = seed;
    r.residual = std::numeric_limits<double>::infinity();
    return r;
  }
  std::mt19937 rng(opt.seed);
  r.residual = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt <= opt.restarts; ++attempt) {
    const Eigen::VectorXd start = attempt == 0 ? clamp_to_limits(chain, seed) : random_configuration(chain, rng);
    Ipopt::SmartPtr<IkProgram> nlp = new IkProgram(chain, goal, start, clamp_to_limits(chain, seed), opt.seed_weight);
    app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats)) r.iterations += stats->IterationCount();
    const Eigen::VectorXd q = clamp_to_limits(chain, nlp->solution());
    const double res = pose_error(goal, forward_kinematics(chain, q)).coeffs.norm();
    if (res < r.residual) r.residual = res, r.q = q;
    if (r.residual < opt.max_residual) break;
    if (opt.timeout_ms > 0 && std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() > opt.timeout_ms) break;
  }
  r.success = r.residual < opt.max_residual;
  return r;
}

}  // namespace reuleaux
