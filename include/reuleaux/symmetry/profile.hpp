// A surface's profile under a one-parameter motion (issue #37): the samples carried to the
// half-plane the motion's orbits cross, where a surface the motion keeps collapses onto a curve.
// A rotation's profile is the meridian (z along the axis, r from it); a screw of pitch P's is the
// same with z replaced by z − P φ / 2π, taken modulo P. The profile pools every sample of an orbit
// into one neighbourhood, so it resolves features (a thread's flanks) that local 3-D averages,
// which must hold enough samples of a sparse cloud, smooth away.
#pragma once

#include <reuleaux/geometry/surface.hpp>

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

}  // namespace reuleaux
