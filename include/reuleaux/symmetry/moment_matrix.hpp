// Stage 3 of the pipeline: the moment matrix of the surface's normal-line wrenches,
//   C = (1/A) ∫_S w wᵀ dA,  w = (y × n, n),  y = (p − c) / L,
// and the metric D = (1/A) ∫_S J(y)ᵀ J(y) dA, J(y) = [−[y]×, I], so that for a twist s,
//   sᵀ C s / sᵀ D s = ∫ (n·v)² / ∫ |v|² = λ(s) ∈ [0, 1]     (Andrews & Séquin 2013; docs/maths.md §2).
// c is the area-weighted centroid and L the RMS radius about it, which makes λ independent of the
// frame and of the scale of the input.
#pragma once

#include <reuleaux/lie/se3.hpp>
#include <reuleaux/geometry/surface.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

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
  Matrix6<double> C = Matrix6<double>::Zero();       ///< ∫ w wᵀ / A
  Matrix6<double> D = Matrix6<double>::Zero();       ///< ∫ Jᵀ J / A
  Eigen::Vector3d first = Eigen::Vector3d::Zero();   ///< ∫ y / A (0: the frame is centred)
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  ///< ∫ y yᵀ / A (trace 1)
  double normal_variance = 0;                        ///< area-weighted mean normal variance σ̄², rad² (0 when unknown)
  /// ∫ σ² Jᵀ J / A, σ² each sample's normal variance: what the normals' noise adds to C
  /// (docs/maths.md §3). It is σ̄² D when every sample has the same variance; it differs where the
  /// noise is uneven (the rim of a scan, the tip of a wedge), and a motion that moves the noisy
  /// samples most is then corrected by their noise, not by the mean. Zero when unknown.
  Matrix6<double> noise = Matrix6<double>::Zero();
  double position_variance = 0;  ///< variance of the points' position noise, normalised units² (0 when unknown)
  std::size_t samples = 0;       ///< samples that contributed (for meshes, quadrature points)

  /// λ(s) = sᵀCs / sᵀDs of a twist in normalised coordinates.
  double rayleigh(const Vector6<double>& s) const { return s.dot(C * s) / s.dot(D * s); }
  /// sqrt(λ) of a twist in input coordinates as measured, before any noise is subtracted.
  double rms_angle(const Twist<double>& s) const { return std::sqrt(std::max(0.0, rayleigh(frame.to_normalised(s).coeffs))); }
};

/// The raw, additive sums behind a moment matrix, about a fixed `origin` (input coordinates):
/// Σ a w wᵀ with w = ((p − origin) × n, n), Σ a y yᵀ and Σ a y with y = p − origin, Σ a, and
/// the same three moments weighted by the normals' variances σ².
/// Sums of disjoint pieces of a surface add, so a region's moment matrix is the sum of its parts'
/// (the segmentation grows and merges regions this way, without revisiting samples).
struct MomentSums {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Matrix6<double> C = Matrix6<double>::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  double area = 0;
  double variance = 0;                                        ///< Σ a σ², rad²
  Eigen::Vector3d variance_first = Eigen::Vector3d::Zero();   ///< Σ a σ² y
  Eigen::Matrix3d variance_second = Eigen::Matrix3d::Zero();  ///< Σ a σ² y yᵀ
  std::size_t samples = 0;

  /// The same sums about another origin: moments about o' are m + (o − o') × n.
  MomentSums about(const Eigen::Vector3d& new_origin) const;
  /// Adds sums of another piece of surface (shifted to this origin first when it differs).
  MomentSums& operator+=(const MomentSums& other);
};

/// Accumulates MomentSums sample by sample, in lanes the compiler vectorises. The origin should
/// be a point near the surface, so that the sums stay well conditioned however far the part lies
/// from the input's origin.
class MomentAccumulator {
 public:
  explicit MomentAccumulator(const Eigen::Vector3d& origin) : origin_(origin) {}
  /// Precondition: finite p and n, a > 0 (moment_matrix(samples) filters; callers with their own
  /// samples must too).
  void add(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double a, double normal_variance = 0) {
    const Eigen::Vector3d y = p - origin_;
    if (normal_variance > 0) add_variance(y, a * normal_variance);
    add_about_origin(y, n, a);
  }
  /// Adds samples [begin, end) of `s` whose point, normal and area are finite with a > 0 (the rest
  /// are skipped, as moment_matrix(samples) does), their normal variance when `s` has one. Whole
  /// blocks go straight from the column-major arrays into the sums, without the per-sample buffer.
  void add(const SurfaceSamples& s, Eigen::Index begin, Eigen::Index end);
  /// The same from raw arrays: `count` samples, column-major (3 doubles per point and per normal),
  /// `variance` null or one per sample.
  void add_columns(const double* p, const double* n, const double* a, const double* variance, Eigen::Index count);
  /// The sums so far (the accumulator can go on adding).
  MomentSums sums() const;

  static constexpr int kLanes = 8;              // the kernels' lanes (moment_matrix.cpp)
  static constexpr int kSums = 21 + 6 + 3 + 1;  // C's upper triangle, Σ y yᵀ, Σ y, Σ a
  static constexpr Eigen::Index kBlock = 256;   // samples per block of the block kernel

  /// The point the sums are taken about.
  const Eigen::Vector3d& origin() const { return origin_; }
  /// kBlock samples staged as rows about origin(): y = p − origin (three rows of kBlock doubles,
  /// one after another), n likewise, a (kBlock). Unusable samples are skipped.
  void add_rows(const double* y, const double* n, const double* a);
  /// The first `count` (< kBlock) of such staged samples, one by one.
  void add_row_samples(const double* y, const double* n, const double* a, Eigen::Index count);

 private:
  /// One sample at y = p − origin.
  void add_about_origin(const Eigen::Vector3d& y, const Eigen::Vector3d& n, double a) {
    const int j = filled_;
    buf_[0][j] = y.x(), buf_[1][j] = y.y(), buf_[2][j] = y.z();
    buf_[3][j] = n.x(), buf_[4][j] = n.y(), buf_[5][j] = n.z();
    buf_[6][j] = a;
    ++count_;
    if (++filled_ == kLanes) flush();
  }
  void flush();
  void add_variance(const Eigen::Vector3d& y, double weight) {
    variance_ += weight, variance_first_ += weight * y, variance_second_ += weight * y * y.transpose();
  }
  Eigen::Vector3d origin_;
  double variance_ = 0;
  Eigen::Vector3d variance_first_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d variance_second_ = Eigen::Matrix3d::Zero();
  std::size_t count_ = 0;
  alignas(64) double buf_[7][kLanes] = {};  // y, n, a per lane
  alignas(64) double acc_[kSums][kLanes] = {};
  int filled_ = 0;
};

/// The normalised moment matrix of raw sums: shifted to their centroid and scaled by their RMS
/// radius. `position_noise` (input units) sets position_variance.
MomentMatrix moment_matrix(const MomentSums& sums, double position_noise = 0);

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
/// `face_of_sample`, when given, receives the face each sample belongs to.
SurfaceSamples quadrature_samples(const TriangleMesh& mesh, std::vector<Eigen::Index>* face_of_sample = nullptr);

}  // namespace reuleaux
