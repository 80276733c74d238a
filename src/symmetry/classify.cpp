// From the spectrum of C to a lower pair with its parameters (docs/maths.md §3).
//
// 1. Count the motions whose noise-corrected sqrt(λ) is under the tolerance: k.
// 2. Name the k-dimensional near-null subspace by its structure: for k = 3 a sphere (its ω-block has
//    rank 3) or a plane (rank 1), for k = 2 a cylinder (it holds a translation along the
//    rotation's axis), for k = 1 a translation, a rotation or a screw.
// 3. Under noise that subspace is only nearly a subalgebra, so each candidate model is refitted:
//    its few parameters minimise the model's energy under C, tr((BᵀDB)⁻¹ BᵀCB).
// 4. Keep the simplest model whose refitted worst motion still passes the tolerance; when none of
//    the k-dimensional models passes, retry with k − 1.
#include <reuleaux/symmetry/classify.hpp>

#include "nelder_mead.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <cmath>
#include <optional>

namespace reuleaux {

const char* to_string(LowerPair c) {
  switch (c) {
    case LowerPair::none: return "none";
    case LowerPair::revolute: return "revolute";
    case LowerPair::prismatic: return "prismatic";
    case LowerPair::helical: return "helical";
    case LowerPair::cylindrical: return "cylindrical";
    case LowerPair::spherical: return "spherical";
    case LowerPair::planar: return "planar";
    case LowerPair::insufficient: return "insufficient";
  }
  return "?";
}

LowerPair lower_pair_named(const std::string& name) {
  for (LowerPair p : {LowerPair::none, LowerPair::revolute, LowerPair::prismatic, LowerPair::helical, LowerPair::cylindrical, LowerPair::spherical,
                      LowerPair::planar, LowerPair::insufficient})
    if (name == to_string(p)) return p;
  return LowerPair::insufficient;
}

int degrees_of_freedom(LowerPair c) {
  switch (c) {
    case LowerPair::revolute:
    case LowerPair::prismatic:
    case LowerPair::helical: return 1;
    case LowerPair::cylindrical: return 2;
    case LowerPair::spherical:
    case LowerPair::planar: return 3;
    default: return 0;
  }
}

bool is_subgroup(LowerPair sub, LowerPair group) {
  if (sub == group || sub == LowerPair::none) return true;
  switch (group) {
    case LowerPair::cylindrical: return sub == LowerPair::revolute || sub == LowerPair::prismatic || sub == LowerPair::helical;
    case LowerPair::spherical: return sub == LowerPair::revolute;
    case LowerPair::planar: return sub == LowerPair::revolute || sub == LowerPair::prismatic;
    default: return false;
  }
}

namespace {

using Vec3 = Eigen::Vector3d;
using Vec6 = Vector6<double>;
// At most three columns: fixed-capacity storage keeps the refinement free of heap allocation.
using Basis = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3>;
// A model's parameters: at most five (a helix's direction, axis point and pitch).
using Params = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 5, 1>;

/// A unit direction near d0, parametrised by its offset in the plane orthogonal to d0 (regular
/// around the start, unlike spherical angles).
struct DirectionChart {
  Vec3 d0, e1, e2;
  explicit DirectionChart(const Vec3& d) : d0(d.normalized()) { std::tie(e1, e2) = perpendicular_basis(d0); }
  Vec3 at(double a, double b) const { return (d0 + a * e1 + b * e2).normalized(); }
};

Vec6 twist(const Vec3& w, const Vec3& v) {
  Vec6 s;
  s << w, v;
  return s;
}

/// A lower-pair model: its pair, a chart for its parameters, and the basis they give.
struct Model {
  LowerPair pair;
  DirectionChart chart;
  Vec3 u0;        // a point of the axis, or the centre (normalised frame)
  double h0 = 0;  // pitch / 2π, normalised units
  Params start;

  Model(LowerPair p, const Vec3& dir, const Vec3& point, double h = 0) : pair(p), chart(dir), u0(point), h0(h) {
    const int n = p == LowerPair::prismatic || p == LowerPair::planar ? 2 : p == LowerPair::spherical ? 3 : p == LowerPair::helical ? 5 : 4;
    start = Params::Zero(n);
  }

  Vec3 direction(const Params& x) const { return chart.at(x(0), x(1)); }
  Vec3 point(const Params& x) const {
    if (pair == LowerPair::spherical) return u0 + x.head<3>();
    return u0 + x(2) * chart.e1 + x(3) * chart.e2;
  }
  double h(const Params& x) const { return pair == LowerPair::helical ? h0 + x(4) : 0.0; }

  Basis basis(const Params& x) const {
    switch (pair) {
      case LowerPair::prismatic: return twist(Vec3::Zero(), direction(x));
      case LowerPair::revolute:
      case LowerPair::helical: {
        const Vec3 d = direction(x), u = point(x);
        return twist(d, u.cross(d) + h(x) * d);
      }
      case LowerPair::cylindrical: {
        const Vec3 d = direction(x), u = point(x);
        Basis b(6, 2);
        b << twist(d, u.cross(d)), twist(Vec3::Zero(), d);
        return b;
      }
      case LowerPair::spherical: {
        const Vec3 c = point(x);
        Basis b(6, 3);
        for (int i = 0; i < 3; ++i) b.col(i) = twist(Vec3::Unit(i), c.cross(Vec3::Unit(i)));
        return b;
      }
      case LowerPair::planar: {
        const Vec3 n = direction(x);
        const auto [t1, t2] = perpendicular_basis(n);
        Basis b(6, 3);
        b << twist(n, Vec3::Zero()), twist(Vec3::Zero(), t1), twist(Vec3::Zero(), t2);
        return b;
      }
      default: return Basis(6, 0);
    }
  }
};

struct Fit {
  LowerPair pair = LowerPair::none;
  Params x;
  Eigen::VectorXd energy;  // ascending generalised eigenvalues of the model's pencil
  Basis basis;
};

/// tr(G⁻¹H), G = BᵀDB and H = BᵀCB: the sum of the generalised Rayleigh quotients of C over D
/// on span(B), which `refine` minimises. Fixed sizes per column count: this is evaluated a few
/// hundred times per fit.
template <int K>
double pencil_trace(const MomentMatrix& m, const Basis& B) {
  const Eigen::Matrix<double, 6, K> b = B;
  const Eigen::Matrix<double, K, K> G = b.transpose() * m.D * b, H = b.transpose() * m.C * b;
  return G.ldlt().solve(H).trace();
}

Fit refine(const MomentMatrix& m, const Model& model) {
  auto objective = [&](const Params& x) {
    const Basis B = model.basis(x);
    switch (B.cols()) {
      case 1: return B.col(0).dot(m.C * B.col(0)) / B.col(0).dot(m.D * B.col(0));
      case 2: return pencil_trace<2>(m, B);
      default: return pencil_trace<3>(m, B);
    }
  };
  Fit f;
  f.pair = model.pair;
  f.x = detail::nelder_mead(objective, model.start, 0.02, 4000, 1e-13);
  f.basis = model.basis(f.x);
  f.energy = subspace_energy(m, f.basis);
  return f;
}

/// Pure translations inside span(X): the right singular vectors of its ω-block with small
/// singular values. Returns the ω-block singular values (descending) and V.
std::pair<Eigen::VectorXd, Eigen::MatrixXd> omega_structure(const Basis& X) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X.topRows<3>(), Eigen::ComputeFullV | Eigen::ComputeFullU);
  return {svd.singularValues(), svd.matrixV()};
}

Vec3 nearest_axis_point(const Vec3& w, const Vec3& v) { return w.cross(v) / w.squaredNorm(); }

/// The centre c of a 3-dimensional space of rotations, v = c × ω for each, in least squares.
Vec3 sphere_center(const Basis& X) {
  Eigen::Matrix<double, 9, 3> A;
  Eigen::Matrix<double, 9, 1> b;
  for (int i = 0; i < 3; ++i) {
    A.block<3, 3>(3 * i, 0) = -hat(Vec3(X.col(i).head<3>()));
    b.segment<3>(3 * i) = X.col(i).tail<3>();
  }
  return A.colPivHouseholderQr().solve(b);
}

std::vector<Model> candidates(int k, const Basis& X) {
  std::vector<Model> out;
  const auto [sv, V] = omega_structure(X);
  if (k == 1) {
    const Vec3 w = X.col(0).head<3>(), v = X.col(0).tail<3>();
    out.emplace_back(LowerPair::prismatic, v.norm() > 0 ? v : Vec3::UnitZ(), Vec3::Zero());
    if (w.norm() > 1e-9) {
      const Vec3 u = nearest_axis_point(w, v);
      out.emplace_back(LowerPair::revolute, w, u);
      out.emplace_back(LowerPair::helical, w, u, w.dot(v) / w.squaredNorm());
    }
  } else if (k == 2) {
    // The translation is the combination with the smallest rotation; the rotation the other one.
    const Vec6 trans = X * V.col(1), rot = X * V.col(0);
    const Vec3 d = trans.tail<3>().norm() > 0 ? Vec3(trans.tail<3>()) : Vec3(rot.head<3>());
    const Vec3 w = rot.head<3>();
    const Vec3 u = w.norm() > 1e-12 ? nearest_axis_point(w, rot.tail<3>()) : Vec3::Zero();
    out.emplace_back(LowerPair::cylindrical, d, u);
  } else if (k == 3) {
    // Plane: the rotation in the subspace points along the normal.
    const Vec6 rot = X * V.col(0);
    out.emplace_back(LowerPair::planar, Vec3(rot.head<3>()), Vec3::Zero());
    // Sphere: rotations about a centre c, v = c × ω, solved in least squares over the basis.
    out.emplace_back(LowerPair::spherical, Vec3::UnitZ(), sphere_center(X));
  }
  return out;
}

double corrected(double lambda, double sigma2) { return std::max(0.0, (lambda - sigma2) / (1 - std::min(sigma2, 0.999))); }

/// Unit normalisation for reporting: rotations and screws get |ω| = 1, translations |v| = 1.
Twist<double> unit_twist(const Twist<double>& s, double translation_share_threshold = 1e-6) {
  const double w = s.omega().norm();
  if (w > translation_share_threshold * s.v().norm() && w > 0) return s * (1 / w);
  const double v = s.v().norm();
  return v > 0 ? s * (1 / v) : s;
}

/// RMS distance (normalised units) of the surface from the line through u along unit d,
/// from the stored moments: E|P(y − u)|², P = I − d dᵀ.
double rms_distance_to_line(const MomentMatrix& m, const Vec3& u, const Vec3& d) {
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
  const double e = (P * m.second).trace() - 2 * u.dot(P * m.first) + u.dot(P * u);
  return std::sqrt(std::max(0.0, e));
}

/// Rounding noise below 1e-12 of the scale shown as exact zeros, so that reports read
/// (0, 0, 1) rather than (3.5e-17, −2.8e-16, 1).
void snap(Vec3& x, double scale) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(x(i)) < 1e-12 * scale) x(i) = 0;
}
void snap(Twist<double>& t, double scale) {
  Vec3 w = t.omega(), v = t.v();
  snap(w, 1), snap(v, scale);
  t = Twist<double>(w, v);
}

}  // namespace

MomentMatrix position_corrected(const MomentMatrix& m, const ClassifyOptions& opt) {
  // Position noise e (isotropic, variance σ_p² per axis) adds E[(e × n)(e × n)ᵀ] =
  // σ_p² E[I − n nᵀ] to the moment block of C, whatever the surface: subtract it. E[n nᵀ] is C's
  // force block, so the correction needs nothing else.
  MomentMatrix out = m;
  if (opt.correct_noise && m.position_variance > 0)
    out.C.topLeftCorner<3, 3>() -= m.position_variance * (Eigen::Matrix3d::Identity() - m.C.bottomRightCorner<3, 3>());
  // Normal noise of variance σᵢ² adds σᵢ² |P u|² ≈ σᵢ² |u|² to (w·s)² at each sample (u the
  // sample's velocity under s, P the tangent projector; |n·u|² is small for the motions that
  // matter): ∫ σ² JᵀJ / A in all. The decision subtracts its mean σ̄² D as a scalar from every λ
  // (normal_noise_variance); the uneven rest is taken out of C here, so that a motion moving the
  // noisiest samples fastest is not mistaken for a resisted one.
  if (opt.correct_noise && m.normal_variance > 0) out.C -= m.noise - m.normal_variance * m.D;
  return out;
}

ClassifyOptions for_samples(ClassifyOptions o, const SurfaceSamples& s) {
  if (s.structured_noise > 1) o.noise_correlation = std::max(o.noise_correlation, s.structured_noise);
  return o;
}

double normal_noise_variance(const MomentMatrix& m, const ClassifyOptions& opt) {
  return opt.correct_noise ? m.normal_variance + opt.extra_normal_variance : opt.extra_normal_variance;
}

double effective_tolerance(const MomentMatrix& m, const ClassifyOptions& opt) {
  return std::sqrt(opt.tolerance * opt.tolerance + opt.noise_uncertainty * normal_noise_variance(m, opt));
}

double significance_threshold(const MomentMatrix& m, const ClassifyOptions& opt) {
  const double sigma = std::sqrt(std::max(0.0, normal_noise_variance(m, opt)));
  return std::max(opt.pitch_significance * opt.tolerance, opt.noise_significance * sigma * std::sqrt(std::max(1.0, opt.noise_correlation)));
}

double corrected_rms_angle(double lambda, const MomentMatrix& m, const ClassifyOptions& opt) {
  return std::sqrt(corrected(lambda, normal_noise_variance(m, opt)));
}

double twist_rms_angle(const Twist<double>& s, const MomentMatrix& m, const ClassifyOptions& opt) {
  return corrected_rms_angle(position_corrected(m, opt).rayleigh(m.frame.to_normalised(s).coeffs), m, opt);
}

Eigen::VectorXd subspace_energy(const MomentMatrix& m, const Basis& B) {
  if (B.cols() == 0) return Eigen::VectorXd();
  const Eigen::MatrixXd G = B.transpose() * m.D * B, H = B.transpose() * m.C * B;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(H, G, Eigen::EigenvaluesOnly);
  return es.eigenvalues().cwiseMax(0.0);
}

Classification classify(const MomentMatrix& m, const ClassifyOptions& opt) {
  Classification out;
  Symmetry& sym = out.symmetry;
  if (const std::string why = degenerate_reason(m); !why.empty()) {
    sym.pair = LowerPair::insufficient;
    sym.reason = why;
    return out;
  }
  const MomentMatrix corrected_m = position_corrected(m, opt);
  out.spectrum = spectrum(corrected_m);
  const double sigma2 = normal_noise_variance(m, opt);
  out.noise_rms_angle = std::sqrt(std::max(0.0, sigma2));
  for (int i = 0; i < 6; ++i) out.corrected_rms_angle(i) = std::sqrt(corrected(out.spectrum.lambda(i), sigma2));

  for (int i = 0; i < 6; ++i) {
    WeakMotion wm;
    wm.twist = unit_twist(m.frame.to_input(Twist<double>(Vec6(out.spectrum.twists.col(i)))), 0.0);
    // A motion whose rotation share of the D-norm is tiny is reported as a translation.
    const Vec6 x = out.spectrum.twists.col(i);
    const double rot_share = x.head<3>().dot(m.D.topLeftCorner<3, 3>() * x.head<3>());
    if (rot_share < 1e-6) wm.twist = Twist<double>(Vec3::Zero(), Vec3(wm.twist.v().normalized()));
    wm.rms_angle = std::sqrt(out.spectrum.lambda(i));
    wm.corrected = out.corrected_rms_angle(i);
    out.weak_motions.push_back(wm);
  }

  const double tol = effective_tolerance(m, opt);
  out.tolerance = tol;
  int k = 0;
  while (k < 6 && out.corrected_rms_angle(k) < tol) ++k;
  if (k > 3) {
    sym.pair = LowerPair::insufficient;
    sym.reason = std::to_string(k) +
                 " independent motions are unconstrained: the samples do not span a surface (too few, "
                 "too noisy, or a curve)";
    return out;
  }

  // Among the passing models of one dimension the simplest wins (fewest parameters: translation
  // < rotation < screw, plane < sphere), unless a richer one explains significantly more:
  // sqrt(λ_simple − λ_rich) > significance_threshold. Under noise a free fit always finds
  // some pitch, and a plane is the limit of ever larger spheres, so energy alone cannot decide.
  const double significant = significance_threshold(m, opt);
  std::optional<Fit> chosen;
  for (int kk = k; kk >= std::max(1, opt.min_dof) && !chosen; --kk) {
    const Basis X = out.spectrum.twists.leftCols(kk);
    for (const Model& model : candidates(kk, X)) {  // listed simplest first
      Fit f = refine(corrected_m, model);
      if (std::sqrt(corrected(f.energy.maxCoeff(), sigma2)) >= tol) continue;
      const double gain = chosen ? chosen->energy.sum() - f.energy.sum() : 1.0;
      if (!chosen || std::sqrt(std::max(0.0, gain)) > significant) chosen = f;
    }
  }
  if (opt.cylinder_over_narrow_sphere && chosen && chosen->pair == LowerPair::spherical) {
    // Across dimensions the models compare by their worst motion.
    for (const Model& model : candidates(2, out.spectrum.twists.leftCols(2))) {
      Fit f = refine(corrected_m, model);
      const double gain = chosen->energy.maxCoeff() - f.energy.maxCoeff();
      if (std::sqrt(corrected(f.energy.maxCoeff(), sigma2)) < tol && std::sqrt(std::max(0.0, gain)) > opt.pitch_significance * tol) chosen = f;
    }
  }
  const int dof = chosen ? degrees_of_freedom(chosen->pair) : 0;
  sym.margin = out.corrected_rms_angle(dof) - (dof > 0 ? out.corrected_rms_angle(dof - 1) : 0.0);
  if (!chosen) {
    sym.pair = LowerPair::none;
    return out;
  }

  const Fit& f = *chosen;
  sym.pair = f.pair;
  sym.residual = std::sqrt(corrected(f.energy.maxCoeff(), sigma2));
  const Frame& fr = m.frame;
  for (Eigen::Index i = 0; i < f.basis.cols(); ++i) {
    const Twist<double> s(Vec6(f.basis.col(i)));
    sym.twists.push_back(unit_twist(fr.to_input(s)));
    sym.twist_rms_angle.push_back(twist_rms_angle(sym.twists.back(), m, opt));
  }
  // Model parameters in input coordinates (p = c + L y; lengths scale by L).
  switch (f.pair) {
    case LowerPair::prismatic: sym.direction = f.basis.col(0).tail<3>().normalized(); break;
    case LowerPair::revolute:
    case LowerPair::helical:
    case LowerPair::cylindrical: {
      const Vec3 d = f.basis.col(0).head<3>().normalized();
      const Vec3 v = f.basis.col(0).tail<3>();
      const Vec3 u = nearest_axis_point(d, v);  // nearest the centroid (the normalised origin)
      sym.axis_direction = d;
      sym.axis_point = fr.to_input(u);
      if (f.pair == LowerPair::helical) sym.pitch = 2 * M_PI * d.dot(v) * fr.scale;
      if (f.pair == LowerPair::cylindrical) sym.radius = fr.scale * rms_distance_to_line(m, u, d);
      break;
    }
    case LowerPair::spherical: {
      const Vec3 c = sphere_center(f.basis);
      sym.center = fr.to_input(c);
      const double e = m.second.trace() - 2 * c.dot(m.first) + c.squaredNorm();
      sym.radius = fr.scale * std::sqrt(std::max(0.0, e));
      break;
    }
    case LowerPair::planar:
      sym.normal = f.basis.col(0).head<3>().normalized();
      sym.point = fr.to_input(m.first);
      break;
    default: break;
  }
  // One sign for directions: the largest component positive (a twist and its negative span the
  // same subgroup; the pitch does not depend on the sign).
  auto canonical = [](Vec3& d) {
    Eigen::Index i;
    d.cwiseAbs().maxCoeff(&i);
    if (d(i) < 0) d = -d;
  };
  canonical(sym.axis_direction), canonical(sym.direction), canonical(sym.normal);
  for (auto& t : sym.twists) {
    Vec3 key = t.omega().norm() > 0 ? Vec3(t.omega()) : Vec3(t.v());
    Eigen::Index i;
    key.cwiseAbs().maxCoeff(&i);
    if (key(i) < 0) t = -t;
  }
  const double far = fr.centroid.norm() + fr.scale;
  for (Vec3* x : {&sym.axis_point, &sym.center, &sym.point}) snap(*x, far);
  for (Vec3* x : {&sym.axis_direction, &sym.direction, &sym.normal}) snap(*x, 1);
  for (auto& t : sym.twists) snap(t, far);
  for (auto& w : out.weak_motions) snap(w.twist, far);
  return out;
}

}  // namespace reuleaux
