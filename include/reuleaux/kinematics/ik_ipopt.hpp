// Inverse kinematics as a bound-constrained nonlinear program solved by Ipopt (only
// src/adapters/ipopt_ik.cpp includes Ipopt):
//   min ½ |log(T_goal T(q)⁻¹)|² + ½ w |q − seed|²   subject to   lower ≤ q ≤ upper,
// with the exact gradient −(dexp(−e)⁻¹ J_s)ᵀ e + w (q − seed) and a limited-memory Hessian.
#pragma once

#include <reuleaux/kinematics/chain.hpp>

namespace reuleaux {

/// Solves from the seed, then from random configurations within the limits until the tolerance,
/// the restarts or the time budget run out. `options.seed_weight` sets w (a preference for
/// staying near the seed; 0 by default).
IkResult ik_ipopt(const Chain& chain, const SE3<double>& goal, const Eigen::VectorXd& seed, const IkOptions& options = {});

}  // namespace reuleaux
