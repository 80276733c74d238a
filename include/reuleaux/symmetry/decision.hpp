// The whole decision for one part: moment matrix → spectrum → classification → finite-motion
// check, and what users are told (grippable, invisible motions, weak motions).
#pragma once

#include <reuleaux/symmetry/classify.hpp>

#include <functional>
#include <string>
#include <vector>

namespace reuleaux {

/// Distance from each query point to the surface (input units). Implementations: an AABB tree
/// over a mesh's faces (CGAL adapter), point-to-plane distance to the nearest sample (k-d tree
/// adapter), or an analytic surface in tests. NaN means the query landed outside the sampled support
/// (beside an open scan's edge), where the surface is unknown: the check does not count it.
using SurfaceDistance = std::function<Eigen::VectorXd(const Eigen::Matrix3Xd& queries)>;

/// The result of moving the surface by e^{θS} along one claimed symmetry twist.
struct MotionCheck {
  Twist<double> twist;            ///< input coordinates
  std::vector<double> steps;      ///< θ judged (rad, or input units for translations)
  double distance = 0;            ///< worst over θ of the 90th-percentile distance back to the surface / scale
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
  std::string demoted_from;         ///< the class claimed before a failed check demoted it, if any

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
Analysis analyze(const MomentMatrix& moments, const SurfaceSamples& samples, const SurfaceDistance& distance,
                 const AnalysisOptions& options = {});

/// Plain-language description of a twist in input coordinates, e.g. "rotation about the axis
/// through (1, 2, 3) along (0, 0, 1)". The axis point named is the one nearest `near` (the
/// part's centroid in reports, so that it matches the reported axis), the origin by default.
std::string describe(const Twist<double>& s, int precision = 4, const Eigen::Vector3d& near = Eigen::Vector3d::Zero());

/// "(x, y, z)" with `precision` significant digits (and no "-0"): the one vector format of every
/// message and report.
std::string format_vector(const Eigen::Vector3d& v, int precision = 6);

/// "rotation", "translation" or "screw".
const char* motion_kind(const Twist<double>& s);

}  // namespace reuleaux
