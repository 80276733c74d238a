// The two shapes of input the symmetry engine accepts: weighted surface samples and triangle
// meshes. Plain Eigen storage, columns are elements.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <vector>

namespace reuleaux {

/// Whether a sample (point p, normal n, both 3 doubles; area a) can enter the analysis: finite
/// point and normal, finite area > 0.
inline bool usable_sample(const double* p, const double* n, double a) {
  return a > 0 && std::isfinite(a) && Eigen::Map<const Eigen::Vector3d>(p).allFinite() && Eigen::Map<const Eigen::Vector3d>(n).allFinite();
}

/// Oriented surface samples: point pᵢ, unit normal nᵢ, area weight aᵢ (the share of surface
/// area the sample stands for). Normal orientation is irrelevant to the analysis.
/// `normal_variance` (optional, empty or one per sample) is the variance, in rad², of each normal's
/// angular error per tangent direction, when the normal was estimated from noisy data; the engine
/// subtracts its area-weighted mean from the spectrum (docs/maths.md §3).
struct SurfaceSamples {
  Eigen::Matrix3Xd points;
  Eigen::Matrix3Xd normals;
  Eigen::VectorXd areas;
  Eigen::VectorXd normal_variance;
  /// RMS distance of the points from the surface they sample (input units), when estimated.
  double position_noise = 0;
  /// The normals' error variance as measured on a depth camera's cloud over what the
  /// independent-noise model predicts (NormalOptions::viewpoint); 1 when not measured. The
  /// normal_variance and position_noise above already include it.
  double structured_noise = 1;

  std::size_t size() const { return std::size_t(points.cols()); }
  /// Whether sample i can enter the analysis: finite point and normal, finite area > 0.
  bool usable(Eigen::Index i) const { return usable_sample(points.col(i).data(), normals.col(i).data(), areas(i)); }
  /// The samples at `indices`, in that order, every per-sample field kept.
  SurfaceSamples select(const std::vector<Eigen::Index>& indices) const {
    SurfaceSamples out;
    const auto n = Eigen::Index(indices.size());
    out.points.resize(3, n), out.normals.resize(3, n), out.areas.resize(n);
    const bool variance = normal_variance.size() == points.cols();
    if (variance) out.normal_variance.resize(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Index i = indices[std::size_t(k)];
      out.points.col(k) = points.col(i), out.normals.col(k) = normals.col(i), out.areas(k) = areas(i);
      if (variance) out.normal_variance(k) = normal_variance(i);
    }
    out.position_noise = position_noise, out.structured_noise = structured_noise;
    return out;
  }
  /// At most n samples, spread as the area is: systematic sampling on the cumulative area (every
  /// (A / n)-th unit of area, from the middle of the first), so that a subset weighs the surface as
  /// the whole does; each kept sample then stands for A / m of the area (m kept). Deterministic. All of
  /// them, unchanged, when there are no more than n.
  SurfaceSamples thinned(std::size_t n) const {
    if (size() <= n || n == 0) return *this;
    const std::vector<Eigen::Index> keep = thinned_indices(n);
    SurfaceSamples out = select(keep);
    out.areas.setConstant(areas.sum() / double(keep.size()));
    return out;
  }
  /// The indices thinned(n) keeps, in order (every index when there are no more than n).
  std::vector<Eigen::Index> thinned_indices(std::size_t n) const {
    std::vector<Eigen::Index> keep;
    if (size() <= n || n == 0) {
      for (Eigen::Index i = 0; i < points.cols(); ++i) keep.push_back(i);
      return keep;
    }
    const double step = areas.sum() / double(n);
    keep.reserve(n);
    double acc = 0, next = step / 2;
    for (Eigen::Index i = 0; i < points.cols() && keep.size() < n; ++i) {
      acc += areas(i);
      if (acc > next) {
        keep.push_back(i);
        while (acc > next) next += step;  // a sample larger than a step is kept once
      }
    }
    return keep;
  }
  /// Keeps the first n samples of every per-sample field (filters compact in place, then cut).
  void truncate(Eigen::Index n) {
    points.conservativeResize(3, n);
    normals.conservativeResize(3, n);
    areas.conservativeResize(n);
    if (normal_variance.size() > 0) normal_variance.conservativeResize(n);
  }
};

/// A triangle mesh. `corner_normals`, when present, has 3 columns per face (corners in face order)
/// and makes the surface smooth: the normal inside a face is the normalised barycentric
/// interpolation of its corner normals (Phong). Empty means flat faces.
struct TriangleMesh {
  Eigen::Matrix3Xd vertices;
  Eigen::Matrix3Xi faces;
  Eigen::Matrix3Xd corner_normals;

  std::size_t num_faces() const { return std::size_t(faces.cols()); }
  bool smooth() const { return corner_normals.cols() == 3 * faces.cols() && faces.cols() > 0; }
};

}  // namespace reuleaux
