// What surface a patch is, beyond its lower pair: the profile of a surface of revolution (cone,
// torus), a vast sphere taken as the plane it is, and the pitch of a helical arrangement from
// positions where the normals allow only the rotation (docs/maths.md §6).
#include <reuleaux/segmentation/surface_fit.hpp>

#include <Eigen/Eigenvalues>

#include "graph.hpp"
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <complex>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace reuleaux {
namespace {

using namespace detail;

/// The circle (x − x0)² + (y − y0)² = ρ² through weighted points by the algebraic fit of Kåsa
/// (1976): least squares on x² + y² + D x + E y + F = 0, about the points' weighted mean (for
/// conditioning). `radius2` ≤ 0 when no circle fits.
struct Circle {
  double x0 = 0, y0 = 0, radius2 = 0;
};
Circle kasa_circle(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& w) {
  const Index n = x.size();
  const double W = w.sum(), xm = w.dot(x) / W, ym = w.dot(y) / W;
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd rhs(n);
  for (Index i = 0; i < n; ++i) {
    const double sw = std::sqrt(w(i)), xi = x(i) - xm, yi = y(i) - ym;
    A.row(i) << sw * xi, sw * yi, sw;
    rhs(i) = -sw * (xi * xi + yi * yi);
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(rhs);
  const double dx = -c(0) / 2, dy = -c(1) / 2;
  return {xm + dx, ym + dy, dx * dx + dy * dy - c(2)};
}

/// The profile of a surface of revolution about (u, d): a cone when its distance from the axis is
/// affine in the height, a torus when (height, distance) lie on a circle, within 1 % of the
/// patch's RMS radius (or its tessellation error, whichever is larger).
void classify_profile(Patch& p, const SurfaceSamples& s, const std::vector<Index>& samples, double allowance) {
  const Vec3 u = p.symmetry.axis_point, d = p.symmetry.axis_direction.normalized();
  const Index n = Index(samples.size());
  Eigen::VectorXd z(n), r(n), w(n);
  for (Index i = 0; i < n; ++i) {
    const Vec3 q = s.points.col(samples[std::size_t(i)]) - u;
    z(i) = q.dot(d), r(i) = (q - z(i) * d).norm(), w(i) = s.areas(samples[std::size_t(i)]);
  }
  const double W = w.sum();
  if (!(W > 0) || n < 6) return;
  const double zm = w.dot(z) / W, rm = w.dot(r) / W;
  const double L = std::sqrt((w.array() * ((z.array() - zm).square() + (r.array() - rm).square())).sum() / W);
  const double tol = std::max(0.01 * L, allowance);
  // Cone: r = a + b z, weighted least squares.
  const double szz = (w.array() * (z.array() - zm).square()).sum(), szr = (w.array() * (z.array() - zm) * (r.array() - rm)).sum();
  if (szz > 0) {
    const double b = szr / szz, a = rm - b * zm;
    const double rms = std::sqrt((w.array() * (r.array() - a - b * z.array()).square()).sum() / W);
    // Along the profile, the distance to the line is the r-residual times cos(atan b).
    if (rms / std::sqrt(1 + b * b) <= tol) {
      p.surface = SurfaceType::cone;
      p.half_angle = std::atan(std::abs(b));
      return;
    }
  }
  // Torus: the circle (z − z0)² + (r − r0)² = ρ² (kasa_circle), then the RMS geometric residual.
  const Circle c = kasa_circle(z, r, w);
  if (c.radius2 > 0) {
    const double rho = std::sqrt(c.radius2);
    double e = 0;
    for (Index i = 0; i < n; ++i) e += w(i) * std::pow(std::hypot(z(i) - c.x0, r(i) - c.y0) - rho, 2);
    if (std::sqrt(e / W) <= tol) {
      p.surface = SurfaceType::torus;
      p.minor_radius = rho;
      p.major_radius = c.y0;
      return;
    }
  }
  p.surface = SurfaceType::revolution;
}

/// The patch taken as the plane through its centroid with normal n: its motions, and why.
void make_plane(Patch& p, const Vec3& n, const std::string& reason) {
  Symmetry& s = p.symmetry;
  const auto [t1, t2] = perpendicular_basis(n);
  s.pair = LowerPair::planar;
  s.normal = n, s.point = p.centroid;
  s.center.setZero(), s.radius = 0, s.axis_point.setZero(), s.axis_direction.setZero(), s.direction.setZero(), s.pitch = 0;
  s.twists = {Twist<double>::rotation(n, p.centroid), Twist<double>::translation(t1), Twist<double>::translation(t2)};
  s.twist_rms_angle.assign(3, s.residual);
  s.reason = reason;
}

/// A sphere ten times wider than its patch is a plane bent by noise: within the tolerance the
/// two are alike there, and the plane is the simpler model (its motions are reported).
void flatten_vast_sphere(Patch& p, double patch_radius) {
  const Symmetry& s = p.symmetry;
  if (!(s.radius > 10 * patch_radius)) return;
  make_plane(p, (p.centroid - s.center).normalized(), "a sphere of radius " + std::to_string(s.radius) + " fitted as well: taken as a plane");
}

/// The pitch of a helical arrangement from positions alone: for a helical surface of pitch P about
/// (u, d), z − P φ / 2π depends on the distance r from the axis only, so within a band of r the
/// angle θ = 2π z / P − φ is constant, while for a surface of revolution it runs all the way
/// round (it needs a full turn of the surface, which is checked). The score is the area-weighted
/// mean resultant length of θ over 16 bands of r; P is searched over ±[L/500, 2 L] on a
/// log grid and refined by golden section. Returns 0 when no P reaches a resultant length of 0.9.
/// This finds the thread of a faceted model whose facets are conical and whose advance is in the
/// steps between them (normals alone then allow only the rotation).
double positional_pitch(const SurfaceSamples& s, const std::vector<Index>& samples, const Vec3& u, const Vec3& axis) {
  const Vec3 d = axis.normalized();
  const auto [e1, e2] = perpendicular_basis(d);
  // At most 1500 samples, evenly strided.
  const std::size_t stride = std::max<std::size_t>(1, samples.size() / 1500);
  std::vector<double> z, phi, w;
  std::vector<int> band;
  double rmin = 1e300, rmax = 0;
  std::vector<double> r;
  for (std::size_t i = 0; i < samples.size(); i += stride) {
    const Vec3 q = s.points.col(samples[i]) - u;
    const double x = q.dot(e1), y = q.dot(e2);
    z.push_back(q.dot(d)), phi.push_back(std::atan2(y, x)), w.push_back(s.areas(samples[i])), r.push_back(std::hypot(x, y));
    rmin = std::min(rmin, r.back()), rmax = std::max(rmax, r.back());
  }
  if (z.size() < 50) return 0;
  // A full turn: every twelfth of the circle holds samples.
  std::array<bool, 12> sector{};
  for (double f : phi) sector[std::size_t(std::min(11.0, std::floor((f + M_PI) / (2 * M_PI) * 12)))] = true;
  if (!std::all_of(sector.begin(), sector.end(), [](bool b) { return b; })) return 0;
  constexpr int kBands = 16;
  for (double x : r) band.push_back(std::min(kBands - 1, int((x - rmin) / std::max(rmax - rmin, 1e-300) * kBands)));
  const double zmin = *std::min_element(z.begin(), z.end()), zmax = *std::max_element(z.begin(), z.end());
  const double L = std::max(zmax - zmin, rmax);
  if (!(L > 0)) return 0;
  // e^{iθ} = e^{2πi (z − z_min) / P} · w e^{−iφ}; the second factor once per sample.
  std::vector<std::complex<double>> turn(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) turn[i] = w[i] * std::polar(1.0, -phi[i]);
  // The score over every `step`-th sample (the grid's screening: a resultant of 0.5 stands far
  // above the ~1/√n of a few hundred samples whose θ run round) or over all of them.
  auto score_over = [&](double P, std::size_t step) {
    std::array<std::complex<double>, kBands> sum{};
    std::array<double, kBands> held{};
    for (std::size_t i = 0; i < z.size(); i += step)
      sum[std::size_t(band[i])] += std::polar(1.0, 2 * M_PI * (z[i] - zmin) / P) * turn[i], held[std::size_t(band[i])] += w[i];
    double R = 0, W = 0;
    for (int b = 0; b < kBands; ++b) R += std::abs(sum[std::size_t(b)]), W += held[std::size_t(b)];
    return W > 0 ? R / W : 0.0;
  };
  auto score = [&](double P) { return score_over(P, 1); };
  constexpr int kGrid = 700;  // steps of 1 %: the peak is ~P / (2π z-extent) wide
  const std::size_t screen = std::max<std::size_t>(1, z.size() / 300);
  std::vector<std::pair<double, double>> candidates;  // (screened score, P)
  for (int sign : {1, -1})
    for (int k = 0; k < kGrid; ++k) {
      const double P = sign * L / 500 * std::pow(1000.0, double(k) / (kGrid - 1));
      candidates.emplace_back(score_over(P, screen), P);
    }
  // The best few screened cells, rescored on every sample.
  const std::size_t keep = std::min<std::size_t>(8, candidates.size());
  std::partial_sort(candidates.begin(), candidates.begin() + std::ptrdiff_t(keep), candidates.end(), std::greater<>());
  double best = 0, bestP = 0;
  for (std::size_t k = 0; k < keep; ++k)
    if (const double sc = score(candidates[k].second); sc > best) best = sc, bestP = candidates[k].second;
  if (best < 0.5) return 0;
  // Golden section on the grid cell around the best.
  const double ratio = std::pow(1000.0, 1.0 / (kGrid - 1));
  double lo = bestP / ratio, hi = bestP * ratio;
  if (lo > hi) std::swap(lo, hi);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = score(x1), f2 = score(x2);
  for (int it = 0; it < 60; ++it) {
    if (f1 > f2)
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = score(x1);
    else
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = score(x2);
  }
  const double P = (lo + hi) / 2;
  return score(P) >= 0.9 ? P : 0.0;
}

/// A surface of revolution by its normals whose positions are helical (positional_pitch): a
/// faceted thread flank. Reported as helical with that pitch, and why.
void helical_from_positions(Patch& p, const SurfaceSamples& s, const std::vector<Index>& samples) {
  const double P = positional_pitch(s, samples, p.symmetry.axis_point, p.symmetry.axis_direction);
  if (P == 0) return;
  Symmetry& sym = p.symmetry;
  sym.pair = LowerPair::helical;
  sym.pitch = P;  // z along d and φ right-handed about d: P > 0 is a right-handed thread either way d points
  sym.twists = {Twist<double>::screw(sym.axis_direction, sym.axis_point, sym.pitch)};
  sym.twist_rms_angle = {sym.residual};
  sym.reason = "pitch from the positions: the faces allow the rotation alone (a faceted thread whose advance is in the steps between facets)";
}

/// A cylinder's axis and radius refitted to its positions: iteratively reweighted Gauss–Newton
/// on the squared distances of the samples from the cylinder, Σ wᵢ (|(pᵢ − u) × d| − r)², from
/// the normals' fit; wᵢ is the sample's area times Tukey's biweight at 4.685 robust standard
/// deviations (1.4826 × the median absolute distance), so that the facets of a neighbouring
/// surface the patch took in (a fillet's corner blends) do not pull the circle. For a mesh: its
/// facets' corners lie on the surface, while the normals' fit suffers twice. Interpolated normals
/// tilt along long skinny facets (a CAD fillet's strips, whose corner normals are averaged with the
/// dense blends at their ends), which moved the axis by 7–10 % of the radius. And the decision's
/// correction for the tessellation error, taken as position noise (tessellation_deviation, which a
/// long facet's diagonal overstates), biases the far axis of a shallow arc (8° of a radius 100 in
/// 24 facets: 0.5 % of the radius outward). (Not for clouds: there the patch's edge holds points
/// of the tangent surfaces beside it, within the noise of the circle, and the positions' fit
/// followed them: fillet radii 2–8 % off, against 1–6 % by the normals.) Kept only when the
/// positions fix the axis, by their own scatter about the fit: the parameters' standard errors
/// from the Gauss–Newton normal matrix, σ² (Jᵀ W J)⁻¹ with σ² the weighted mean square residual,
/// under 0.005 of the radius (axis shift and radius) and 0.005 rad (tilt), issue #35's goals; and
/// only when the fit turns the axis by under 5° and moves it by under the radius it finds. Else
/// the normals' fit stands. Returns whether it was refitted.
bool refit_cylinder_to_positions(Patch& p, const SurfaceSamples& s, const std::vector<Index>& all) {
  Symmetry& sym = p.symmetry;
  // Every ⌊n / 3000⌋-th sample (3000 to 6000 of a large patch): a mesh's positions are exact, and
  // more only cost.
  std::vector<Index> samples;
  for (std::size_t k = 0, stride = std::max<std::size_t>(1, all.size() / 3000); k < all.size(); k += stride) samples.push_back(all[k]);
  const std::size_t n = samples.size();
  if (sym.pair != LowerPair::cylindrical || n < 12 || !(sym.radius > 0)) return false;
  Vec3 d = sym.axis_direction.normalized(), u = sym.axis_point;
  double r = sym.radius;
  const Vec3 d0 = d, u0 = u;
  auto residual = [&](std::size_t k, const Vec3& dd, const Vec3& uu, double rr) { return (s.points.col(samples[k]) - uu).cross(dd).norm() - rr; };
  std::vector<double> w(n), a(n), sorted(n);
  // The biweights at (d, u, r); returns the number of samples they keep and their cost there.
  auto reweigh = [&] {
    for (std::size_t k = 0; k < n; ++k) a[k] = std::abs(residual(k, d, u, r));
    sorted = a;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(n / 2), sorted.end());
    const double c = 4.685 * std::max(1.4826 * sorted[n / 2], 1e-12 * r);
    std::size_t kept = 0;
    double cost_here = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double t = a[k] / c;
      w[k] = t < 1 ? s.areas(samples[k]) * (1 - t * t) * (1 - t * t) : 0.0;
      kept += w[k] > 0;
      cost_here += w[k] * a[k] * a[k];
    }
    return std::pair{kept, cost_here};
  };
  auto cost = [&](const Vec3& dd, const Vec3& uu, double rr) {
    double c = 0;
    for (std::size_t k = 0; k < n; ++k) c += w[k] * std::pow(residual(k, dd, uu, rr), 2);
    return c;
  };
  // The normal matrix Jᵀ W J and gradient Jᵀ W ρ at (d, u, r), in the parameters (tilt along e1,
  // e2; shift along e1, e2; radius) of the basis e1, e2 ⟂ d.
  using Vector5 = Eigen::Matrix<double, 5, 1>;
  using Matrix5 = Eigen::Matrix<double, 5, 5>;
  auto normal_equations = [&](Matrix5& JtJ, Vector5& Jtr) {
    const auto [e1, e2] = perpendicular_basis(d);
    JtJ.setZero(), Jtr.setZero();
    for (std::size_t k = 0; k < n; ++k) {
      if (w[k] == 0) continue;
      const Vec3 q = s.points.col(samples[k]) - u;
      const double h = q.dot(d);
      const Vec3 perp = q - h * d;
      const double dist = perp.norm();
      if (!(dist > 0)) continue;
      const Vec3 radial = perp / dist;
      // ∂dist: the axis tilted by (a e1 + b e2) moves perp by −h (a e1 + b e2); the axis shifted by
      // (c e1 + e e2) moves it by −(c e1 + e e2); the radius enters as −r.
      Vector5 J;
      J << -h * radial.dot(e1), -h * radial.dot(e2), -radial.dot(e1), -radial.dot(e2), -1;
      JtJ += w[k] * J * J.transpose();
      Jtr += w[k] * J * (dist - r);
    }
    return std::pair{e1, e2};
  };
  Matrix5 JtJ;
  Vector5 Jtr;
  for (int it = 0; it < 50; ++it) {
    const auto [kept, current] = reweigh();
    if (kept < 12) return false;
    const auto [e1, e2] = normal_equations(JtJ, Jtr);
    const Vector5 step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) return false;
    const Vec3 d1 = (d + step(0) * e1 + step(1) * e2).normalized(), u1 = u + step(2) * e1 + step(3) * e2;
    const double r1 = r + step(4);
    if (!(cost(d1, u1, r1) < current)) break;
    d = d1, u = u1, r = r1;
    if (step.norm() < 1e-12 * (1 + r)) break;
  }
  const Vec3 shift = (u - u0) - (u - u0).dot(d0) * d0;
  if (std::abs(d.dot(d0)) < std::cos(5 * M_PI / 180) || !(r > 0) || shift.norm() > r) return false;
  const auto [kept, final_cost] = reweigh();
  if (kept < 12) return false;
  normal_equations(JtJ, Jtr);
  const double W = std::accumulate(w.begin(), w.end(), 0.0);
  const double variance = final_cost / W * double(kept) / double(kept - 5);
  // σ² (Jᵀ W J)⁻¹ with W the weights over their mean: σ² (ΣW / kept) (Jᵀ W J)⁻¹.
  const Vector5 error = (variance * W / double(kept) * JtJ.inverse().diagonal()).cwiseMax(0).cwiseSqrt();
  if (!error.allFinite() || error.head<2>().maxCoeff() > 5e-3 || error.tail<3>().maxCoeff() > 5e-3 * r) return false;
  // The axis point nearest the patch's centroid, and the RMS distance of the kept samples as the
  // radius.
  u += (p.centroid - u).dot(d) * d;
  double ss = 0, held = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (w[k] > 0) ss += s.areas(samples[k]) * (s.points.col(samples[k]) - u).cross(d).squaredNorm(), held += s.areas(samples[k]);
  sym.axis_direction = d, sym.axis_point = u, sym.radius = std::sqrt(ss / held);
  sym.twists = {Twist<double>::rotation(d, u), Twist<double>::translation(d)};
  return true;
}

}  // namespace

double position_misfit(const Symmetry& sym, const SurfaceSamples& s, const std::vector<Eigen::Index>& samples) {
  Patch p;
  p.symmetry = sym;
  double W = 0;
  Vec3 c = Vec3::Zero();
  for (Index i : samples) c += s.areas(i) * s.points.col(i), W += s.areas(i);
  if (!(W > 0)) return std::numeric_limits<double>::quiet_NaN();
  p.centroid = c / W;
  if (sym.pair == LowerPair::cylindrical) refit_cylinder_to_positions(p, s, samples);
  const Symmetry& f = p.symmetry;
  auto distance = [&](const Vec3& x) {
    switch (f.pair) {
      case LowerPair::planar: return (x - f.point).dot(f.normal.normalized());
      case LowerPair::spherical: return (x - f.center).norm() - f.radius;
      case LowerPair::cylindrical: return (x - f.axis_point).cross(f.axis_direction.normalized()).norm() - f.radius;
      default: return std::numeric_limits<double>::quiet_NaN();
    }
  };
  double ss = 0;
  for (Index i : samples) ss += s.areas(i) * std::pow(distance(s.points.col(i)), 2);
  return std::sqrt(ss / W);
}

SumsPlane plane_of(const MomentSums& sums) {
  // The positions' second moment about the centroid (normalised by the RMS radius L): its least
  // eigenvalue is the squared RMS distance from the best plane, over L².
  const MomentMatrix m = moment_matrix(sums);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.second);
  return {m.frame.centroid, es.eigenvectors().col(0), m.frame.scale * std::sqrt(std::max(0.0, es.eigenvalues()(0)))};
}

bool flatten_if_flat(Patch& p, const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, double within) {
  if (p.symmetry.pair == LowerPair::planar || !(p.sums.area > 0)) return false;
  const SumsPlane plane = plane_of(p.sums);
  const double rms = plane.rms;
  if (!(rms <= within)) return false;
  Vec3 n = plane.normal, mean_normal = Vec3::Zero();
  for (Eigen::Index i : samples) mean_normal += s.areas(i) * s.normals.col(i);
  if (n.dot(mean_normal) < 0) n = -n;
  p.centroid = plane.centroid;
  make_plane(p, n, "its points lie within " + std::to_string(rms) + " (RMS) of a plane: taken as the plane");
  p.surface = SurfaceType::plane;
  return true;
}

namespace {

/// The area-weighted least-squares plane of the samples[m] with member(m).
struct FittedPlane {
  Vec3 centroid = Vec3::Zero(), normal = Vec3::Zero();
  double rms = std::numeric_limits<double>::infinity(), area = 0;
};
template <class Member>
FittedPlane fit_plane(const SurfaceSamples& s, const std::vector<Index>& samples, Member member) {
  FittedPlane q;
  for (std::size_t m = 0; m < samples.size(); ++m)
    if (member(m)) q.centroid += s.areas(samples[m]) * s.points.col(samples[m]), q.area += s.areas(samples[m]);
  if (!(q.area > 0)) return q;
  q.centroid /= q.area;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (std::size_t m = 0; m < samples.size(); ++m)
    if (member(m)) {
      const Vec3 d = s.points.col(samples[m]) - q.centroid;
      M += s.areas(samples[m]) * d * d.transpose();
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M / q.area);
  q.normal = es.eigenvectors().col(0), q.rms = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
  return q;
}

/// The cylinder about an axis along d through `samples`: Kåsa's circle of their positions across d,
/// refitted to the positions (refit_cylinder_to_positions, which keeps the circle when the
/// positions cannot fix the axis). Radius 0 when no circle fits.
Patch cylinder_across(const SurfaceSamples& s, const std::vector<Index>& samples, const Vec3& d) {
  Patch side;
  const auto [e1, e2] = perpendicular_basis(d);
  Eigen::VectorXd x(Index(samples.size())), y(Index(samples.size())), w(Index(samples.size()));
  double W = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Vec3 q = s.points.col(samples[k]);
    x(Index(k)) = q.dot(e1), y(Index(k)) = q.dot(e2), w(Index(k)) = s.areas(samples[k]);
    side.centroid += s.areas(samples[k]) * q, W += s.areas(samples[k]);
  }
  if (samples.size() < 3 || !(W > 0)) return side;
  const Circle circle = kasa_circle(x, y, w);
  if (!(circle.radius2 > 0)) return side;
  side.centroid /= W;
  side.symmetry.pair = LowerPair::cylindrical;
  side.symmetry.axis_direction = d, side.symmetry.radius = std::sqrt(circle.radius2);
  side.symmetry.axis_point = circle.x0 * e1 + circle.y0 * e2 + (side.centroid.dot(d)) * d;
  refit_cylinder_to_positions(side, s, samples);
  return side;
}

}  // namespace

std::vector<int> planes_within(const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, int max_planes, double within, double min_angle) {
  const std::size_t n = samples.size();
  double W = 0;
  for (Index i : samples) W += s.areas(i);
  if (n < 6 || !(W > 0) || !(within > 0)) return {};
  using Plane = FittedPlane;
  const auto fit = [&](const std::vector<int>& label, int j) { return fit_plane(s, samples, [&](std::size_t m) { return label[m] == j; }); };
  const double cos_gate = std::cos(M_PI / 4);
  Vec3 mean = Vec3::Zero();
  for (Index i : samples) mean += s.areas(i) * s.normals.col(i);
  for (int k = 2; k <= max_planes; ++k) {
    // Normals first: k directions seeded farthest apart (the first the farthest from the mean
    // normal), then k-means on the sphere; a direction's samples give its first plane.
    std::vector<Vec3> dirs;
    for (int j = 0; j < k; ++j) {
      std::size_t far = 0;
      double worst = 2;
      for (std::size_t m = 0; m < n; ++m) {
        const Vec3 nm = s.normals.col(samples[m]);
        double nearest = j == 0 ? nm.dot(mean.normalized()) : -2;
        for (const Vec3& d : dirs) nearest = std::max(nearest, nm.dot(d));
        if (nearest < worst) worst = nearest, far = m;
      }
      dirs.push_back(s.normals.col(samples[far]));
    }
    std::vector<int> label(n, 0);
    for (int it = 0; it < 10; ++it) {
      for (std::size_t m = 0; m < n; ++m) {
        double best = -2;
        for (int j = 0; j < k; ++j)
          if (const double c = s.normals.col(samples[m]).dot(dirs[std::size_t(j)]); c > best) best = c, label[m] = j;
      }
      for (int j = 0; j < k; ++j) {
        Vec3 sum = Vec3::Zero();
        for (std::size_t m = 0; m < n; ++m)
          if (label[m] == j) sum += s.areas(samples[m]) * s.normals.col(samples[m]);
        if (sum.norm() > 0) dirs[std::size_t(j)] = sum.normalized();
      }
    }
    // Then positions (k-planes): each sample goes to the nearest plane among those whose normal
    // is within 45° of its own, and the planes are refitted. Where blurred normals straddle an
    // edge, the points there lie on both planes.
    std::vector<Plane> planes;
    for (int it = 0; it < 10; ++it) {
      planes.clear();
      for (int j = 0; j < k; ++j) planes.push_back(fit(label, j));
      bool moved = false;
      for (std::size_t m = 0; m < n; ++m) {
        const Vec3 x = s.points.col(samples[m]), nm = s.normals.col(samples[m]);
        int best = label[m];
        double best_d = std::numeric_limits<double>::infinity();
        for (int j = 0; j < k; ++j) {
          const Plane& q = planes[std::size_t(j)];
          if (!(q.area > 0) || std::abs(nm.dot(q.normal)) < cos_gate) continue;
          if (const double d = std::abs((x - q.centroid).dot(q.normal)); d < best_d) best_d = d, best = j;
        }
        moved = moved || best != label[m];
        label[m] = best;
      }
      if (!moved) break;
    }
    // Two planes are two surfaces when they meet at a crease, or when they are parallel and each
    // lies off the other by far more than the noise (a box's top beside the table it stands on).
    const auto apart = [&](const Plane& a, const Plane& b) {
      return std::abs(a.normal.dot(b.normal)) <= std::cos(min_angle) ||
             std::min(std::abs((a.centroid - b.centroid).dot(a.normal)), std::abs((a.centroid - b.centroid).dot(b.normal))) > 10 * within;
    };
    // Pieces of one surface (k-means may cut a warped table in two beside a box's top) are one;
    // the loop ends with `planes` fitted to the labels as they stand.
    int count = k;
    for (bool merged = true; merged && count > 1;) {
      merged = false;
      planes.clear();
      for (int j = 0; j < count; ++j) planes.push_back(fit(label, j));
      for (int x = 0; x < count && !merged; ++x)
        for (int y = x + 1; y < count && !merged; ++y)
          if (!apart(planes[std::size_t(x)], planes[std::size_t(y)])) {
            for (int& l : label) l = l == y ? x : l > y ? l - 1 : l;
            --count, merged = true;
          }
    }
    if (count < 2) continue;
    const bool fits = std::all_of(planes.begin(), planes.end(), [&](const Plane& q) { return q.area > 0 && q.rms <= within; });
    if (fits) return label;
  }
  return {};
}

CapAndSide cap_and_side(const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, const Eigen::Vector3d& axis, double within) {
  const std::size_t n = samples.size();
  CapAndSide out;
  if (n < 60 || !(within > 0) || !(axis.norm() > 0)) return out;
  Vec3 d = axis.normalized(), u = Vec3::Zero(), cap_point = Vec3::Zero(), cap_normal = d;
  double R = 0;
  std::vector<int> part(n);
  for (std::size_t m = 0; m < n; ++m) part[m] = std::abs(s.normals.col(samples[m]).dot(d)) >= std::cos(M_PI / 4) ? 0 : 1;
  double rms_cap = 0, rms_side = 0;
  for (int it = 0; it < 8; ++it) {
    // The cap's plane by least squares.
    const FittedPlane cap = fit_plane(s, samples, [&](std::size_t m) { return part[m] == 0; });
    double Ws = 0;
    for (std::size_t m = 0; m < n; ++m) Ws += part[m] == 1 ? s.areas(samples[m]) : 0.0;
    if (!(cap.area > 0) || !(Ws > 0)) return out;
    cap_point = cap.centroid, cap_normal = cap.normal;
    // The side's cylinder across the cap's normal (the lid is across the axis: its plane fixes the
    // axis better than the side alone).
    if (cap_normal.dot(d) < 0) cap_normal = -cap_normal;
    d = cap_normal;
    std::vector<Index> on_side;
    for (std::size_t m = 0; m < n; ++m)
      if (part[m] == 1) on_side.push_back(samples[m]);
    const Patch side = cylinder_across(s, on_side, d);
    if (!(side.symmetry.radius > 0)) return out;
    d = side.symmetry.axis_direction.normalized(), u = side.symmetry.axis_point, R = side.symmetry.radius;
    // Each sample to the nearer surface; the cap holds only what lies within its rim.
    bool moved = false;
    double ssc = 0, sss = 0, Wc = 0;
    Ws = 0;
    for (std::size_t m = 0; m < n; ++m) {
      const Vec3 x = s.points.col(samples[m]);
      const double to_cap = std::abs((x - cap_point).dot(cap_normal)), r = (x - u).cross(d).norm(), to_side = std::abs(r - R);
      const int q = to_cap < to_side && r <= R + 3 * within ? 0 : 1;
      moved = moved || q != part[m];
      part[m] = q;
      const double a = s.areas(samples[m]);
      (q == 0 ? ssc : sss) += a * std::pow(q == 0 ? to_cap : to_side, 2), (q == 0 ? Wc : Ws) += a;
    }
    const double none = std::numeric_limits<double>::infinity();
    rms_cap = Wc > 0 ? std::sqrt(ssc / Wc) : none, rms_side = Ws > 0 ? std::sqrt(sss / Ws) : none;
    if (!moved) break;
  }
  const std::size_t caps = std::size_t(std::count(part.begin(), part.end(), 0));
  if (caps < 30 || n - caps < 30 || !(rms_cap <= within) || !(rms_side <= within) || std::abs(cap_normal.dot(d)) < std::cos(5 * M_PI / 180))
    return out;
  out.part = std::move(part);
  Symmetry& c = out.side;
  c.pair = LowerPair::cylindrical;
  c.axis_direction = d, c.axis_point = u, c.radius = R;
  c.twists = {Twist<double>::rotation(d, u), Twist<double>::translation(d)};
  c.reason = "its points lie within " + std::to_string(rms_side) + " (RMS) of a cylinder and its cap's within " + std::to_string(rms_cap) +
             " of a plane across the axis";
  out.cap_normal = cap_normal, out.cap_point = cap_point;
  return out;
}

std::optional<Symmetry> cylinder_within(const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, const Eigen::Vector3d& axis,
                                        double within) {
  if (samples.size() < 60 || !(within > 0) || !(axis.norm() > 0)) return std::nullopt;
  const Patch side = cylinder_across(s, samples, axis.normalized());
  const Symmetry& c = side.symmetry;
  if (!(c.radius > 0)) return std::nullopt;
  const Vec3 d = c.axis_direction.normalized();
  double ss = 0, W = 0;
  for (Index i : samples) ss += s.areas(i) * std::pow((s.points.col(i) - c.axis_point).cross(d).norm() - c.radius, 2), W += s.areas(i);
  if (!(W > 0) || !(std::sqrt(ss / W) <= within)) return std::nullopt;
  Symmetry out = c;
  out.twists = {Twist<double>::rotation(d, c.axis_point), Twist<double>::translation(d)};
  out.reason = "its points lie within " + std::to_string(std::sqrt(ss / W)) + " (RMS) of a cylinder";
  return out;
}

FittedNormals fitted_normals(const SurfaceSamples& s, const Segmentation& segmentation) {
  FittedNormals out{s, 0};
  if (segmentation.labels.size() != s.size()) return out;
  double replaced = 0, total = 0;
  const bool variance = out.samples.normal_variance.size() == s.points.cols();
  for (Index i = 0; i < Index(s.size()); ++i) {
    if (!s.usable(i)) continue;
    total += s.areas(i);
    const int l = segmentation.labels[std::size_t(i)];
    if (l < 0) continue;
    const Patch& p = segmentation.patches[std::size_t(l)];
    const Vec3 x = s.points.col(i);
    Vec3 n = Vec3::Zero();
    if (p.surface == SurfaceType::plane)
      n = p.symmetry.normal;
    else if (p.surface == SurfaceType::cylinder) {
      const Vec3 d = p.symmetry.axis_direction.normalized(), q = x - p.symmetry.axis_point;
      n = q - q.dot(d) * d;
    } else if (p.surface == SurfaceType::sphere)
      n = x - p.symmetry.center;
    if (!(n.norm() > 0) || !n.allFinite()) continue;
    n.normalize();
    out.samples.normals.col(i) = n.dot(s.normals.col(i)) < 0 ? Vec3(-n) : n;
    if (variance) out.samples.normal_variance(i) = 0;
    replaced += s.areas(i);
  }
  out.share = total > 0 ? replaced / total : 0;
  out.samples.structured_noise = 1;  // what is left of the camera's error is in the positions
  return out;
}

SurfaceType surface_of(LowerPair pair) {
  switch (pair) {
    case LowerPair::planar: return SurfaceType::plane;
    case LowerPair::spherical: return SurfaceType::sphere;
    case LowerPair::cylindrical: return SurfaceType::cylinder;
    case LowerPair::prismatic: return SurfaceType::extrusion;
    case LowerPair::helical: return SurfaceType::helical;
    case LowerPair::revolute: return SurfaceType::revolution;
    default: return SurfaceType::free;
  }
}

void fit_surface(Patch& p, const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, double patch_radius, double allowance,
                 bool mesh_samples) {
  if (p.symmetry.pair == LowerPair::spherical) flatten_vast_sphere(p, patch_radius);
  if (p.symmetry.pair == LowerPair::planar) {
    // The moment matrix knows a plane's normal only up to sign; its samples' normals say which
    // side is out (a mesh wound outward; a cloud as its normals are oriented).
    Vec3 mean = Vec3::Zero();
    for (Eigen::Index i : samples) mean += s.areas(i) * s.normals.col(i);
    if (mean.dot(p.symmetry.normal) < 0) p.symmetry.normal = -p.symmetry.normal;
  }
  if (mesh_samples) refit_cylinder_to_positions(p, s, samples);
  if (p.symmetry.pair == LowerPair::revolute) helical_from_positions(p, s, samples);
  p.surface = surface_of(p.symmetry.pair);
  if (p.symmetry.pair == LowerPair::revolute) classify_profile(p, s, samples, allowance);
}

}  // namespace reuleaux
