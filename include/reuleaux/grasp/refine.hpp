// Continuous refinement of a grasp: the solve with Ipopt (src/grasp/refine_ipopt.cpp, the only file
// that includes it) and the walk over the surface it relies on (src/grasp/refine.cpp, Eigen only).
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

/// A contact at a surface point with the derivatives of its wrench w = ((p − o) × n / L, n) along
/// the barycentric coordinates (b1, b2): p is affine in b; on smooth meshes n = σ m/|m| with m the
/// interpolated corner normals, so ∂n = σ (I − n nᵀ) ∂m / |m|. Mirrors contact_at.
struct MovingContact {
  Contact contact;
  Vector6<double> wrench;
  Eigen::Matrix<double, 6, 2> dwrench;  ///< ∂w/∂(b1, b2)
  Eigen::Matrix<double, 3, 2> dpoint;   ///< ∂p/∂(b1, b2)
};
MovingContact moving_contact(const TriangleMesh& mesh, const SurfacePoint& s, double inward, double torque_scale,
                             const Eigen::Vector3d& torque_origin);

/// Barycentric coordinates of p (a point on face f) in the (b1, b2) convention of SurfacePoint.
SurfacePoint locate(const TriangleMesh& mesh, Eigen::Index f, const Eigen::Vector3d& p);

/// True when the surface continues smoothly from face f to face g across their shared edge
/// `slot` (corner slot to slot + 1 of f): both give the same normal at the edge's two ends.
bool continues_smoothly(const TriangleMesh& mesh, Eigen::Index f, Eigen::Index g, int slot);

/// One step of a contact's walk: a point on an edge of its face (to 1e-7) across which the surface
/// continues smoothly onto a face that is not excluded moves to that face, just inside it. Returns
/// whether it moved. `neighbours` is face_neighbours(mesh).
bool cross_smooth_edge(const TriangleMesh& mesh, const Eigen::Matrix3Xi& neighbours, const std::vector<bool>& excluded, SurfacePoint& s);

/// Refines `grasp` (from synthesise_grasp on the same mesh; its torque origin and scale are kept)
/// subject to the exclusion zones and finger distance of `options`. Returns the grasp unchanged
/// when it has no contacts or a contact's face is not a face of `mesh`.
Grasp refine_grasp(const TriangleMesh& mesh, const Grasp& grasp, const GraspOptions& options = {}, int max_rounds = 40,
                   RefineReport* report = nullptr);

}  // namespace reuleaux
