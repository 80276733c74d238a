#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/lie/screw.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace reuleaux {
namespace {

/// An area-weighted deterministic subset of at most n samples (systematic sampling on the
/// cumulative area), so that the check weighs the surface as the moment matrix does.
Eigen::Matrix3Xd subset(const SurfaceSamples& s, std::size_t n) {
  if (s.size() <= n) return s.points;
  const double total = s.areas.sum();
  Eigen::Matrix3Xd out(3, Eigen::Index(n));
  double acc = 0;
  Eigen::Index k = 0;
  const double step = total / double(n);
  double next = step / 2;
  for (Eigen::Index i = 0; i < s.points.cols() && k < Eigen::Index(n); ++i) {
    acc += s.areas(i);
    while (acc > next && k < Eigen::Index(n)) out.col(k++) = s.points.col(i), next += step;
  }
  return out.leftCols(k);
}

double quantile(Eigen::VectorXd v, double q) {
  if (v.size() == 0) return 0;
  const auto k = Eigen::Index(std::clamp(q * double(v.size() - 1), 0.0, double(v.size() - 1)));
  std::nth_element(v.data(), v.data() + k, v.data() + v.size());
  return v(k);
}


}  // namespace

std::string format_vector(const Eigen::Vector3d& x, int precision) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "(%.*g, %.*g, %.*g)", precision, x.x() == 0 ? 0.0 : x.x(), precision,
                x.y() == 0 ? 0.0 : x.y(), precision, x.z() == 0 ? 0.0 : x.z());
  return buf;
}

const char* motion_kind(const Twist<double>& s) {
  const double w = s.omega().norm();
  if (w == 0) return "translation";
  const double h = s.omega().dot(s.v()) / (w * w);
  return std::abs(h) * w <= 1e-9 * s.v().norm() + 1e-15 ? "rotation" : "screw";
}

std::string describe(const Twist<double>& s, int precision, const Eigen::Vector3d& near) {
  const Screw<double> sc = screw_of_twist(s);
  if (sc.translation) return "translation along " + format_vector(sc.direction, precision);
  const Eigen::Vector3d point = sc.point + (near - sc.point).dot(sc.direction) * sc.direction;
  const std::string axis = "the axis through " + format_vector(point, precision) + " along " + format_vector(sc.direction, precision);
  if (std::string(motion_kind(s)) == "rotation") return "rotation about " + axis;
  char buf[64];
  std::snprintf(buf, sizeof buf, ", pitch %.*g per turn (%s-handed)", precision, sc.pitch, sc.pitch > 0 ? "right" : "left");
  return "screw motion about " + axis + buf;
}

Analysis analyze(const MomentMatrix& moments, const SurfaceSamples& samples, const SurfaceDistance& distance,
                 const AnalysisOptions& opt) {
  Analysis out;
  out.moments = moments;
  out.classification = classify(moments, opt.classify);
  Symmetry& sym = out.classification.symmetry;
  if (!opt.check.enabled || !distance || sym.dof() == 0 || samples.size() == 0) return out;

  out.checked = true;
  const double L = moments.frame.scale;
  const Eigen::Matrix3Xd pts = subset(samples, opt.check.max_points);
  const double noise = std::max(opt.check.position_noise, samples.position_noise);
  const double threshold = opt.check.threshold + 4 * noise / L;
  for (const Twist<double>& s : sym.twists) {
    MotionCheck mc;
    mc.twist = s;
    // The RMS speed of the unit twist over the surface, to turn displacements into θ.
    const Twist<double> sn = moments.frame.to_normalised(s);
    const double speed = L * std::sqrt(sn.coeffs.dot(moments.D * sn.coeffs));
    for (double disp : opt.check.displacements) {
      const double theta = disp * L / speed;
      mc.steps.push_back(theta);
      const SE3<double> g = exp(s * theta);
      Eigen::Matrix3Xd moved = (g.R * pts).colwise() + g.t;
      const Eigen::VectorXd d = distance(moved);
      mc.distance = std::max(mc.distance, quantile(d.cwiseAbs(), 0.9) / L);
    }
    mc.passed = mc.distance <= threshold;
    out.checks.push_back(mc);
  }
  const bool all = std::all_of(out.checks.begin(), out.checks.end(), [](const MotionCheck& c) { return c.passed; });
  if (all) return out;

  out.demoted_from = to_string(sym.pair);
  if (sym.pair == LowerPair::cylindrical && out.checks[0].passed) {
    sym.pair = LowerPair::revolute;
    sym.twists.resize(1);
    sym.twist_rms_angle.resize(1);
    sym.radius = 0;
  } else {
    Symmetry none;
    none.pair = LowerPair::none;
    none.margin = sym.margin;
    sym = none;
  }
  sym.reason = "the claimed " + out.demoted_from + " symmetry failed the finite-motion check";
  return out;
}

}  // namespace reuleaux
