// Inverse kinematics that chooses among exact solutions, through Ipopt (only ik_ipopt.cpp includes
// Ipopt): from an exact solution q₀ (ik_newton), the equality-constrained program
//   min ½ w |q − seed|²   subject to   e(q) = 0 (the task's rows),   lower ≤ q ≤ upper,
// with the constraint Jacobian −A of task_jacobian and a limited-memory Hessian, so that a seed
// weight picks the solution nearest the seed (on a redundant arm's self-motion) and never trades
// the residual for it.
#pragma once

#include <reuleaux/kinematics/chain.hpp>

namespace reuleaux {

/// ik_newton's solution, moved by Ipopt to the one nearest the seed when `options.seed_weight` > 0
/// (and kept when Ipopt's answer no longer meets `options.max_residual`). The time budget bounds
/// both stages.
IkResult ik_ipopt(const Chain& chain, const SE3<double>& goal, const Eigen::VectorXd& seed, const IkOptions& options = {});

}  // namespace reuleaux
