// Point clouds: normal estimation (PCL's NormalEstimationOMP), area weights and the k-d tree
// distance for the finite-motion check; the files are read by io/formats.hpp. Only
// src/adapters/pcl_cloud.cpp includes PCL. Preconditions: finite points (the loader drops others).
#pragma once

#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/io/errors.hpp>
#include <reuleaux/geometry/surface.hpp>

#include <string>

namespace reuleaux::io {

/// Points as read, with their normals when the file has them.
struct PointCloudFile {
  Eigen::Matrix3Xd points;
  Eigen::Matrix3Xd normals;  ///< empty when the file has none
};

struct NormalOptions {
  /// Neighbours per PCA fit; 0 chooses from the cloud itself: a first pass with 24 neighbours
  /// measures the spacing and the noise, then k ∝ noise / spacing so that the normals' angular
  /// error is about 0.015 rad, capped so that the neighbourhood's radius stays under 10 % of the part's
  /// RMS radius (larger ones blur small features such as thread flanks).
  int neighbours = 0;
  int threads = 0;  ///< 0: all cores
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

/// Writes a PCD with PCL's writer: "ascii", "binary" or "binary_compressed"; normals when given.
void write_pcd(const std::string& path, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals,
               const std::string& encoding);

/// Distance from queries to the sampled surface (k-d tree): to the tangent plane of the nearest sample,
/// and how far the query lies beyond that sample's share of the surface (radius 2 sqrt(a / π)); NaN,
/// outside the support, for a query beyond that share and more along the tangent plane than off it.
SurfaceDistance sample_distance(const SurfaceSamples& samples);

}  // namespace reuleaux::io
