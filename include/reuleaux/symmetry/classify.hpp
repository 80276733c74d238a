// Stage 5 of the pipeline: the lower pair the spectrum of the moment matrix names.
//
// The symmetries of a surface form a Lie subalgebra of se(3); for a real surface it is one of
// the six lower pairs of Reuleaux or nothing (docs/maths.md §3):
//   revolute (surface of revolution), prismatic (extrusion), helical (helicoid, thread),
//   cylindrical (circular cylinder), spherical (sphere), planar (plane).
#pragma once

#include <reuleaux/symmetry/spectrum.hpp>

#include <string>
#include <vector>

namespace reuleaux {

enum class LowerPair { none, revolute, prismatic, helical, cylindrical, spherical, planar, insufficient };

/// "none", "revolute", …, as in the JSON schema.
const char* to_string(LowerPair c);
/// The inverse of to_string; `insufficient` for a name that is none of them.
LowerPair lower_pair_named(const std::string& name);
/// Degrees of freedom of the pair's subgroup (0 for none and insufficient).
int degrees_of_freedom(LowerPair c);
/// Whether some subgroup of class `sub` lies in every group of class `group` up to placement: revolute,
/// prismatic and helical in cylindrical; revolute in spherical; revolute and prismatic in planar; a
/// class in itself; none in everything. Finding a subgroup of the truth misses motions; finding
/// anything else claims a motion the part resists (a false symmetry, the worse error).
bool is_subgroup(LowerPair sub, LowerPair group);

/// Options of the decision. All angles in radians.
struct ClassifyOptions {
  /// A motion whose noise-corrected sqrt(λ) is below this is a symmetry. 0.03 rad keeps a rod 80
  /// radii long (its flat ends give sqrt(λ) = 1/9) from sliding.
  double tolerance = 0.03;
  /// Subtract the surface's normal noise floor σ² from λ before deciding (docs/maths.md §3):
  /// λ_true ≈ (λ_obs − σ²) / (1 − σ²).
  bool correct_noise = true;
  /// A model with more parameters (a screw rather than a rotation, a sphere rather than a plane)
  /// replaces a simpler one that also passes only when it lowers the energy significantly:
  /// sqrt(λ_simple − λ_rich) > significance_threshold (see there).
  double pitch_significance = 0.3;
  /// The noise term of that threshold, per rad of normal noise σ (see significance_threshold).
  double noise_significance = 0.1;
  /// Relative uncertainty of the estimated noise variance σ²: the decision allows for it by
  /// widening the tolerance to sqrt(τ² + u σ²). (The estimate is good to about 25 %; at σ = 0.2 rad
  /// a 25 % error alone leaves sqrt(0.25 · 0.04) = 0.1 rad of spurious λ.)
  double noise_uncertainty = 0.3;
  /// How many times the normals' error variance exceeds what independent position noise would
  /// give (SurfaceSamples::structured_noise; 1 for independent noise). A depth camera's errors are
  /// correlated over the image, so a richer model's gain from fitting them scatters √ of this
  /// more: the significance's noise term grows with its square root.
  double noise_correlation = 1;
  /// Extra noise variance (rad²) to assume on top of what the samples carry.
  double extra_normal_variance = 0;
  /// When a sphere passes, also fit a cylinder and take it when its worst motion is significantly
  /// better (sqrt of the gain above pitch_significance × tolerance): a narrow band of a noisy cylinder passes as a
  /// sphere of the cylinder's radius. Off for whole parts (the larger subgroup that passes is the
  /// answer); on for the patches of a segmentation, whose regions are often narrow bands.
  bool cylinder_over_narrow_sphere = false;
  /// Only models of at least this many motions are fitted; fewer passing is `none`. A
  /// segmentation's first pass, which grows planes, spheres and cylinders only, sets 2.
  int min_dof = 1;
};

/// `o` for samples whose normals carry a depth camera's structured error
/// (SurfaceSamples::structured_noise > 1): noise_correlation from it; unchanged for others.
ClassifyOptions for_samples(ClassifyOptions o, const SurfaceSamples& s);

/// A continuous symmetry with its parameters, in the input's own coordinates and units.
struct Symmetry {
  LowerPair pair = LowerPair::none;
  std::string reason;  ///< why `insufficient`, or a remark on the decision

  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();      ///< revolute, helical, cylindrical: nearest the centroid
  Eigen::Vector3d axis_direction = Eigen::Vector3d::Zero();  ///< unit
  double pitch = 0;                                          ///< helical: advance per full turn, signed
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();       ///< prismatic: unit translation direction
  Eigen::Vector3d center = Eigen::Vector3d::Zero();          ///< spherical
  double radius = 0;                                         ///< spherical, cylindrical: RMS distance
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();          ///< planar: unit normal
  Eigen::Vector3d point = Eigen::Vector3d::Zero();           ///< planar: a point of the plane

  /// A basis of the symmetry subalgebra, input coordinates; rotations have |ω| = 1, translations |v| = 1.
  std::vector<Twist<double>> twists;
  /// Noise-corrected sqrt(λ) of each basis twist under the fitted model.
  std::vector<double> twist_rms_angle;
  double residual = 0;  ///< worst corrected sqrt(λ) over the model's subgroup, rad
  double margin = 0;    ///< corrected sqrt(λ) of the first rejected motion minus that of the last accepted, rad
  int dof() const { return degrees_of_freedom(pair); }
};

/// A motion ranked by how weakly the surface resists it.
struct WeakMotion {
  Twist<double> twist;   ///< input coordinates, unit as in Symmetry::twists
  double rms_angle = 0;  ///< observed sqrt(λ), rad
  double corrected = 0;  ///< noise-corrected sqrt(λ), rad
};

/// The outcome of the decision on one surface.
struct Classification {
  Symmetry symmetry;
  Spectrum spectrum;
  Vector6<double> corrected_rms_angle = Vector6<double>::Zero();  ///< ascending, noise-corrected sqrt(λ)
  double noise_rms_angle = 0;                                     ///< the σ that was subtracted, rad
  double tolerance = 0;                                           ///< the tolerance used: sqrt(τ² + u σ²), rad
  std::vector<WeakMotion> weak_motions;                           ///< the six eigen-motions, weakest first
};

/// The whole decision: spectrum, rank with tolerance and margin, the subalgebra's structure, and
/// the model parameters refined by minimising the model's energy under C.
Classification classify(const MomentMatrix& m, const ClassifyOptions& options = {});

/// The noise corrections of the decision (docs/maths.md §3), for callers that test a model
/// without the whole decision: C with the position-noise term σ_p² E[I − n nᵀ] taken from its
/// moment block; the normal noise variance σ² subtracted from every λ; the widened tolerance
/// sqrt(τ² + u σ²); and a λ as its corrected sqrt(max(0, (λ − σ²) / (1 − σ²))).
MomentMatrix position_corrected(const MomentMatrix& m, const ClassifyOptions& options);
double normal_noise_variance(const MomentMatrix& m, const ClassifyOptions& options);
double effective_tolerance(const MomentMatrix& m, const ClassifyOptions& options);
/// How much a richer model must lower the energy to replace a simpler one that also passes:
/// sqrt(λ_simple − λ_rich) above max(pitch_significance × τ, noise_significance × σ), τ the base
/// tolerance and σ the normal noise.
/// The noise floor σ² is subtracted from both models alike, so the uncertainty of its estimate,
/// which widens the tolerance, cancels in the difference; what a free pitch (or centre) gains
/// from noise alone is a sampling fluctuation, ∝ σ / sqrt(effective samples). Calibrated on
/// 20 000-point clouds of the analytic shapes at 1 % and 2 % noise: the gain of a fitted screw or
/// sphere on parts without one stays under 0.08 σ, a thread's screw over its rotation is 0.12 σ at
/// 1 %. (Fewer samples fluctuate more; a threshold grown as 1/sqrt(samples) changed how the
/// segmentation grows its small seed regions, and is not used.)
double significance_threshold(const MomentMatrix& m, const ClassifyOptions& options);
double corrected_rms_angle(double lambda, const MomentMatrix& m, const ClassifyOptions& options);
/// The noise-corrected sqrt(λ) of a twist (input coordinates) under m, position noise taken from
/// C as classify takes it: what Symmetry::twist_rms_angle holds for each basis twist.
double twist_rms_angle(const Twist<double>& s, const MomentMatrix& m, const ClassifyOptions& options);

/// The model's energy under C of a candidate subalgebra basis (normalised coordinates, columns):
/// the generalised eigenvalues of (BᵀCB, BᵀDB), ascending.
Eigen::VectorXd subspace_energy(const MomentMatrix& m, const Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3>& basis);

}  // namespace reuleaux
