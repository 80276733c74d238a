// A surface's profile under a one-parameter motion (issue #37): the samples carried to the
// half-plane the motion's orbits cross, where a surface the motion keeps collapses onto a curve.
// A rotation's profile is the meridian (z along the axis, r from it); a screw of pitch P's is the
// same with z replaced by z − P φ / 2π, taken modulo P. The profile pools every sample of an orbit
// into one neighbourhood, so it resolves features (a thread's flanks) that local 3-D averages,
// which must hold enough samples of a sparse cloud, smooth away.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <cmath>
#include <limits>

namespace reuleaux {

struct ProfileThickness {
  /// Mean, over the query samples, of the squared robust thickness of the profile across its own
  /// normal there (input units²); a query with too few reference samples about it counts as the
  /// thickness a uniform spread across the strip has (0.74 × `across`). NaN when not measurable.
  double mean_square = 0;
  double measured = 0;  ///< share of the query samples with enough reference samples about them
};

/// The profile's thickness under the screw of unit axis `direction` through `point` with `pitch`
/// (per full turn; 0: the rotation). The samples are thinned (as the area is) to at most 8 000; the
/// even ones are the reference and about `queries` of the odd ones the queries, so that no query
/// measures itself. Around a query, the reference samples within `along` of it along the
/// profile's tangent and `across` along its normal (both input units; the normal is the sample's own, whose components along the
/// axis and from it give the profile's) are the strip, or, where fewer than 16 are, the 16 nearest
/// along the tangent out to `across`; its thickness is 1.4826 × the median absolute deviation of
/// their offsets along the normal, which another branch of the profile crossing the strip moves
/// little. A query needs 16 reference samples within `across` both ways and a normal not within
/// 17° of the orbit's direction.
///
/// A surface the motion keeps has the thickness of its noise under that motion. One it does not
/// keep spreads in the profile: a thread turned without its advance fills the band between its
/// root and crest, a screw's cap spread along its period. A pitch of less than `across` folds the
/// profile onto itself within one strip and is not measurable: NaN.
ProfileThickness profile_thickness(const SurfaceSamples& samples, const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double pitch,
                                   double across, double along, std::size_t queries = 1000);

/// Samples profile_coherence carries (thinned as the area is): the odd ones are the queries, and
/// every few even ones, up to kCoherenceReference, the reference (its strips then hold a few hundred
/// samples, which place the surface well within the noise; the cost goes as their product).
constexpr std::size_t kCoherenceSamples = 40000, kCoherenceReference = 5000;

/// Whether a rotation's profile is a circle centred on its axis: the surface a sphere about a
/// centre on the axis (issue #37, "a more specific class weighed against the larger one"). A
/// spherical cap's estimated normals tilt towards its axis near the rim, so that its moment matrix
/// resists the turns across the axis by a little more than the noise model allows and a noisy cap
/// comes out revolute; its positions say more.
struct ProfileSphere {
  double centre = std::numeric_limits<double>::quiet_NaN();  ///< along the axis from its point (input units)
  double radius = std::numeric_limits<double>::quiet_NaN();
  /// Capped mean squares (at 3 robust deviations of the last), over profile_coherence's queries,
  /// of their offsets from the circle (geometric least squares, trimmed once at 2.5 robust
  /// deviations), from the plane across the axis that fits best, and from their own strip's line
  /// (the offsets profile_coherence regresses: the profile's noise, whatever its shape). A
  /// sphere's circle is as thin as its strips; any other profile of revolution is thicker about
  /// its best circle, by its deviation from it.
  double circle = std::numeric_limits<double>::quiet_NaN(), plane = circle, local = circle;
  std::size_t queries = 0;
};

/// Whether the samples' offsets from the motion's profile depend on their angle about its axis.
struct ProfileCoherence {
  /// The F statistic of the angle's harmonics against the rest, and its standard score: (F − 1)
  /// sqrt(dof / 2), about N(0, 1) for a surface the motion keeps under independent noise. NaN when
  /// not measurable.
  double f = std::numeric_limits<double>::quiet_NaN(), z = std::numeric_limits<double>::quiet_NaN();
  double share = 0;  ///< of the offsets' variance (within the profile's cells) that the angle explains
  double rms = 0;    ///< of the offsets the angle explains, per sample (input units)
  /// The same regression with one coefficient pair per harmonic shared along a column of cells
  /// (one distance from the axis) or a row (one place along it), the larger score: a detail that
  /// does not turn with the profile (a hexagon's sides, a shaft's flat) keeps its phase along it,
  /// and its power is not shared with a pair per cell.
  double shared_z = std::numeric_limits<double>::quiet_NaN();
  /// The strongest single harmonic k of the shared regressions and its own score (its extra sum
  /// of squares given the others'): a hexagon's sixth, which the pooled scores share with ten idle
  /// degrees of freedom per cell or line.
  int harmonic = 0;
  double harmonic_z = std::numeric_limits<double>::quiet_NaN();

  /// Of a rotation's (pitch 0) offsets, the screw whose angle about the axis ψ = φ − 2π s / P
  /// explains them best along each column of cells, and its score: a thread of pitch P turned
  /// without its advance is offset by A cos(ψ + θ) at every place along it, a phase that a
  /// coefficient pair per cell cannot follow. NaN when not measured.
  double helix_pitch = std::numeric_limits<double>::quiet_NaN(), helix_z = std::numeric_limits<double>::quiet_NaN();

  /// The axis's own error the offsets show (its shift a, b and tilt c, e across it, fitted before
  /// the harmonics), and the axis moved by it: nearer the truth than an axis from noisy normals.
  Eigen::Vector4d axis_error = Eigen::Vector4d::Zero();
  Eigen::Vector3d axis_direction = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()),
                  axis_point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

  /// Under the rotation (pitch 0), the profile against the best circle about a centre on the axis.
  ProfileSphere sphere;

  /// The largest of the three scores, what the decision compares with its threshold. Each is about
  /// N(0, 1) under the null, so their largest exceeds 7 with a probability under 10⁻¹¹; the
  /// generated surfaces of revolution score up to 6.5 at σ ≤ 2 % (a cone's, 40 000 points).
  double score() const {
    double best = z;
    for (const double x : {shared_z, harmonic_z})
      if (x > best || std::isnan(best)) best = x;
    return best;
  }
};

/// A surface the motion keeps lies on its profile whatever the angle; one it does not changes as it
/// turns: a thread turned without its advance is at its crest on one side where it is at its root
/// half a turn on, a hexagon is inside its circle at its faces and on it at its corners. The
/// thickness (profile_thickness) sees this only as variance, a few percent of the noise's for a
/// thread at σ = 2 % of the size; a regression on the angle sees it coherently, with the power of
/// every sample. Each query (half of up to kCoherenceSamples, thinned) is placed on the surface its
/// strip (profile_thickness) says it lies on, in cells 2 × `along` wide; within each cell of 3 ×
/// (1 + 2 `harmonics`) queries or more, its offset from there is regressed on cos kφ and sin kφ,
/// k = 1 … `harmonics` (a hexagon's is the sixth); the cells' explained and residual sums of
/// squares are pooled into one F test. The axis's own small error (a shift and tilt across it, which
/// turn every offset with φ) is fitted first over all cells; queries within 2 × `across` of the axis,
/// where φ is ill defined, are left out. Under the rotation (pitch 0) the offsets are also scanned
/// for a helix (helix_pitch), and the axis's error refitted beside it (axis_direction). Independent
/// noise is assumed: a depth camera's, correlated over its pixels, is not. (docs/maths.md §3, "A
/// rotation refused by the angle", "A screw's pitch must be earned".)
ProfileCoherence profile_coherence(const SurfaceSamples& samples, const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double pitch,
                                   double across, double along, int harmonics = 6);

}  // namespace reuleaux
