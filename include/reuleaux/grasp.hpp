// Frictionless grasps (maths.md §4): a point contact pushes along the inward surface normal, so
// it exerts the wrench of that normal line, w = (p × n, n) with torques divided by a stated
// length. First-order form closure: the contact wrenches positively span R⁶ (at least 7 contacts).
// With exactly 7 in general position their convex hull is a 6-simplex, and both the certificate and
// the Ferrari–Canny quality come from one 7×7 solve:
//   [W; 1ᵀ] λ = [x; 1] gives the barycentric coordinates λ(x); form closure ⇔ λ(0) > 0, and
//   ε = min_j λ_j(0) / |∇λ_j|, the distance from the origin to the nearest facet.
#pragma once

#include <reuleaux/analysis.hpp>
#include <reuleaux/surface.hpp>

#include <string>
#include <vector>

namespace reuleaux {

struct Contact {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  ///< unit, pointing into the part (the direction the finger pushes)
  int face = -1;           ///< mesh face, when known
};

struct GraspQuality {
  bool form_closure = false;
  int rank = 0;                 ///< of the 6 × k contact wrench matrix
  double epsilon = 0;           ///< Ferrari–Canny L1 ε (≤ 0 without closure), torque length `torque_scale`
  Eigen::VectorXd multipliers;  ///< λ(0) (7 contacts): strictly positive ⇔ closure
  Twist<double> escape;         ///< without closure: a twist that every contact allows (w·s ≥ 0)
};

/// Quality of exactly 7 contacts, torques divided by `torque_scale` (e.g. the part's RMS radius).
GraspQuality grasp_quality(const std::vector<Contact>& contacts, double torque_scale);

struct GraspOptions {
  int fingers = 7;             ///< only 7 is supported (the 6-simplex case)
  int candidates = 2000;       ///< surface points drawn by area as contact candidates
  int random_sets = 1000;      ///< random 7-sets tried before refinement
  int refine_rounds = 40;      ///< local search rounds over neighbouring candidates
  double min_distance = 0;     ///< between fingers, input units
  std::vector<int> excluded_faces;  ///< faces no finger may touch (exclusion zones)
  unsigned seed = 1;
};

struct Grasp {
  bool found = false;
  std::vector<Contact> contacts;
  GraspQuality quality;
  double best_random_epsilon = 0;  ///< the best of the random sets, before refinement
  double torque_scale = 1;
  std::string reason;              ///< when not found
};

/// Synthesises a 7-contact frictionless grasp on a closed mesh (normals oriented outward by the
/// mesh's winding, made consistent by the sign of its volume): the best of `random_sets` random
/// sets of candidates, then local search that moves one finger at a time to a nearby candidate
/// while ε grows. A part with a continuous symmetry has none (its symmetry twist defeats every
/// grasp); `symmetry` is checked first and named in `reason`.
Grasp synthesise_grasp(const TriangleMesh& mesh, const Symmetry& symmetry, double torque_scale, const GraspOptions& options = {});

}  // namespace reuleaux
