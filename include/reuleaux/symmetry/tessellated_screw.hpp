// The screw a swept tessellation of a helical surface carries exactly (issue #37): a thread, a
// spring or a helicoid meshed with n segments per turn is mapped onto itself, vertex onto vertex,
// by the screw of a 1/n turn. Its facets are chords, so the moment matrix's continuous screw fits
// them with a pitch biased by the faceting (a spring at 16 segments per turn: −28 %; at 8 the
// chords resist the screw beyond the tolerance); the discrete step, fitted to the vertex pairs it
// joins, has the surface's own axis and pitch.
#pragma once

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/lie/se3.hpp>

namespace reuleaux {

struct TessellatedScrew {
  bool found = false;
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();      ///< nearest the vertices' centroid
  Eigen::Vector3d axis_direction = Eigen::Vector3d::Zero();  ///< unit
  double pitch = 0;                                          ///< advance per full turn, signed (right-handed positive)
  double step_angle = 0;                                     ///< the discrete step, rad (2π / segments per turn)
  double mapped = 0;    ///< share of the vertices the step maps onto a vertex (the last ring of a finite sweep maps off it)
  double residual = 0;  ///< RMS distance of the mapped vertices from their images, input units
};

/// Looks for that discrete screw near `screw` (input coordinates, |ω| = 1: the decision's screw
/// or weakest motion; its axis matters, its pitch hardly: a coarse spring's weakest motion may
/// have a sixth of the true one). The mesh's edges are oriented by their turn about the screw's
/// axis; among those that advance along it, the edges whose turn and advance per turn agree with
/// the most others (within 2 % and 3 %) are taken as the step's vertex pairs, and the rigid motion
/// joining them is fitted (Kabsch) and refitted on the pairs it maps within `tolerance` × the
/// diagonal. Found when that motion is a screw of at most a sixth of a turn that advances along
/// its axis (by 1e-4 of the diagonal or more: a step that only turns is a discrete rotation) and
/// maps at least `min_mapped` of the vertices onto vertices.
TessellatedScrew tessellated_screw(const TriangleMesh& mesh, const Twist<double>& screw, double tolerance = 1e-6, double min_mapped = 0.85);

}  // namespace reuleaux

namespace reuleaux {

struct Analysis;

/// For a mesh's analysis: a helical claim takes the tessellation's screw's axis and pitch when it
/// has one; a part found without symmetry whose weakest motion is a screw becomes helical when the
/// tessellation carries that screw and the screw's sqrt(λ) is what faceting at its step explains
/// (at most a quarter of the step angle: a spring at 8 segments per turn, 0.078 rad at a step of
/// 0.79; a spiral stair, whose treads resist the screw, far more). `reason` says so. Returns whether
/// it changed the analysis.
bool take_tessellated_screw(const TriangleMesh& mesh, Analysis& analysis);

}  // namespace reuleaux
