// Stage 4 of the pipeline: the spectrum of the moment matrix, C x = λ D x, which ranks every rigid
// motion by how strongly the surface resists it.
#pragma once

#include <reuleaux/symmetry/moment_matrix.hpp>

#include <string>

namespace reuleaux {

/// The generalised eigen-decomposition C x = λ D x: how strongly each motion is resisted.
struct Spectrum {
  Vector6<double> lambda = Vector6<double>::Zero();      ///< ascending, in [0, 1]
  Matrix6<double> twists = Matrix6<double>::Identity();  ///< columns, D-orthonormal, normalised frame
  /// sqrt(λ): the RMS sine of the angle between each motion's velocity and the tangent planes.
  Vector6<double> rms_angle() const { return lambda.cwiseMax(0).cwiseSqrt(); }
};

/// Solves C x = λ D x. Precondition: D positive definite (see `degenerate_reason`).
Spectrum spectrum(const MomentMatrix& m);

/// Why a moment matrix cannot decide anything (empty string when it can): no area, non-finite
/// sums, all points on a line (D singular), too few samples.
std::string degenerate_reason(const MomentMatrix& m);

}  // namespace reuleaux
