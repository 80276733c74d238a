#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/lie/screw.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace reuleaux {
namespace {

double quantile(Eigen::VectorXd v, double q) {
  if (v.size() == 0) return 0;
  const auto k = Eigen::Index(std::clamp(q * double(v.size() - 1), 0.0, double(v.size() - 1)));
  std::nth_element(v.data(), v.data() + k, v.data() + v.size());
  return v(k);
}

}  // namespace

Analysis analyze(const MomentMatrix& moments, const SurfaceSamples& samples, const SurfaceDistance& distance, const AnalysisOptions& opt) {
  Analysis out;
  out.moments = moments;
  out.classification = classify(moments, opt.classify);
  Symmetry& sym = out.classification.symmetry;
  if (const double sigma = out.classification.noise_rms_angle; sym.pair != LowerPair::insufficient && sigma > opt.max_normal_noise) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "the normals scatter by %.2f rad (%.0f°) about the surface they estimate, above %.2f: too noisy, "
                  "or the points do not lie on a surface",
                  sigma, sigma * 180 / M_PI, opt.max_normal_noise);
    Symmetry none;
    none.pair = LowerPair::insufficient;
    none.reason = why;
    sym = none;
    return out;
  }
  if (!opt.check.enabled || !distance || sym.dof() == 0 || samples.size() == 0) return out;

  out.checked = true;
  const double L = moments.frame.scale;
  const Eigen::Matrix3Xd pts = samples.thinned(opt.check.max_points).points;
  const double noise = std::max(opt.check.position_noise, samples.position_noise);
  const double threshold = opt.check.threshold + 4 * noise / L;
  for (const Twist<double>& s : sym.twists) {
    MotionCheck mc;
    mc.twist = s;
    // The RMS speed of the unit twist over the surface, to turn displacements into θ.
    const Twist<double> sn = moments.frame.to_normalised(s);
    const double speed = L * std::sqrt(sn.coeffs.dot(moments.D * sn.coeffs));
    // A moved sample the distance reports as NaN left the sampled support (an open scan, one view of
    // a part): it can neither confirm nor refute the motion. A step is judged when enough samples
    // stay inside; when none is (a small patch and large steps), the steps shrink.
    const auto needed = Eigen::Index(std::max(8.0, 0.25 * double(pts.cols())));
    for (double shrink : {1.0, 0.25, 0.0625}) {
      for (double disp : opt.check.displacements) {
        const double theta = shrink * disp * L / speed;
        const SE3<double> g = exp(s * theta);
        const Eigen::VectorXd d = distance((g.R * pts).colwise() + g.t);
        Eigen::VectorXd inside(d.size());
        Eigen::Index k = 0;
        for (Eigen::Index i = 0; i < d.size(); ++i)
          if (!std::isnan(d(i))) inside(k++) = std::abs(d(i));
        if (k < needed) continue;
        mc.steps.push_back(theta);
        mc.inside = std::min(mc.inside, double(k) / double(d.size()));
        mc.distance = std::max(mc.distance, quantile(inside.head(k), 0.9) / L);
      }
      if (!mc.steps.empty()) break;
    }
    if (mc.steps.empty()) mc.inside = 0;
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
