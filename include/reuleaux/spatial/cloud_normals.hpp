// Stage 2 for point clouds: normals by PCA over neighbourhoods from the grid of cubes and the k-d
// tree, area weights from the local spacing, and the noise of given normals. Preconditions: finite
// points (the loader drops others).
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <optional>

namespace reuleaux::spatial {

struct NormalOptions {
  /// Neighbours per PCA fit; 0 chooses from the cloud itself: a first pass with 24 neighbours
  /// measures the spacing and the noise, then k ∝ noise / spacing so that the normals' angular
  /// error is about 0.015 rad, capped so that the neighbourhood's radius stays under 10 % of the part's
  /// RMS radius (larger ones blur small features such as thread flanks).
  int neighbours = 0;
  /// Where a depth camera stood (a PCD's VIEWPOINT), for its clouds. Its error is not the
  /// independent position noise the PCA model assumes: depth is quantised along the rays and
  /// distorted smoothly over the image, so neighbours move together, a neighbourhood looks thinner
  /// than the surface's error, and the model underestimates the normals' error (7–13 × in variance
  /// on mOSD's Kinect tables at k = 24–50). With a viewpoint that error is measured on the cloud's
  /// flat regions (curved ones, when it has too few flat: a can's side cut out of its scene)
  /// against quadric fits 4 × as wide (measured_depth_noise in cloud_normals.cpp),
  /// the fits grow while it is over 0.05 rad, and the normals face the camera. Without, the model stands: on
  /// curved or creased parts under independent noise that measurement mistakes the fits' own bias
  /// for noise (up to 7 × on the generated shapes).
  std::optional<Eigen::Vector3d> viewpoint;
};

/// Normals by PCA over k nearest neighbours, each sample's area weight from its local spacing
/// (π r₈² / 8, so uneven scan density does not bias the analysis), and its normal variance
/// 2c(1 − c) / (k (1 − 3c)²) from the fit's surface variation c = λ₀ / (λ₀ + λ₁ + λ₂)
/// (eigenvector perturbation). Samples whose fit is far rougher than the cloud's median (stray points,
/// creases) are down-weighted. Points whose normal cannot be estimated are dropped; the others keep
/// the input's order.
SurfaceSamples estimate_normals(const Eigen::Matrix3Xd& points, const NormalOptions& options = {});

/// Samples from points with given normals (normalised here): area weights from local spacing, and
/// normals that disagree with their neighbours' (wrong or flipped-crease normals) down-weighted.
SurfaceSamples with_given_normals(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals);

/// The k nearest neighbours of every point (itself excluded), one column per point; −1 where the
/// cloud has fewer than k + 1 points.
Eigen::MatrixXi nearest_neighbours(const Eigen::Matrix3Xd& points, int k);

}  // namespace reuleaux::spatial
