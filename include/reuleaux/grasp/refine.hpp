// Continuous refinement of a grasp with Ipopt (only src/adapters/ipopt_grasp.cpp includes it).
//
// Each contact i moves over its face in barycentric coordinates bᵢ = (b1, b2), carrying the
// surface normal the mesh stands for there (normal_at: Phong on smooth meshes, so ε is smooth in
// b). With the facets F of the starting wrench hull, one round solves
//   max t   subject to   t ≤ offset_f(W(b)) for f ∈ F,   bᵢ ≥ 0, b1ᵢ + b2ᵢ ≤ 1,   |pₐ − p_b|² ≥ d²,
// the epigraph form of max ε (ε = min_f offset_f is not smooth, each offset is), with exact
// gradients: ∂offset/∂w from facet_offset, ∂w/∂b from w = ((p − o) × n / L, n). A contact that ends
// on an edge across which the surface continues with the same normal (a flat face split into
// triangles, or a smooth patch) moves to the neighbouring face, and the next round starts from
// there with the hull's facets recomputed. A round's result is kept only if the true ε (from
// grasp_quality) grew, so the refined ε is never below the starting one.
#pragma once

#include <reuleaux/grasp/grasp.hpp>

namespace reuleaux {

struct RefineReport {
  int rounds = 0;     ///< Ipopt solves
  int crossings = 0;  ///< contacts moved to a neighbouring face
};

/// Refines `grasp` (from synthesise_grasp on the same mesh; its torque origin and scale are kept)
/// subject to the exclusion zones and finger distance of `options`. Returns the grasp unchanged
/// when it has no contacts or a contact's face is not a face of `mesh`.
Grasp refine_grasp(const TriangleMesh& mesh, const Grasp& grasp, const GraspOptions& options = {}, int max_rounds = 40, RefineReport* report = nullptr);

}  // namespace reuleaux
