#include <reuleaux/kinematics/chain.hpp>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace reuleaux {
namespace {

using Jac = Eigen::Matrix<double, 6, Eigen::Dynamic>;

double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

/// Clamps q into the joint limits in place (continuous joints wrap to (−π, π]).
void clamp_in_place(const Chain& chain, Eigen::VectorXd& q) {
  for (std::size_t i = 0; i < chain.dof(); ++i) {
    const Joint& j = chain.joints[i];
    double& x = q(Eigen::Index(i));
    x = j.continuous ? wrap(x) : std::clamp(x, j.lower, j.upper);
  }
}

/// Solves min |A dq − e|² + λ|dq|²: (AᵀA + λI) dq = Aᵀe.
Eigen::VectorXd damped_solve(const Jac& A, const Vector6<double>& e, double lambda) {
  Eigen::MatrixXd H = A.transpose() * A;
  H.diagonal().array() += lambda;
  return H.ldlt().solve(A.transpose() * e);
}

/// e^{q S} of a joint: by the unit-screw form when S has a unit or zero ω, as every joint the
/// constructors and the robot readers make has, else by the general exponential.
SE3<double> joint_motion(const Joint& joint, double q) {
  const double w2 = joint.screw.omega().squaredNorm();
  return w2 == 0 || std::abs(w2 - 1) < 1e-12 ? exp_unit_screw(joint.screw, q) : exp(joint.screw * q);
}

}  // namespace

Joint Joint::revolute(const std::string& name, const Eigen::Vector3d& axis, const Eigen::Vector3d& point) {
  Joint j;
  j.name = name, j.type = JointType::revolute, j.screw = Twist<double>::rotation(axis, point);
  return j;
}
Joint Joint::prismatic(const std::string& name, const Eigen::Vector3d& direction) {
  Joint j;
  j.name = name, j.type = JointType::prismatic, j.screw = Twist<double>::translation(direction);
  return j;
}
Joint Joint::helical(const std::string& name, const Eigen::Vector3d& axis, const Eigen::Vector3d& point, double pitch) {
  Joint j;
  j.name = name, j.type = JointType::helical, j.screw = Twist<double>::screw(axis, point, pitch);
  return j;
}

const char* to_string(JointType t) {
  switch (t) {
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
    case JointType::helical: return "helical";
  }
  return "?";
}

void Chain::add_cylindrical(const std::string& name, const Eigen::Vector3d& axis, const Eigen::Vector3d& point) {
  joints.push_back(Joint::revolute(name + "_rotation", axis, point));
  joints.push_back(Joint::prismatic(name + "_translation", axis));
}
void Chain::add_spherical(const std::string& name, const Eigen::Vector3d& center) {
  // Z-Y-X axes through the centre: a product of three rotations covers SO(3) (singular only where
  // the middle angle is ±π/2, as every three-angle chart).
  joints.push_back(Joint::revolute(name + "_z", Eigen::Vector3d::UnitZ(), center));
  joints.push_back(Joint::revolute(name + "_y", Eigen::Vector3d::UnitY(), center));
  joints.push_back(Joint::revolute(name + "_x", Eigen::Vector3d::UnitX(), center));
}
void Chain::add_planar(const std::string& name, const Eigen::Vector3d& normal, const Eigen::Vector3d& point) {
  const Eigen::Vector3d n = normal.normalized();
  const auto [t1, t2] = perpendicular_basis(n);
  joints.push_back(Joint::prismatic(name + "_u", t1));
  joints.push_back(Joint::prismatic(name + "_v", t2));
  joints.push_back(Joint::revolute(name + "_rotation", n, point));
}

SE3<double> forward_kinematics(const Chain& chain, const Eigen::VectorXd& q) {
  if (chain.dof() == 0) return chain.home;
  SE3<double> K = joint_motion(chain.joints[0], q(0));  // no product with the identity
  for (std::size_t i = 1; i < chain.dof(); ++i) K = K * joint_motion(chain.joints[i], q(Eigen::Index(i)));
  return K * chain.home;
}

SE3<double> forward_kinematics_body(const Chain& chain, const Eigen::VectorXd& q) {
  const SE3<double> Minv = chain.home.inverse();
  SE3<double> T = chain.home;
  for (std::size_t i = 0; i < chain.dof(); ++i) T = T * exp(transform(Minv, chain.joints[i].screw) * q(Eigen::Index(i)));
  return T;
}

SE3<double> forward_kinematics(const Chain& chain, const Eigen::VectorXd& q, Jac& J) {
  J.resize(6, Eigen::Index(chain.dof()));
  if (chain.dof() == 0) return chain.home;
  J.col(0) = chain.joints[0].screw.coeffs;  // the first joint's screw is where the home pose put it
  SE3<double> K = joint_motion(chain.joints[0], q(0));
  for (std::size_t i = 1; i < chain.dof(); ++i) {
    J.col(Eigen::Index(i)) = transform(K, chain.joints[i].screw).coeffs;  // Ad(e^{q₁S₁}⋯e^{qᵢ₋₁Sᵢ₋₁}) Sᵢ
    K = K * joint_motion(chain.joints[i], q(Eigen::Index(i)));
  }
  return K * chain.home;
}

ChainData::ChainData(const Chain& chain)
    : jacobian(6, Eigen::Index(chain.dof())),
      error_jacobian(6, Eigen::Index(chain.dof())),
      normal_matrix(Eigen::Index(chain.dof()), Eigen::Index(chain.dof())),
      solver(Eigen::Index(chain.dof())),
      step(Eigen::Index(chain.dof())),
      trial(Eigen::Index(chain.dof())),
      trial_jacobian(6, Eigen::Index(chain.dof())) {}

SE3<double> forward_kinematics(const Chain& chain, const Eigen::VectorXd& q, ChainData& data) { return forward_kinematics(chain, q, data.jacobian); }

Jac jacobian_space(const Chain& chain, const Eigen::VectorXd& q) {
  Jac J;
  forward_kinematics(chain, q, J);
  return J;
}

Jac jacobian_body(const Chain& chain, const Eigen::VectorXd& q) {
  Jac J;
  const SE3<double> T = forward_kinematics(chain, q, J);
  return Ad(T.inverse()) * J;
}

Eigen::VectorXd middle_of_limits(const Chain& chain) {
  Eigen::VectorXd q(Eigen::Index(chain.dof()));
  for (std::size_t i = 0; i < chain.dof(); ++i) {
    const Joint& j = chain.joints[i];
    q(Eigen::Index(i)) = std::isfinite(j.lower) && std::isfinite(j.upper) && !j.continuous ? 0.5 * (j.lower + j.upper) : 0.0;
  }
  return q;
}

Dexterity dexterity(const Chain& chain, const Eigen::VectorXd& q) {
  const Jac J = jacobian_space(chain, q);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const Eigen::VectorXd s = svd.singularValues();
  Dexterity d;
  d.manipulability = s.prod();  // sqrt(det(J Jᵀ)) over the min(6, n) singular values
  d.min_singular_value = s.size() ? s(s.size() - 1) : 0;
  d.condition = d.min_singular_value > 0 ? s(0) / d.min_singular_value : std::numeric_limits<double>::infinity();
  return d;
}

Eigen::VectorXd clamp_to_limits(const Chain& chain, Eigen::VectorXd q) {
  clamp_in_place(chain, q);
  return q;
}

Twist<double> pose_error(const SE3<double>& goal, const SE3<double>& current) { return log(goal * current.inverse()); }

Vector6<double> task_error(const SE3<double>& goal, const SE3<double>& T, const IkOptions& opt, Twist<double>* pose) {
  if (opt.position_only) {
    if (pose) *pose = Twist<double>(Vector6<double>::Zero());
    Vector6<double> e;
    e << 0, 0, 0, goal.t - T.t;
    return e;
  }
  const Twist<double> err = pose_error(goal, T);
  if (pose) *pose = err;
  return (opt.weights.array() == 1).all() ? err.coeffs : Vector6<double>(opt.weights.cwiseProduct(err.coeffs));
}

void task_jacobian(const Twist<double>& pose, const SE3<double>& T, const Eigen::Matrix<double, 6, Eigen::Dynamic>& J, const IkOptions& opt,
                   Eigen::Matrix<double, 6, Eigen::Dynamic>& A) {
  if (opt.position_only) {
    // ṗ = v + ω × p = (J_v − [p]× J_ω) q̇ for the tool point p; the rotation rows are free.
    A.resize(6, J.cols());
    A.topRows<3>().setZero();
    A.bottomRows<3>().noalias() = J.bottomRows<3>() - hat(T.t) * J.topRows<3>();
    return;
  }
  A.noalias() = dexp_right_inverse(pose) * J;
  if (!(opt.weights.array() == 1).all()) A = opt.weights.asDiagonal() * A;
}

namespace {

/// One Newton run from q; returns true on convergence. `deadline` bounds the time. Every buffer is
/// in `d`, so that an iteration allocates nothing.
bool newton_run(const Chain& chain, const SE3<double>& goal, Eigen::VectorXd& q, const IkOptions& opt, int& iterations, double& residual,
                std::chrono::steady_clock::time_point deadline, bool timed, ChainData& d) {
  SE3<double> T = forward_kinematics(chain, q, d.jacobian);
  Twist<double> pose;  // the unweighted pose error at T, for the derivative
  Vector6<double> e = task_error(goal, T, opt, &pose);
  residual = e.norm();
  double lambda = opt.damping;
  double residual_10_ago = residual;
  for (int it = 0; it < opt.max_iterations; ++it) {
    if (residual < opt.max_residual) return true;
    if (timed && std::chrono::steady_clock::now() > deadline) return false;
    // Newton near a solution converges quadratically; a run that has not halved its residual in
    // ten iterations is crawling along a singular or limit-bound path: another start pays better.
    if (it % 10 == 0 && it > 0) {
      if (residual > 0.5 * residual_10_ago) return false;
      residual_10_ago = residual;
    }
    ++iterations;
    // A = −de/dq (for the pose, dexp(−e)⁻¹ J: the exact derivative of the logarithmic error).
    task_jacobian(pose, T, d.jacobian, opt, d.error_jacobian);
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      // The damped least-squares step: (AᵀA + λI) dq = Aᵀe.
      d.normal_matrix.noalias() = d.error_jacobian.transpose() * d.error_jacobian;
      d.normal_matrix.diagonal().array() += lambda;
      d.solver.compute(d.normal_matrix);
      d.step.noalias() = d.error_jacobian.transpose() * e;
      d.solver.solveInPlace(d.step);
      d.trial = q + d.step;
      clamp_in_place(chain, d.trial);
      const SE3<double> Tn = forward_kinematics(chain, d.trial, d.trial_jacobian);
      Twist<double> pose_n;
      const Vector6<double> en = task_error(goal, Tn, opt, &pose_n);
      const double rn = en.norm();
      if (rn < residual) {
        q.swap(d.trial), d.jacobian.swap(d.trial_jacobian), T = Tn, pose = pose_n, e = en, residual = rn, improved = true;
        lambda = std::max(lambda * 0.3, 1e-12);
      } else {
        lambda *= 10;
      }
    }
    if (!improved) return residual < opt.max_residual;
  }
  return residual < opt.max_residual;
}

}  // namespace

Eigen::VectorXd random_configuration(const Chain& chain, std::mt19937& rng) {
  Eigen::VectorXd q(Eigen::Index(chain.dof()));
  for (std::size_t i = 0; i < chain.dof(); ++i) {
    const Joint& j = chain.joints[i];
    // Unlimited joints: a turn either way, but a helical joint may need many turns to advance.
    const double span = j.type == JointType::helical ? 10 * M_PI : M_PI;
    const double lo = std::isfinite(j.lower) && !j.continuous ? j.lower : -span;
    const double hi = std::isfinite(j.upper) && !j.continuous ? j.upper : span;
    q(Eigen::Index(i)) = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

IkSeedTable make_seed_table(const Chain& chain, std::size_t count, unsigned seed) {
  IkSeedTable t;
  std::mt19937 rng(seed);
  t.pose.resize(7, Eigen::Index(count));
  for (std::size_t j = 0; j < count; ++j) {
    t.q.push_back(random_configuration(chain, rng));
    const SE3<double> T = forward_kinematics(chain, t.q.back());
    t.pose.col(Eigen::Index(j)) << T.t, quaternion(T.rotation());
  }
  if (count > 0) {
    const Eigen::Vector3d mean = t.pose.topRows<3>().rowwise().mean();
    t.length_scale = std::sqrt((t.pose.topRows<3>().colwise() - mean).squaredNorm() / double(count));
    if (!(t.length_scale > 0)) t.length_scale = 1;
  }
  return t;
}

std::vector<std::size_t> nearest_seeds(const IkSeedTable& table, const SE3<double>& goal, std::size_t k) {
  const Eigen::Vector4d qg = quaternion(goal.rotation());
  const double inv_l2 = 1 / (table.length_scale * table.length_scale);
  const Eigen::Index n = Eigen::Index(table.size());
  Eigen::VectorXd d(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto c = table.pose.col(j);
    const double dot = qg(0) * c(3) + qg(1) * c(4) + qg(2) * c(5) + qg(3) * c(6);
    d(j) = (c.head<3>() - goal.t).squaredNorm() * inv_l2 + (1 - dot * dot);
  }
  std::vector<std::size_t> order(static_cast<std::size_t>(n));
  for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
  k = std::min(k, order.size());
  std::partial_sort(order.begin(), order.begin() + long(k), order.end(),
                    [&](std::size_t a, std::size_t b) { return d(Eigen::Index(a)) < d(Eigen::Index(b)); });
  order.resize(k);
  return order;
}

IkResult ik_newton(const Chain& chain, const SE3<double>& goal, const Eigen::VectorXd& seed, const IkOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  const bool timed = opt.timeout_ms > 0;
  const auto deadline = start + std::chrono::microseconds(std::int64_t(opt.timeout_ms * 1000));
  IkResult r;
  r.method = "newton";
  std::mt19937 rng(opt.seed);
  Eigen::VectorXd best = clamp_to_limits(chain, seed);
  double best_res = std::numeric_limits<double>::infinity();
  ChainData data(chain);
  // The seed, then the table's entries nearest the goal, then random configurations.
  const std::vector<std::size_t> near =
      opt.table && opt.table_starts > 0 ? nearest_seeds(*opt.table, goal, std::size_t(opt.table_starts)) : std::vector<std::size_t>();
  const int starts = 1 + int(near.size()) + opt.restarts;
  for (int attempt = 0; attempt < starts; ++attempt) {
    Eigen::VectorXd q = attempt == 0                  ? clamp_to_limits(chain, seed)
                        : attempt <= int(near.size()) ? opt.table->q[near[std::size_t(attempt - 1)]]
                                                      : random_configuration(chain, rng);
    double res = 0;
    const bool ok = newton_run(chain, goal, q, opt, r.iterations, res, deadline, timed, data);
    if (res < best_res) best_res = res, best = q;
    if (ok) break;
    if (timed && std::chrono::steady_clock::now() > deadline) break;
  }
  r.q = best;
  r.residual = best_res;
  r.success = best_res < opt.max_residual;
  r.timed_out = !r.success && timed && std::chrono::steady_clock::now() > deadline;
  if (!r.success && !opt.table && opt.table_on_failure && opt.table_starts > 0) {
    const IkSeedTable table = make_seed_table(chain);
    IkOptions again = opt;
    again.table = &table;
    again.restarts = 0;
    const IkResult t = ik_newton(chain, goal, best, again);
    if (t.residual < r.residual) r.q = t.q, r.residual = t.residual, r.success = t.success;
    r.timed_out = !r.success && (r.timed_out || t.timed_out);
    r.iterations += t.iterations;
  }
  return r;
}

IkResult ik_screw_path(const Chain& chain, const SE3<double>& goal, const Eigen::VectorXd& seed, const IkOptions& opt) {
  Eigen::VectorXd q = clamp_to_limits(chain, seed);
  const Twist<double> s = pose_error(goal, forward_kinematics(chain, q));
  // Along T(t) = e^{t s} T₀ the tool's space twist is the constant s: J_s(q) q̇ = s.
  const int steps = 20;
  const double h = 1.0 / steps;
  auto qdot = [&](const Eigen::VectorXd& x) { return damped_solve(jacobian_space(chain, x), s.coeffs, opt.damping); };
  int iterations = 0;
  for (int k = 0; k < steps; ++k, ++iterations) {
    const Eigen::VectorXd k1 = qdot(q), k2 = qdot(q + h / 2 * k1), k3 = qdot(q + h / 2 * k2), k4 = qdot(q + h * k3);
    q = clamp_to_limits(chain, q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
  }
  IkOptions polish = opt;
  polish.restarts = 0;
  IkResult r = ik_newton(chain, goal, q, polish);
  if (!r.success) r = ik_newton(chain, goal, seed, opt);  // the path left the limits: restart as Newton
  r.iterations += iterations;
  r.method = "screw-path";
  return r;
}

}  // namespace reuleaux
