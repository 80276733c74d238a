// The whole decision for one part: moment matrix → spectrum → classification → finite-motion
// check, and what users are told (grippable, invisible motions, weak motions).
#pragma once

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
/// is demoted: a cylinder whose slide fails but whose rotation holds becomes revolute, anything
/// else becomes none, and `demoted_from` says what was claimed.
Analysis analyze(const MomentMatrix& moments, const SurfaceSamples& samples, const SurfaceDistance& distance, const AnalysisOptions& options = {});

}  // namespace reuleaux
