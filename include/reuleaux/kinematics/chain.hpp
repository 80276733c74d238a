// Serial chains as products of exponentials (Brockett; Selig's lecture, §6, §9, §11): every 1-dof
// joint is a screw in the home pose, every lower pair a product of such screws.
//   K(q) = e^{q₁S₁} ⋯ e^{qₙSₙ},  T(q) = K(q) M  (space form),
//   T(q) = M e^{q₁B₁} ⋯ e^{qₙBₙ},  Bᵢ = Ad(M⁻¹) Sᵢ  (body form).
// Spatial Jacobian column i: Ad(e^{q₁S₁} ⋯ e^{qᵢ₋₁Sᵢ₋₁}) Sᵢ; body Jacobian Ad(T⁻¹) J_s.
#pragma once

#include <reuleaux/lie/dexp.hpp>
#include <reuleaux/lie/screw.hpp>

#include <Eigen/Cholesky>

#include <limits>
#include <random>
#include <string>
#include <vector>

namespace reuleaux {

enum class JointType { revolute, prismatic, helical };
const char* to_string(JointType t);  ///< "revolute", "prismatic", "helical"

/// A 1-dof joint: its screw in the home pose, space frame. Revolute: (ω, u × ω); prismatic:
/// (0, t); helical: (ω, u × ω + (p / 2π) ω). q is an angle (rad) or a distance (length units).
struct Joint {
  std::string name;
  JointType type = JointType::revolute;
  Twist<double> screw;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool continuous = false;  ///< a revolute joint without limits (wraps)

  static Joint revolute(const std::string& name, const Eigen::Vector3d& axis, const Eigen::Vector3d& point);
  static Joint prismatic(const std::string& name, const Eigen::Vector3d& direction);
  static Joint helical(const std::string& name, const Eigen::Vector3d& axis, const Eigen::Vector3d& point, double pitch);
  bool limited() const { return !continuous && (std::isfinite(lower) || std::isfinite(upper)); }
};

/// A serial chain: joint screws in the home pose and the home pose M of the tool.
struct Chain {
  std::vector<Joint> joints;
  SE3<double> home;
  std::size_t dof() const { return joints.size(); }

  // The three multi-dof lower pairs as products of 1-dof screws.
  /// Rotation about and translation along one axis (cylindrical pair): 2 joints.
  void add_cylindrical(const std::string& name, const Eigen::Vector3d& axis, const Eigen::Vector3d& point);
  /// Three rotations about perpendicular axes through a centre (spherical pair): 3 joints.
  void add_spherical(const std::string& name, const Eigen::Vector3d& center);
  /// Two translations in a plane and the rotation about its normal (planar pair): 3 joints.
  void add_planar(const std::string& name, const Eigen::Vector3d& normal, const Eigen::Vector3d& point);
};

/// Scratch space for one chain, as Pinocchio splits Model from Data: the Chain is the constant
/// model, ChainData every buffer that forward kinematics, the Jacobian and an IK iteration write,
/// sized once here, so that the calls taking it allocate nothing.
struct ChainData {
  explicit ChainData(const Chain& chain);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;        ///< spatial, as the last forward_kinematics left it
  Eigen::Matrix<double, 6, Eigen::Dynamic> error_jacobian;  ///< de/dq of the twist error
  Eigen::MatrixXd normal_matrix;                            ///< AᵀA + λI of a damped step
  Eigen::LDLT<Eigen::MatrixXd> solver;
  Eigen::VectorXd step, trial;
  Eigen::Matrix<double, 6, Eigen::Dynamic> trial_jacobian;
};

/// T(q) = e^{q₁S₁} ⋯ e^{qₙSₙ} M. Precondition: q.size() == dof.
SE3<double> forward_kinematics(const Chain& chain, const Eigen::VectorXd& q);
/// The same pose by the body form M e^{q₁B₁} ⋯ e^{qₙBₙ}.
SE3<double> forward_kinematics_body(const Chain& chain, const Eigen::VectorXd& q);

/// Spatial Jacobian (6 × n, columns = current joint screws in the space frame, ω first):
/// the space twist of the tool is J_s q̇.
Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_space(const Chain& chain, const Eigen::VectorXd& q);
/// Body Jacobian Ad(T⁻¹) J_s: the tool's twist in its own frame.
Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_body(const Chain& chain, const Eigen::VectorXd& q);
/// Pose and spatial Jacobian in one sweep (shares the partial products); allocates nothing when
/// `jacobian` already has n columns.
SE3<double> forward_kinematics(const Chain& chain, const Eigen::VectorXd& q, Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian);
/// The same into data.jacobian, without allocating.
SE3<double> forward_kinematics(const Chain& chain, const Eigen::VectorXd& q, ChainData& data);

/// Yoshikawa's manipulability sqrt(det(J Jᵀ)) (over the rows J has rank in) and the smallest
/// singular value (0 at a singularity) of the spatial Jacobian.
struct Dexterity {
  double manipulability = 0, min_singular_value = 0, condition = 0;
};
Dexterity dexterity(const Chain& chain, const Eigen::VectorXd& q);

/// The default IK seed: each limited joint at the middle of its range, the others at 0.
Eigen::VectorXd middle_of_limits(const Chain& chain);

/// Solved configurations of one chain, to start IK near the goal instead of at random: the poses
/// of `count` random configurations within the limits, each kept as its position and unit
/// quaternion (structure of arrays, so the nearest are found by one linear pass). The IK
/// literature's cached-seed trick; built once per chain (4096 entries: about 1 ms and 0.4 MB).
struct IkSeedTable {
  std::vector<Eigen::VectorXd> q;
  Eigen::Matrix<double, 7, Eigen::Dynamic> pose;  ///< per column: x, y, z, qw, qx, qy, qz
  double length_scale = 1;                        ///< RMS distance of the positions from their mean
  std::size_t size() const { return q.size(); }
};
IkSeedTable make_seed_table(const Chain& chain, std::size_t count = 4096, unsigned seed = 7);
/// Indices of the `k` entries nearest the goal, nearest first, by
/// |p − p_j|² / L² + (1 − (q·q_j)²) (the squared sine of half the rotation between them).
std::vector<std::size_t> nearest_seeds(const IkSeedTable& table, const SE3<double>& goal, std::size_t k);

struct IkOptions {
  double max_residual = 1e-5;  ///< success when |log(T_goal T⁻¹)| is below this (rad and length units mixed, as TRAC-IK)
  int max_iterations = 100;    ///< per start
  int restarts = 50;           ///< random starts within the limits after the seed fails
  double timeout_ms = 5;       ///< wall-clock budget over all starts; ≤ 0 for none
  double damping = 1e-4;       ///< Levenberg–Marquardt damping of the least-squares step
  unsigned seed = 1;           ///< random restarts
  /// ipopt: among the exact solutions, the one that minimises ½ w |q − seed|² (the residual is
  /// never traded for it: the program's constraint is the task error itself).
  double seed_weight = 0;
  /// The task: the pose (default), its error's components weighted (ω first; a zero weight frees
  /// that component), or the tool point's position alone (any orientation).
  Vector6<double> weights = Vector6<double>::Ones();
  bool position_only = false;
  /// newton: after the seed fails, start from the `table_starts` table entries nearest the goal
  /// before the random restarts (none without a table). Not owned.
  const IkSeedTable* table = nullptr;
  int table_starts = 8;
  /// newton without a table: when every start failed, build one (make_seed_table) and try its
  /// nearest entries. For single queries (the program, the Python Chain.ik), where building a
  /// table costs more than most solves; many queries should build one table and pass it.
  bool table_on_failure = false;
};

struct IkResult {
  bool success = false;
  Eigen::VectorXd q;
  double residual = 0;  ///< |W log(T_goal T(q)⁻¹)|, or |p_goal − p(q)| for a position-only task
  int iterations = 0;
  bool timed_out = false;  ///< the time budget ran out before a solution was found
  std::string method;
};

/// The twist error e = log(T_goal T(q)⁻¹) (space frame) and its exact derivative
/// de/dq = −dexp(−e)⁻¹ J_s(q), from log(e^E e^{−δ}) = E − dexp(−E)⁻¹ δ + O(δ²).
Twist<double> pose_error(const SE3<double>& goal, const SE3<double>& current);

/// The error of the task `options` sets at the pose T: pose_error weighted, or (0, p_goal − p) for
/// the tool point p = T.t alone. `pose`, when given, receives the unweighted pose error that
/// task_jacobian takes (zero for a position alone, which needs none).
Vector6<double> task_error(const SE3<double>& goal, const SE3<double>& T, const IkOptions& options, Twist<double>* pose = nullptr);
/// A = −de/dq of that error (6 × n) from the spatial Jacobian J at T: W dexp(−e)⁻¹ J with e = `pose`,
/// task_error's pose error at T, or (0; J_v − [p]× J_ω), the velocity of the tool point.
void task_jacobian(const Twist<double>& pose, const SE3<double>& T, const Eigen::Matrix<double, 6, Eigen::Dynamic>& J, const IkOptions& options,
                   Eigen::Matrix<double, 6, Eigen::Dynamic>& A);

/// Damped least-squares Newton on the twist error with its exact derivative, clamped to the joint
/// limits, from the seed, then from random configurations within the limits.
IkResult ik_newton(const Chain& chain, const SE3<double>& goal, const Eigen::VectorXd& seed, const IkOptions& options = {});

/// The lecture's §11 proposal: follow the screw path T(t) = e^{t s} T₀, s = log(T_goal T₀⁻¹), by
/// integrating J_s(q) q̇ = s over t ∈ [0, 1] (RK4 on damped least squares), then polish with Newton.
IkResult ik_screw_path(const Chain& chain, const SE3<double>& goal, const Eigen::VectorXd& seed, const IkOptions& options = {});

/// A uniformly random configuration within the limits; unlimited joints over a turn either way,
/// helical ones over five turns (they may need many turns to advance).
Eigen::VectorXd random_configuration(const Chain& chain, std::mt19937& rng);

/// Clamps q into the joint limits (continuous joints wrap to (−π, π]).
Eigen::VectorXd clamp_to_limits(const Chain& chain, Eigen::VectorXd q);

}  // namespace reuleaux
