// The distance for the finite-motion check on point clouds: to the sampled surface through the
// k-d tree of the samples.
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

}  // namespace reuleaux::spatial
