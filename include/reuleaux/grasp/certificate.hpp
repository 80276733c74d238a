// Exact certificates for frictionless grasps, from CGAL (only src/adapters/cgal_grasp.cpp includes
// it). The contact wrenches are those of grasp.hpp, (p − origin) × n / L and n.
#pragma once

#include <reuleaux/grasp/grasp.hpp>

namespace reuleaux {

/// First-order form closure decided as the linear program of docs/maths.md §4: rank W = 6 and some
/// k ≥ 1 (componentwise) with W k = 0. The LP is solved by CGAL's simplex solver in exact
/// arithmetic on the given doubles, so the verdict has no tolerance. (Strictness matters: with
/// k ≥ 0 instead, contacts on a cylinder pass.)
struct ClosureCertificate {
  bool form_closure = false;
  int rank = 0;
  Eigen::VectorXd multipliers;  ///< with closure: k ≥ 1 with Σ kᵢ wᵢ = 0, the least-sum such k
  /// Without closure, a twist every contact allows (wᵢ·s ≥ 0 for all i): a null twist of W when the
  /// rank is short, else one maximising Σ wᵢ·s over |s|∞ ≤ 1 (a second exact LP), for which some
  /// contact strictly separates.
  Twist<double> escape;
};

ClosureCertificate certify_form_closure(const std::vector<Contact>& contacts, double torque_scale,
                                        const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// Ferrari–Canny ε of the columns of W (any number) from CGAL's d-dimensional triangulation: its
/// infinite cells are the hull's facets. Independent of wrench_hull_facets and of the simplex
/// formula, and not limited to max_fingers. 0 when the hull is flat in R⁶.
double hull_epsilon(const WrenchMatrix& W);

}  // namespace reuleaux
