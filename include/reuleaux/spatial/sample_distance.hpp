// The distances for the finite-motion check on point clouds: to the sampled surface through the
// k-d tree of the samples, and to the local mean planes of noisy samples.
#pragma once

#include <reuleaux/geometry/surface.hpp>
#include <reuleaux/geometry/surface_distance.hpp>

namespace reuleaux::spatial {

/// Distance from queries to the sampled surface (k-d tree): to the tangent plane of the nearest sample,
/// and how far the query lies beyond that sample's share of the surface (radius 2 sqrt(a / π)); NaN,
/// outside the support, for a query beyond that share and more along the tangent plane than off it.
/// The tree is built at the first query.
SurfaceDistance sample_distance(const SurfaceSamples& samples);
/// For each query, its foot on the nearest sample's tangent plane (the sample itself when the foot
/// lies beyond twice the sample's share of the surface) and the sample's normal; a k-d tree over the
/// samples, built here.
SurfaceNearest sample_nearest(const SurfaceSamples& samples);

/// The surface noisy samples describe, with their noise averaged out: about `anchors` local planes,
/// each through the mean point of the samples near an anchor sample and along their mean normal.
/// "Near" is within a cylinder about the anchor's normal twice the samples' position noise across
/// (at least three sample spacings and the anchors' own spacing), so that a plane averages across
/// their whole scatter. A query is answered by the plane nearest it: its distance to the plane, or
/// to the plane's rim beyond it; NaN, outside the support, for a query beyond the rim and more along
/// the plane than off it, or nearest a plane at the support's edge.
///
/// A query that is itself a sample is measured without it (the plane's sums less its own point and
/// normal, and never by the plane anchored at it): the unmoved samples then measure the noise floor
/// a true symmetry's moved samples show, which the finite-motion check compares against
/// (`analyze`'s `floor`). With the nearest-sample distance that floor is far below the noise: a
/// query inside the samples' noisy layer always has a sample beside it.
///
/// `distance` and `nearest` share the planes, built at the first query of either.
struct AveragedSurface {
  SurfaceDistance distance;
  SurfaceNearest nearest;  ///< the foot on the plane (or its rim) and the plane's normal
  /// What the finite-motion check compares against (analyze's `floor`): the centres of the planes
  /// of every other sample (the noise averaged out of them), and the planes of the others (two
  /// independent halves, so that the unmoved centres measure the floor as moved ones would).
  FloorSurface floor;
};
AveragedSurface averaged_surface(const SurfaceSamples& samples, std::size_t anchors = 3000);

}  // namespace reuleaux::spatial
