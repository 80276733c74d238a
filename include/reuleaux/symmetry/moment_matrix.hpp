// Stage 3 of the pipeline: the moment matrix of the surface's normal-line wrenches,
//   C = (1/A) ∫_S w wᵀ dA,  w = (y × n, n),  y = (p − c) / L,
// and the metric D = (1/A) ∫_S J(y)ᵀ J(y) dA, J(y) = [−[y]×, I], so that for a twist s,
//   sᵀ C s / sᵀ D s = ∫ (n·v)² / ∫ |v|² = λ(s) ∈ [0, 1]     (Andrews & Séquin 2013; docs/maths.md §2).
// c is the area-weighted centroid and L the RMS radius about it, which makes λ independent of the
// frame and of the scale of the input.
#pragma once

#include <reuleaux/lie/se3.hpp>
#include <reuleaux/geometry/surface.hpp>

namespace reuleaux {

/// The normalising similarity: input point p ↔ normalised y = (p − centroid) / scale.
struct Frame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double scale = 1;  ///< RMS distance of the surface from its centroid, input units
  double area = 0;   ///< total area (sum of sample weights), input units²

  Eigen::Vector3d to_normalised(const Eigen::Vector3d& p) const { return (p - centroid) / scale; }
  Eigen::Vector3d to_input(const Eigen::Vector3d& y) const { return centroid + scale * y; }
  /// A twist (ω, v') of normalised space as a twist of input space: (ω, L v' − ω × c)
  /// (p = c + L y, so ṗ = ω × p + L v' − ω × c).
  Twist<double> to_input(const Twist<double>& s) const {
    return Twist<double>(Eigen::Vector3d(s.omega()), Eigen::Vector3d(scale * s.v() - s.omega().cross(centroid)));
  }
  Twist<double> to_normalised(const Twist<double>& s) const {
    return Twist<double>(Eigen::Vector3d(s.omega()), Eigen::Vector3d((s.v() + s.omega().cross(centroid)) / scale));
  }
};

/// Everything the engine needs to know about a surface, in normalised coordinates, per unit area.
struct MomentMatrix {
  Frame frame;
  Matrix6<double> C = Matrix6<double>::Zero();  ///< ∫ w wᵀ / A
  Matrix6<double> D = Matrix6<double>::Zero();  ///< ∫ Jᵀ J / A
  Eigen::Vector3d first = Eigen::Vector3d::Zero();   ///< ∫ y / A (0: the frame is centred)
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  ///< ∫ y yᵀ / A (trace 1)
  double normal_variance = 0;  ///< area-weighted mean normal variance, rad² (0 when unknown)
  double position_variance = 0;  ///< variance of the points' position noise, normalised units² (0 when unknown)
  std::size_t samples = 0;     ///< samples that contributed (for meshes, quadrature points)

  /// λ(s) = sᵀCs / sᵀDs of a twist in normalised coordinates.
  double rayleigh(const Vector6<double>& s) const { return s.dot(C * s) / s.dot(D * s); }
};

/// C and D of weighted samples: Σ aᵢ wᵢ wᵢᵀ / Σ aᵢ. Samples with a non-finite value or a normal
/// that is not of unit length within 1e-3 make the result `insufficient` upstream; here they are
/// skipped and counted by the caller.
MomentMatrix moment_matrix(const SurfaceSamples& samples);

/// C and D of a triangle mesh, integrated over its faces. Flat faces (no corner normals) are
/// integrated exactly: w is affine on a face, so a degree-2 rule (edge midpoints) is exact.
/// Smooth faces use a degree-4, 6-point Dunavant rule on the normalised Phong normal; positions
/// (and so D) remain exact.
MomentMatrix moment_matrix(const TriangleMesh& mesh);

/// The quadrature samples used by moment_matrix(mesh): the same surface as a SurfaceSamples,
/// for the finite-motion check and for any sample-based processing of a mesh.
SurfaceSamples quadrature_samples(const TriangleMesh& mesh);

}  // namespace reuleaux
