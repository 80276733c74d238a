// The whole decision for one part: moment matrix → spectrum → classification → finite-motion
// check, and what users are told (grippable, invisible motions, weak motions).
#pragma once

#include <cmath>

#include <reuleaux/geometry/surface_distance.hpp>
#include <reuleaux/symmetry/classify.hpp>

#include <string>
#include <vector>

namespace reuleaux {

/// The result of moving the surface by e^{θS} along one claimed symmetry twist.
struct MotionCheck {
  Twist<double> twist;        ///< input coordinates
  std::vector<double> steps;  ///< θ judged (rad, or input units for translations)
  double distance = 0;        ///< worst over θ of the 90th-percentile distance back to the surface / scale
  /// Smallest share, over the steps judged, of the moved samples that landed inside the support (1 for
  /// a closed surface). A step where fewer than a quarter do is not judged; with no step judged at any
  /// size (steps empty, inside 0) the motion passes unrefuted.
  double inside = 1;
  /// Noisy clouds (analyze's `floor`), rotations and screws: the least, over the wide steps judged, of the moved
  /// samples' mean squared distance over the unmoved samples' (the noise floor both carry); 0 when
  /// not measured. Near 1 for a true symmetry at any noise.
  double floor_ratio = 0;
  bool passed = true;
};

struct CheckOptions {
  bool enabled = true;
  /// RMS displacements tried, as fractions of the part's RMS radius: small enough that an open
  /// patch mostly slides onto itself, large enough to expose a wrong axis.
  std::vector<double> displacements = {0.02, 0.05, 0.1};
  /// Pass when the 90th percentile of the distances is below this fraction of the RMS radius
  /// (plus four times the position noise of the samples, when known: the 90th percentile of the
  /// distance between two noisy copies of a surface is 2.3 σ).
  double threshold = 0.005;
  std::size_t max_points = 4000;  ///< samples moved (a deterministic, area-weighted subset)
  double position_noise = 0;      ///< input units; the larger of this and the samples' own estimate is used
  /// RMS displacements of the floor comparison (analyze's `floor`), fractions of the RMS radius:
  /// wide enough that a near-symmetry's deviation shows, not commensurate, so that no n-fold
  /// discrete symmetry (a hexagon's 60°) maps both onto itself.
  std::vector<double> floor_displacements = {0.35, 0.8};
  /// How far above 1 the ratio may go. Measured on the heavy-noise evaluation (analysis/results/
  /// heavy_noise.md): true symmetries show 0.6–1.15 at 1–2 % noise and up to 1.25 at 3 % (the
  /// floor's edges and creases differ where the moved centres land); a bumpy blob shows 2–40, a
  /// hexagonal head on a shaft 0.8–1.4. On top of it a deviation under a fifth of `threshold`
  /// (of the RMS radius) never fails: on clean samples the floor is the planes' sagitta alone.
  double floor_margin = 0.25;
  /// A rotation is also judged on its own turned by this angle (rad; 0: not), with the ratio the
  /// larger of this and the least over `floor_displacements`. Half a turn is the widest a coil
  /// can be turned wrongly: without its advance it lands between its own turns, half a pitch off,
  /// where the small steps move it by a fraction of that, within the noise (a spring at 3 %
  /// passed as a surface of revolution). A true rotation maps onto itself at any angle; a 2n-fold
  /// discrete one (a hexagon) does at half a turn, which is why it is judged beside the steps and
  /// not instead of them.
  double floor_turn = M_PI;
  /// A failed rotation whose axis lies farther than this many RMS radii from the centroid is
  /// replaced by the slide it stands for when that slide passes (prismatic rather than nothing).
  double slide_beyond = 3;
  /// A rotation claimed on a noisy cloud (analyze's `floor`) becomes the screw of the weakest
  /// motion's axis whose profile (profile.hpp) is thinner than the rotation's by this share, when
  /// the moment matrix allows that screw (0: never). A true rotation's profile has the noise's
  /// thickness and no screw thins it; a thread turned without its advance fills the band between
  /// root and crest (the heavy-noise evaluation's threads at 10 000 points and σ = 1 % of the
  /// diagonal: 0.59 and 0.64 × the rotation's mean square under the best pitch; no other rotation
  /// judged there, at any noise, under 0.98).
  double profile_margin = 0.25;
  /// A claimed rotation (alone, or a claimed cylinder's) on a noisy cloud is refused when its
  /// points' offsets from its profile depend on their angle about the axis with a standard score
  /// over this (ProfileCoherence::score; 0: never, and no helix either), by over a tenth of the
  /// position noise (RMS): the surface changes as it turns by more than the noise hides. A screw
  /// that shows no such dependence is claimed instead, when the moment matrix allows it: the helix
  /// in the rotation's offsets (profile_helix), about the axis they refit, or the thinnest profile
  /// of the scan above, when thinner than the rotation's by 3 %; a cylinder keeps its slide. Under independent noise a surface the rotation keeps scores about
  /// N(0, 1); the heavy-noise evaluation's surfaces of revolution score at most 6.9 at σ = 2 % of
  /// the diagonal (a cone at 40 000 points; 13–19 for a torus at 3 %), its threads 24–37 at 2 % and
  /// 40 000 points and 7–15 at 10 000, its hex bolts 23–116 at 2 %.
  double profile_coherence = 7;
  /// A claimed rotation (not a cylinder's) is refused too when its offsets follow a helix, the
  /// angle about a screw's axis (ProfileCoherence::helix_z), with a standard score over this (0:
  /// never); that screw is claimed, as above, when it shows no dependence on the angle and the
  /// moment matrix allows it. The score is the best of about a hundred pitches, each about N(0, 1)
  /// on a surface of revolution with few degrees of freedom, so its threshold is higher: an open
  /// tube scored up to 7.9 at σ = 2 % of the diagonal, the heavy-noise evaluation's threads 44–286.
  double profile_helix = 12;
  /// A rotation that passed every check on a noisy cloud is taken for the sphere it may be part
  /// of (ProfileSphere) when its profile's mean square about the best circle centred on the axis
  /// exceeds its strips' by at most this share (0: never) and the best plane across the axis fits
  /// clearly worse (1.5 ×: the curvature shows), and the two turns across the axis pass the checks
  /// too. Only the positions decide: a cap's estimated normals tilt towards its axis near the rim
  /// and resist those turns by a little more than the noise model allows (the heavy-noise
  /// evaluation's caps at σ = 2 %: 1.1 × the tolerance, at 3 %: 1.4 ×). The generated spheres and
  /// caps measure 0.96–1.05 at σ = 1–3 %, a thread (its teeth a tenth of its radius deep) 1.2 at
  /// 3 % and 2.1 at 1 %, every other surface of revolution over 1.9: a profile that departs from
  /// its circle by under about a third of the noise (RMS) is not told from it.
  double profile_sphere = 0.1;
};

struct AnalysisOptions {
  ClassifyOptions classify;
  CheckOptions check;
  /// A whole part whose normals scatter by more than this (rad, per tangent direction, the noise
  /// the decision subtracts) is `insufficient`: the normals no longer describe a surface. 0.35 rad
  /// (20°) is above every part of the evaluation at 2 % noise (the worst, a spring, 0.25) and below
  /// points strewn through a volume (0.43), which otherwise passed for a surface of revolution:
  /// with σ² subtracted, every motion looks nearly free.
  double max_normal_noise = 0.35;
  /// A claimed cylinder whose normals scatter by more than this (rad) is `insufficient`. Its two
  /// motions are the ones a fine thread or grooved shaft blurred by the normals also allows, and at
  /// this scatter neither the moment matrix nor the profile tells them apart: the heavy-noise
  /// evaluation's threads at σ = 3 % and 10 000 points (pitch 4 σ, depth 2.8 σ, normals 0.33 rad;
  /// their flanks' true normal speed under the slide 0.84, the estimated normals' 0.36 against
  /// 0.32 of noise) were cylinders, while its tubes and cylinders at 2 % scatter by at most 0.16 (at 3 %, 0.33 at
  /// 10 000 points and 0.25 at 20 000).
  double max_cylinder_normal_noise = 0.3;
};

/// What users are told about one surface.
struct Analysis {
  MomentMatrix moments;
  Classification classification;
  std::vector<MotionCheck> checks;  ///< one per symmetry twist, when the check ran
  bool checked = false;
  std::string demoted_from;  ///< the class claimed before a failed check demoted it, if any

  const Symmetry& symmetry() const { return classification.symmetry; }
  /// First-order grippability by frictionless fingers: no symmetry. (For a closed surface this
  /// is exact, docs/maths.md §4; for an open patch it is the necessary condition.)
  bool grippable() const {
    const LowerPair p = symmetry().pair;
    return p != LowerPair::insufficient && degrees_of_freedom(p) == 0;
  }
};

/// Runs the decision on a moment matrix (`insufficient` when the normal noise exceeds
/// max_normal_noise), then checks every claimed symmetry by moving `samples`
/// (input coordinates) and measuring the distance back with `distance`. A claim whose check fails
/// is demoted: a cylinder whose slide fails but whose rotation holds becomes revolute; a rotation
/// about an axis far from the part (CheckOptions::slide_beyond) becomes the slide it stands for when
/// that slide passes (its check is appended to `checks`); anything else becomes none, and
/// `demoted_from` says what was claimed.
///
/// `floor`, for noisy samples (a point cloud; spatial::averaged_surface), is a surface that averages
/// the noise out and measures a sample without itself. Each motion is then also judged against
/// the noise floor the unmoved samples show there: moved by `floor_displacements`, with its fitted
/// parameters corrected within its kind, its mean squared distance may exceed the floor's by
/// `floor_margin` at most. A true symmetry's ratio is 1 at any noise; a part only nearly symmetric
/// (a bumpy blob, a hexagon on a shaft) shows its deviation added to the noise, which the fixed
/// threshold, 4 σ wide, cannot see. Meshes have no floor to measure: their samples lie on the surface.
/// With a floor, a claimed rotation is also judged by its profile first (CheckOptions::
/// profile_margin, profile_coherence): it becomes the screw a thread's profile shows, or none,
/// demoted, when its points' offsets from the profile depend on their angle about the axis.
Analysis analyze(const MomentMatrix& moments, const SurfaceSamples& samples, const SurfaceDistance& distance, const AnalysisOptions& options = {},
                 const FloorSurface& floor = {});

}  // namespace reuleaux
