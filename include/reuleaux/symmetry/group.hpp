// The symmetry group of a surface up to details: the continuous subgroup the decision names, the
// finite group of proper rotations beside it (cyclic C_N, dihedral D_N, tetrahedral T, octahedral O,
// icosahedral I), and the improper elements (mirrors, rotoreflections, the inversion) reported
// apart. Every element is a rigid map found by search, refined by point-to-plane registration of
// the surface onto itself and kept only when its own deviation passes:
//
//   deviation(g) = distances from g·x to the surface, over samples x spread by area (and a mesh's
//                  vertices: the measure of BOP's symmetry annotations, Hodaň et al. 2018),
//                  as RMS, 99th percentile and maximum, each a fraction of the diameter;
//   g holds up to details when its p99 ≤ max_deviation (+ the allowance for position noise).
//
// A surface that is symmetric except for a small region (a can's seam, a connector's latch)
// passes with that region named among what breaks it: the samples that move well beyond the rest.
#pragma once

#include <reuleaux/geometry/surface_distance.hpp>
#include <reuleaux/symmetry/decision.hpp>

#include <string>
#include <vector>

namespace reuleaux {

/// How far a surface moves off itself under a map: distances from the moved measure points to the
/// surface, as fractions of the diameter. Points that land outside a scan's support (NaN
/// distances) are not counted; `judged` is the share that was.
struct Deviation {
  double rms = 0, p99 = 0, max = 0;
  double judged = 1;
};

/// A region of the surface that a symmetry moves farther than the rest: connected measure samples
/// beyond the breaking distance.
struct BreakingRegion {
  double area_fraction = 0;  ///< of the whole surface
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;     ///< of the region about its centre, input units
  double deviation = 0;  ///< largest distance in the region, fraction of the diameter
  int patch = -1;        ///< the patch that holds most of it, when patch labels were given
};

/// What kind of isometry an element is.
enum class ElementKind { rotation, mirror, rotoreflection, inversion };
/// "rotation", "mirror", "rotoreflection", "inversion": the JSON schema's words.
const char* to_string(ElementKind k);

/// One element of the group other than the identity.
struct SymmetryElement {
  ElementKind kind = ElementKind::rotation;
  /// x ↦ R x + t, input coordinates and units (R orthogonal; det R = −1 for improper kinds).
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  /// rotation, rotoreflection: the axis (unit, angle right-handed about it); mirror: the plane's
  /// unit normal; inversion: zero.
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  /// A point the element fixes: on the axis nearest the part's centroid, on the mirror plane, or
  /// the centre of a rotoreflection or inversion.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double angle = 0;  ///< rad, in (0, π] (rotations, rotoreflections)
  int order = 1;     ///< smallest k > 0 with g^k = identity
  Deviation deviation;
  std::vector<BreakingRegion> breaking;
};

/// A generator of the finite group: a rotation axis and its order.
struct GroupGenerator {
  Eigen::Vector3d direction = Eigen::Vector3d::Zero(), point = Eigen::Vector3d::Zero();
  int order = 1;
};

/// The continuous part of the group: a lower pair and how far its motions are from holding.
struct ContinuousSymmetry {
  LowerPair pair = LowerPair::none;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< rotation axis, or translation direction (prismatic)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      ///< on the axis, or the centre (spherical)
  double pitch = 0;                                     ///< helical
  /// Whether the decision found it within its tolerance (false: found here, up to details, on a
  /// part the decision calls none).
  bool exact = false;
  Deviation deviation;  ///< of the worst of the finite motions checked (by p99)
  std::vector<BreakingRegion> breaking;
};

struct SymmetryGroup {
  /// C1 (no symmetry), C2 … CN, D2 … DN, T, O, I; with a continuous rotation "C∞" (a body of
  /// revolution) or "D∞" (one with half-turns across its axis), "SO(3)" for a sphere; other
  /// continuous pairs by their class ("helical", "prismatic", "planar", "cylindrical"), with "+C2"
  /// when a half-turn across the motion holds too.
  std::string name = "C1";
  int order = 1;  ///< of the finite group of proper rotations (identity included)
  ContinuousSymmetry continuous;
  /// The decision's pair when its finite motions fail the bound (pair none otherwise), with the
  /// deviation they reached: a symmetry of the slippage only, which holds for small motions (the
  /// moment matrix's first order) but moves the surface off itself at a finite step.
  ContinuousSymmetry rejected;
  std::vector<GroupGenerator> generators;
  std::vector<SymmetryElement> elements;             ///< proper rotations, identity excluded
  std::vector<SymmetryElement> improper;             ///< mirrors, rotoreflections, the inversion
  double diameter = 0;                               ///< largest distance between two measure points, input units
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< the point every proper element fixes
  double bound = 0;                                  ///< the p99 bound each element passed, fraction of the diameter (noise allowance included)
  std::size_t candidates = 0;                        ///< maps screened by the search
};

struct GroupOptions {
  /// An element holds "up to details" when the 99th percentile of its deviation is at most this
  /// fraction of the diameter. 5 %: the finest threshold of BOP's MSSD pose error (0.05 … 0.5 of
  /// the diameter), so that poses a reported symmetry relates are the same pose by BOP's strictest
  /// measure; BOP's own LM-O labels measure 3.2 % and 3.9 %, and no LM-O object without a label
  /// comes within 7.4 % under any rotation (analysis/results/groups.md). Machining-grade questions
  /// (is this bore round?) want 0.2–0.5 %.
  double max_deviation = 0.05;
  /// Orders tried on axes that may carry high-order rotations (the axis of a near-degenerate
  /// inertia, the decision's weakest motions, the hint axes).
  int max_order = 128;
  std::size_t search_points = 800;    ///< area-spread samples moved while screening and refining
  std::size_t measure_points = 4000;  ///< samples (and as many vertices) measured for generators and continuous motions
  std::size_t element_points = 1000;  ///< measured for each other element
  bool improper = true;               ///< look for mirrors, rotoreflections and the inversion too
  /// Position noise of the samples (input units); the larger of this and the samples' own
  /// estimate widens the bound by 4σ / diameter (the p99 distance between two noisy copies of a
  /// surface is 3.6 σ).
  double position_noise = 0;
};

/// Lines the search should try as rotation axes beside its own (patches' axes and normals).
struct GroupHints {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> axes;  ///< (point, direction)
  /// Patch id of every sample (empty: breaking regions are clusters only).
  std::vector<int> sample_patch;
};

/// The symmetry group of the surface sampled by `samples` (area-weighted, with normals; a mesh's
/// quadrature samples or a cloud), whose decision is `analysis`. `vertices` (a mesh's, or empty)
/// join the measure. `distance` measures deviations; `nearest` drives the refinement.
/// Preconditions: samples with finite points, unit normals and positive areas (as the pipeline
/// prepares them), distance and nearest to the same surface.
SymmetryGroup find_symmetry_group(const SurfaceSamples& samples, const Eigen::Matrix3Xd& vertices, const Analysis& analysis,
                                  const SurfaceDistance& distance, const SurfaceNearest& nearest, const GroupOptions& options = {},
                                  const GroupHints& hints = {});

/// The deviation of one map (4×4, input coordinates) over `points`: distances from the moved
/// points to the surface, over `diameter`; `distances`, when given, receives each one (input units).
Deviation measure_deviation(const Eigen::Matrix4d& map, const Eigen::Matrix3Xd& points, const SurfaceDistance& distance, double diameter,
                            Eigen::VectorXd* distances = nullptr);

/// The largest distance between two of the points: exact for the pair found (it is a pair of the
/// points), which is the farthest pair whenever it is extreme along one of 400 directions
/// (always in practice; at worst 0.3 % short).
double point_set_diameter(const Eigen::Matrix3Xd& points);

/// The element x ↦ R x + t described: its kind, axis or normal, fixed point, angle and order
/// (order 0 when the angle is not a rational fraction of a turn with denominator ≤ max_order).
SymmetryElement describe_isometry(const Eigen::Matrix4d& map, const Eigen::Vector3d& near, int max_order = 128);

}  // namespace reuleaux
