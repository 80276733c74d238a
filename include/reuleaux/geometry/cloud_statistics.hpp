// The statistics of point clouds that turn neighbourhoods into weighted samples: the noise model
// of PCA normals, position noise from the fits, the choice of neighbourhood size, and the
// down-weighting of stray points and inconsistent normals (maths in docs/maths.md §3). Pure Eigen:
// the k-nearest-neighbour searches that feed them live in the PCL adapter (io/point_cloud.hpp).
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <vector>

namespace reuleaux {

/// The median (the upper one for an even count); 0 for none.
double median(std::vector<double> v);
/// The median of the finite entries (0 when there are none).
double median_of_finite(const Eigen::VectorXd& x);

/// Tukey's biweight of r relative to the cut-off: (1 − r²)² below 1, 0 beyond.
double biweight(double r);

/// Variance (rad², per tangent direction) of a PCA normal fitted to k points whose surface
/// variation is c = λ₀ / (λ₀ + λ₁ + λ₂): first-order perturbation of the eigenvector,
/// λ₀ λₜ / (k (λₜ − λ₀)²) with λₜ = (λ₁ + λ₂)/2, i.e. 2c(1 − c) / (k (1 − 3c)²). It reduces to
/// the least-squares slope variance λ₀ / (k λₜ) for thin neighbourhoods, and grows as the
/// neighbourhood turns isotropic (c → 1/3, no surface left), where the slope formula
/// underestimates the error by 2× and more (measured on noisy planes and spheres). c is capped at 0.3.
double pca_normal_variance(double surface_variation, int k);
/// The same for a neighbourhood that is not round, from its covariance's eigenvalues λ₀ ≤ λ₁ ≤ λ₂:
/// the tilt towards each tangent eigen-direction j has variance λ₀ λⱼ / (k (λⱼ − λ₀)²), which is
/// the round formula with c = λ₀ / (λ₀ + 2 λⱼ); the mean of the two. At a scan's edge the
/// neighbourhood is a half disk, whose narrow direction tilts the normal about twice as much as the
/// round formula says (measured on a plane at 2 % noise: 0.23 rad RMS, 0.18 predicted by the round
/// formula, 0.22 by this one).
double pca_normal_variance(const Eigen::Vector3d& eigenvalues, int k);

/// RMS position noise from PCA fits of k neighbours: λ₀ = c (λ₀ + λ₁ + λ₂), the total being about
/// r²/2 = k a / 2π for a disk of k samples of area a each; the median over the points (non-finite
/// c skipped).
double position_noise_from_fits(const Eigen::VectorXd& surface_variation, int k, const Eigen::VectorXd& areas);

/// Area per point π r² / m and spacing r / sqrt(m) from the squared distance r² to the m-th
/// neighbour; duplicate points (r = 0), which would get no weight, get the median area.
void areas_from_spacing(const Eigen::VectorXd& r2, int m, Eigen::VectorXd& areas, Eigen::VectorXd& spacing);

/// Neighbours per PCA fit for a target angular error of the normals: k = sqrt(4π ρ) σ_p / σ_n with
/// ρ = 1 / area per point (the slope error of a fit over a disk of k samples), clamped to
/// [16, 500] and capped so that the disk's radius stays under 20 % of the part's RMS radius.
int neighbours_for_noise(double position_noise, double area_per_point, double rms_radius, double target_rms_angle);
/// The most neighbours a normal's fit may take: a disk of 20 % of the part's RMS radius, within
/// [16, 500].
int largest_neighbourhood(double area_per_point, double rms_radius);

/// Samples from PCA normals (`normal_variance` the fits' predicted variances): the area weights multiplied by biweights of (a) the fit's surface
/// variation against 4× its median (creases, isotropic blobs), (b) the point's offset from its
/// neighbours' mean along the normal against max(6 σ_p, half the median spacing) (stray points off
/// the surface), and (c) its spacing against 8× the median (points in empty space, whose π r²
/// weight would magnify them), and (d) the fit's RMS residual from its plane (`fit_residual`, input
/// units) against 4× its median: a surface's neighbourhood is as thick as the noise (and the
/// curvature across it) however sparse the sampling, while the neighbourhood of a stray point in
/// empty space is made of other stray points, as thick as it is wide; surface variation alone
/// misses those whose few neighbours happen to lie nearly in a plane. Points whose normal or
/// variation is not finite are dropped.
SurfaceSamples weigh_estimated_normals(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals, const Eigen::VectorXd& surface_variation,
                                       const Eigen::VectorXd& normal_variance, const Eigen::VectorXd& fit_residual, int k,
                                       const Eigen::VectorXd& areas, const Eigen::VectorXd& spacing, const Eigen::Matrix3Xd& neighbour_mean);

/// Samples from given normals: `angle` is each normal's median angle to its neighbours' (orientation
/// ignored) and `offset` the median offset of the neighbours from its tangent plane. Normals that
/// disagree with their neighbours beyond 6× the median angle + 0.3 rad are down-weighted; the
/// normal noise is the median angle / 1.665 (the Rayleigh median of the difference of two
/// neighbours' errors), the position noise the median offset / 0.954. Zero or non-finite normals
/// are dropped.
SurfaceSamples weigh_given_normals(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& unit_normals, const std::vector<bool>& valid,
                                   const std::vector<double>& angle, const std::vector<double>& offset, const Eigen::VectorXd& areas);

}  // namespace reuleaux
