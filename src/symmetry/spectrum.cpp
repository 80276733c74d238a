#include <reuleaux/symmetry/spectrum.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>

namespace reuleaux {

std::string degenerate_reason(const MomentMatrix& m) {
  if (m.samples == 0 || !(m.frame.area > 0)) return "the surface has no area (no usable samples or faces)";
  if (!m.C.allFinite() || !m.D.allFinite() || !std::isfinite(m.frame.scale)) return "non-finite coordinates or normals";
  if (m.samples < 6) return "too few samples (" + std::to_string(m.samples) + "; at least 6 are needed)";
  // The rotational block of D is ∫(|y|² I − y yᵀ): its smallest eigenvalue vanishes exactly when
  // all points lie on one line through the centroid (a rotation about it moves nothing).
  const Eigen::Matrix3d Dr = m.D.topLeftCorner<3, 3>();
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Dr, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (!(smallest > 1e-9)) return "all points lie on a line";
  // A nearly constant normal field over a curve is not a surface either; C has a huge null space
  // then, which the classification reports as more than three free motions.
  return "";
}

Spectrum spectrum(const MomentMatrix& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix6<double>> solver(m.C, m.D, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  Spectrum s;
  s.lambda = solver.eigenvalues().cwiseMax(0.0).cwiseMin(1.0);
  s.twists = solver.eigenvectors();  // xᵀ D x = 1
  return s;
}

}  // namespace reuleaux
