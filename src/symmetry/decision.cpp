#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/lie/screw.hpp>
#include <reuleaux/lie/so3.hpp>
#include <reuleaux/symmetry/profile.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace reuleaux {
namespace {

/// The mean of min(x², cap) over the x that are not NaN (NaN when none is): a mean square that a
/// few strays cannot dominate.
double capped_mean_square(const Eigen::VectorXd& x, double cap) {
  double sum = 0;
  int n = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!std::isnan(x(i))) sum += std::min(x(i) * x(i), cap), ++n;
  return n ? sum / n : std::nan("");
}

/// How many of x are not NaN (the samples a distance could place).
Eigen::Index known(const Eigen::VectorXd& x) { return Eigen::Index((x.array() == x.array()).count()); }

/// How far moved points lie off a surface: |p − foot| (NaN outside the support).
Eigen::VectorXd off_surface(const SurfaceNearest& surface, const Eigen::Matrix3Xd& p) {
  const NearestOnSurface f = surface(p);
  return (p - f.points).colwise().norm().transpose();
}

/// The directions in which a claimed twist's own parameters may be corrected while it stays of its
/// kind (normalised coordinates, |ω| = 1 or, for a translation, |v| = 1): a rotation's axis
/// direction and point (4), a screw's also its pitch (5), a translation's direction (2). A rotation
/// never gains a pitch here, so a thread's screw cannot pass for a rotation by the correction.
std::vector<Vector6<double>> parameter_directions(const Vector6<double>& s, bool screw) {
  const Eigen::Vector3d w = s.head<3>(), v = s.tail<3>();
  auto twist = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (Vector6<double>() << a, b).finished(); };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  if (w.norm() < 1e-9) {
    const auto [e1, e2] = perpendicular_basis(Eigen::Vector3d(v.normalized()));
    return {twist(zero, e1), twist(zero, e2)};
  }
  const Eigen::Vector3d d = w / w.norm(), u = d.cross(v) / w.norm();  // the axis point nearest the origin
  const double h = screw ? d.dot(v) / w.norm() : 0;
  const auto [e1, e2] = perpendicular_basis(d);
  std::vector<Vector6<double>> out;
  for (const Eigen::Vector3d& e : {e1, e2}) out.push_back(twist(e, u.cross(e) + h * e));  // tilt the axis
  for (const Eigen::Vector3d& e : {e1, e2}) out.push_back(twist(zero, e.cross(d)));       // shift it
  if (screw) out.push_back(twist(zero, d));                                               // the pitch
  return out;
}

/// The floor comparison of one claimed motion, allowing for the error of its fitted parameters:
/// the twist sn (normalised coordinates) is first corrected along parameter_directions by
/// Gauss–Newton on the moved points' offsets along the surface's normals, jointly over the steps
/// θ (one corrected twist, not one per step); then the least capped mean square distance over the
/// steps. Noisy data fits an axis a little off, and a step wide enough to see a near-symmetry
/// moves a thin coil or a far edge off itself by that error alone; the correction stays inside the
/// claimed kind, so it removes the error and not the deviation. A step where fewer than `needed`
/// points stay inside the support is not judged; 0 when none is.
double corrected_floor_ratio(const Frame& frame, const Twist<double>& sn, bool screw, const std::vector<double>& thetas, const Eigen::Matrix3Xd& pts,
                             const SurfaceNearest& surface, Eigen::Index needed, double cap) {
  Vector6<double> x = sn.coeffs;
  x /= x.head<3>().norm() > 1e-9 ? x.head<3>().norm() : x.tail<3>().norm();
  const std::vector<Vector6<double>> dirs = parameter_directions(x, screw);
  const auto m = Eigen::Index(dirs.size());
  auto moved = [&](const Vector6<double>& t, double theta) {
    const SE3<double> g = exp(frame.to_input(Twist<double>(t)) * theta);
    return Eigen::Matrix3Xd((g.R * pts).colwise() + g.t);
  };
  // Whether each point's path stays on the sampled surface (its quarter, half and three-quarter
  // positions inside the support): one that leaves it over an open edge may land beside another
  // sheet of the surface (the next turn of a coil), far from where a true symmetry would put it,
  // and says nothing of the motion.
  auto stays_on = [&](const Vector6<double>& t, double theta) {
    Eigen::Array<bool, Eigen::Dynamic, 1> on = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(pts.cols(), true);
    for (const double share : {0.25, 0.5, 0.75}) on = on && off_surface(surface, moved(t, share * theta)).array().isFinite();
    return on;
  };
  // The paths of the claimed motion: the correction moves them by far less than a plane's width.
  std::vector<Eigen::Array<bool, Eigen::Dynamic, 1>> on;
  for (const double theta : thetas) on.push_back(stays_on(x, theta));
  constexpr double eps = 1e-5;  // normalised units: far above rounding, far below any correction
  for (int iteration = 0; iteration < 3; ++iteration) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(m);
    for (std::size_t step = 0; step < thetas.size(); ++step) {
      const double theta = thetas[step];
      const Eigen::Matrix3Xd p = moved(x, theta);
      const NearestOnSurface f = surface(p);
      std::vector<Eigen::Matrix3Xd> dp;
      for (const auto& dir : dirs) dp.push_back((moved(x + eps * dir, theta) - p) / eps);
      for (Eigen::Index i = 0; i < p.cols(); ++i) {
        if (!on[step](i) || !f.normals.col(i).allFinite()) continue;
        const Eigen::Vector3d n = f.normals.col(i);
        const double r = n.dot(p.col(i) - f.points.col(i));
        if (r * r > cap) continue;  // a stray, or a point the motion truly moved away: no pull
        Eigen::VectorXd J(m);
        for (Eigen::Index k = 0; k < m; ++k) J(k) = n.dot(dp[std::size_t(k)].col(i));
        H.noalias() += J * J.transpose();
        g.noalias() += r * J;
      }
    }
    if (!(H.trace() > 0)) break;
    const Eigen::VectorXd step = (H + 1e-9 * H.trace() * Eigen::MatrixXd::Identity(m, m)).ldlt().solve(-g);
    for (Eigen::Index k = 0; k < m; ++k) x += step(k) * dirs[std::size_t(k)];
    if (step.norm() < 1e-6) break;
  }
  // The least over the steps judged: a part's deviation from the motion shows at every wide step
  // (none of them maps a discrete symmetry onto itself), a fluctuation of the comparison seldom at all.
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t step = 0; step < thetas.size(); ++step) {
    const Eigen::VectorXd off = off_surface(surface, moved(x, thetas[step]));
    const Eigen::VectorXd d = on[step].select(off, std::nan(""));
    if (known(d) >= needed) least = std::min(least, capped_mean_square(d, cap));
  }
  return std::isfinite(least) ? least : 0.0;
}

/// How much thinner (in mean square) the best screw's profile must be than the rotation's for
/// rotation_by_profile to claim it when the regression refuses the rotation.
constexpr double kPitchEvidence = 0.03;

/// Issue #37: what the positions say of a claimed rotation (alone, or with the slide of a claimed
/// cylinder) on a noisy cloud: the screw it stands for, when the profile tells them apart, or no
/// motion, when the surface changes as it turns.
/// A thread's pitch is a small share of its size, so the moment matrix of a sparse noisy cloud
/// sees the screw's advance only faintly (estimated normals blur the flanks) and the simpler
/// rotation wins; the 3-D floor cannot help, its planes being as wide as the thread's pitch. The
/// profile can (profile.hpp): turned without its advance a thread fills the band between root and
/// crest. The pitches tried are the weakest motion's, whose estimate the blur biases low (to a
/// quarter of the truth at 10 000 points and σ = 1 %), times 2^(k/8) for k = −8…24; the best
/// replaces the rotation when its profile is thinner by `profile_margin` and the moment matrix
/// allows it within the tolerance. At σ = 2 % the thickness no longer tells (the V's fundamental
/// survives the noise along the axis by 0.30: a few percent of the variance), but the offsets'
/// dependence on the angle does, pooled over every sample (profile_coherence): scoring over
/// `profile_coherence` (ProfileCoherence::score), or following a helix scoring over
/// `profile_helix`, the rotation is refused, for the helix's screw about the refit axis (or the
/// thinnest screw's) when that shows no such dependence and the moment matrix allows it, else for
/// no motion. Nullopt: the rotation stands; `sphere` is then the profile against its best circle
/// (ProfileCoherence::sphere), when the offsets were measured.
std::optional<Symmetry> rotation_by_profile(const Classification& c, const MomentMatrix& moments, const SurfaceSamples& samples,
                                            const AnalysisOptions& opt, ProfileSphere& sphere) {
  const Symmetry& sym = c.symmetry;
  const double noise = samples.position_noise;
  if ((sym.pair != LowerPair::revolute && sym.pair != LowerPair::cylindrical) || !(noise > 0) || c.weak_motions.empty()) return std::nullopt;
  const double across = 3 * noise, along = 0.5 * noise;
  // The screws about the weakest motion's own axis: the rotation's refit moves it, and a tilt of
  // a degree smears a thread of radius 27 σ by half its noise (one of the evaluation's threads at
  // 10 000 points and 1 % stayed a rotation about the refitted axis). Its direction is turned to
  // the rotation's, which keeps the pitch; its point is taken nearest the centroid, as the
  // classification's are.
  const Screw<double> weakest = screw_of_twist(c.weak_motions[0].twist);
  // A claimed cylinder allows every screw about its axis already: only its rotation is judged (by
  // the angle, below), never replaced by a screw.
  const bool measurable = sym.pair == LowerPair::revolute && !weakest.translation &&
                          std::abs(weakest.direction.dot(sym.axis_direction)) >= std::cos(5 * M_PI / 180) && 4 * std::abs(weakest.pitch) > across;
  const double fitted = weakest.pitch;
  const Eigen::Vector3d screw_axis = weakest.direction.dot(sym.axis_direction) < 0 ? Eigen::Vector3d(-weakest.direction) : weakest.direction;
  const Eigen::Vector3d screw_point = weakest.point + screw_axis * screw_axis.dot(moments.frame.centroid - weakest.point);
  const auto as_helical = [&](const Twist<double>& screw, const Eigen::Vector3d& axis, const Eigen::Vector3d& point, double pitch, double rms,
                              const char* why) {
    Symmetry helical = sym;
    helical.pair = LowerPair::helical;
    helical.pitch = pitch;
    helical.axis_direction = axis;
    helical.axis_point = point;
    helical.twists = {screw};
    helical.twist_rms_angle = {rms};
    helical.residual = rms;
    helical.reason = why;
    return helical;
  };
  double best_pitch = 0, pitch_gain = 0;  // the best screw's pitch, and how much thinner its profile is than the rotation's
  if (measurable && opt.check.profile_margin > 0) {
    // The dip is narrow (a pitch 10 % off spreads a thread's profile again): every sixteenth of an
    // octave from an eighth of the weakest motion's pitch to 8 times it (the blur biases the
    // estimate low at 10 000 points and σ = 1 %, high at 40 000 and 2 %: 2.8 × in one case) is
    // scanned on a quarter of the queries, and about the best, within an eighth of an octave,
    // every sixty-fourth on 1 000 of them.
    auto thickness = [&](double octaves, std::size_t queries) {
      return profile_thickness(samples, screw_axis, screw_point, fitted * std::pow(2.0, octaves), across, along, queries).mean_square;
    };
    double best_octaves = 0;
    double scanned = std::numeric_limits<double>::infinity();
    for (int k = -48; k <= 48; ++k)
      if (const double e = thickness(k / 16.0, 250); e < scanned) scanned = e, best_octaves = k / 16.0;
    // The rotation's profile about the screws' own axis, so that the two differ by the pitch alone.
    const double turned = std::isfinite(scanned) ? profile_thickness(samples, screw_axis, screw_point, 0, across, along).mean_square : 0;
    if (turned > 0) {
      double best = std::numeric_limits<double>::infinity();
      for (int step = -8; step <= 8; ++step)
        if (const double e = thickness(best_octaves + step / 64.0, 1000); e < best)
          best = e, best_pitch = fitted * std::pow(2.0, best_octaves + step / 64.0);
      pitch_gain = 1 - best / turned;
      if (best < (1 - opt.check.profile_margin) * turned) {
        const Twist<double> screw = Twist<double>::screw(screw_axis, screw_point, best_pitch);
        if (const double rms = twist_rms_angle(screw, moments, opt.classify); rms < c.tolerance) {
          char why[240];
          std::snprintf(why, sizeof why,
                        "the moment matrix could not tell this screw from a rotation; its profile is %.2f x thinner than the rotation's "
                        "(%.3g against %.3g RMS, position noise %.3g)",
                        std::sqrt(turned / best), std::sqrt(best), std::sqrt(turned), noise);
          return as_helical(screw, screw_axis, screw_point, best_pitch, rms, why);
        }
      }
    }
  }
  // The regression assumes independent noise: a depth camera's, correlated over its pixels, makes
  // neighbouring offsets alike at any angle (the pipeline turns it off for a depth camera's
  // fitted normals too, whose structured_noise is 1).
  if (!(opt.check.profile_coherence > 0) || samples.structured_noise > 1) return std::nullopt;
  const ProfileCoherence turning = profile_coherence(samples, sym.axis_direction, sym.axis_point, 0, across, along);
  // A revolute's thread shows as a helix in its offsets (ProfileCoherence::helix_z) more sharply
  // than as their dependence on the angle in general: a look-elsewhere over its pitches, so its
  // own threshold.
  const bool helix = sym.pair == LowerPair::revolute && opt.check.profile_helix > 0 && turning.helix_z > opt.check.profile_helix;
  // Significant and not negligible: exact samples on a lattice (a barrel of 300 × 30 points) show
  // a dependence on the angle far under any noise, from where the lattice puts them.
  if (!((turning.score() > opt.check.profile_coherence && turning.rms > 0.1 * noise) || helix)) {
    sphere = turning.sphere;
    return std::nullopt;
  }
  // A screw replaces the rotation when it has earned its pitch and shows no dependence on the angle
  // itself: from the helix in the rotation's offsets, or a profile thinner than the rotation's by
  // more than the thickness's own error (about 1 % of the mean square at 1 000 queries). Where
  // neither is (a thread at 2 % and 40 000 points whose thickness is flat over pitches 0.2–1.1 ×
  // the truth, before the helix was measured), the best pitch is the noise's, and the regression
  // under a wrong pitch mixes the turns' phases, so it would pass it.
  struct Candidate {
    Eigen::Vector3d axis, point;
    double pitch;
    const char* evidence;
  };
  std::vector<Candidate> candidates;
  // The helix's screw about the axis the offsets refit (ProfileCoherence::axis_direction): a
  // screw's profile spreads with the axis's error faster than a rotation's (a thread's flanks
  // turn the error along the axis into offsets), and the normals' axis is 0.5–1.8° off for the
  // evaluation's threads at σ = 2 %, the refit one 0.1–0.8°.
  if (helix) candidates.push_back({turning.axis_direction, turning.axis_point, turning.helix_pitch, "a helix"});
  if (best_pitch != 0 && pitch_gain > kPitchEvidence) candidates.push_back({screw_axis, screw_point, best_pitch, "a thinner profile"});
  std::string refused_screws;  // why each candidate screw was not claimed
  for (const Candidate& k : candidates) {
    const ProfileCoherence screwing = profile_coherence(samples, k.axis, k.point, k.pitch, across, along);
    const Twist<double> screw = Twist<double>::screw(k.axis, k.point, k.pitch);
    const double rms = twist_rms_angle(screw, moments, opt.classify);
    if (!(screwing.score() <= opt.check.profile_coherence && rms < c.tolerance)) {
      char refused[200];
      std::snprintf(refused, sizeof refused, "; the screw of pitch %.4g from %s: offsets' score %.1f, moment matrix %.3g rad against %.3g", k.pitch,
                    k.evidence, screwing.score(), rms, c.tolerance);
      refused_screws += refused;
    } else {
      char why[400];
      std::snprintf(why, sizeof why,
                    "the moment matrix could not tell this screw from a rotation; under the rotation the points' offsets from the "
                    "profile depend on their angle about the axis (standard score %.1f, %.1f %% of their variance; as a helix of this "
                    "pitch %.1f), under the screw not (%.1f); the pitch from %s",
                    turning.score(), 100 * turning.share, turning.helix_z, screwing.score(), k.evidence);
      return as_helical(screw, k.axis, k.point, k.pitch, rms, why);
    }
  }
  char turns[300];
  std::snprintf(turns, sizeof turns,
                "the moment matrix allows a rotation, but the points' offsets from its profile depend on their angle about the axis "
                "(standard score %.1f against %.1f, %.1f %% of their variance; as a helix %.1f against %.1f): the surface changes as "
                "it turns, by more than the noise hides",
                turning.score(), opt.check.profile_coherence, 100 * turning.share, turning.helix_z, opt.check.profile_helix);
  const std::string why = turns + refused_screws;
  // A claimed cylinder keeps its slide, which the angle says nothing of: a shaft with six shallow
  // lobes (a quarter of the noise deep at 2 %) stays an extrusion; the finite-motion check judges
  // the slide next.
  if (sym.pair == LowerPair::cylindrical) {
    Symmetry prismatic;
    prismatic.pair = LowerPair::prismatic;
    prismatic.direction = sym.axis_direction;
    prismatic.twists = {Twist<double>(Eigen::Vector3d::Zero(), sym.axis_direction)};
    prismatic.twist_rms_angle = {twist_rms_angle(prismatic.twists[0], moments, opt.classify)};
    prismatic.residual = prismatic.twist_rms_angle[0];
    prismatic.margin = sym.margin;
    prismatic.reason = why + "; the slide along the axis stands";
    return prismatic;
  }
  Symmetry none;
  none.reason = why;
  return none;
}

/// The sphere a rotation's profile `p` shows (CheckOptions::profile_sphere), as the spherical
/// symmetry about its centre on the axis, with the rotation's own twist first; nullopt when the
/// profile is no circle about a centre on the axis within its noise, or was not measured.
std::optional<Symmetry> sphere_of_revolution(const Classification& c, const MomentMatrix& moments, const ProfileSphere& p,
                                             const AnalysisOptions& opt) {
  const Symmetry& sym = c.symmetry;
  if (sym.pair != LowerPair::revolute || !(opt.check.profile_sphere > 0)) return std::nullopt;
  constexpr double kCurvatureEvidence = 1.5;  // the plane's mean square over the circle's
  if (!(p.circle <= (1 + opt.check.profile_sphere) * p.local) || !(p.plane > kCurvatureEvidence * p.circle) || !(p.radius > 0)) return std::nullopt;
  Symmetry sphere;
  sphere.pair = LowerPair::spherical;
  sphere.center = sym.axis_point + p.centre * sym.axis_direction;
  sphere.radius = p.radius;
  const auto [e1, e2] = perpendicular_basis(sym.axis_direction);
  sphere.twists = {sym.twists.at(0)};
  for (const Eigen::Vector3d& e : {e1, e2}) sphere.twists.push_back(Twist<double>::screw(e, sphere.center, 0.0));
  for (const Twist<double>& t : sphere.twists) sphere.twist_rms_angle.push_back(twist_rms_angle(t, moments, opt.classify));
  sphere.residual = *std::max_element(sphere.twist_rms_angle.begin(), sphere.twist_rms_angle.end());
  sphere.margin = sym.margin;
  char why[400];
  std::snprintf(why, sizeof why,
                "the moment matrix allows the rotation about the axis and resists the turns across it by %.3g and %.3g rad against "
                "%.3g, but the profile is a circle about a centre on the axis: its mean square about the circle is %.3f x its strips' "
                "own, about the best plane across the axis %.2f x the circle's",
                sphere.twist_rms_angle[1], sphere.twist_rms_angle[2], c.tolerance, p.circle / p.local, p.plane / p.circle);
  sphere.reason = why;
  return sphere;
}

double quantile(Eigen::VectorXd v, double q) {
  if (v.size() == 0) return 0;
  const auto k = Eigen::Index(std::clamp(q * double(v.size() - 1), 0.0, double(v.size() - 1)));
  std::nth_element(v.data(), v.data() + k, v.data() + v.size());
  return v(k);
}

}  // namespace

namespace {

Analysis analyze_claims(const MomentMatrix& moments, const SurfaceSamples& samples, const SurfaceDistance& distance, const AnalysisOptions& opt,
                        const FloorSurface& floor_surface) {
  Analysis out;
  out.moments = moments;
  out.classification = classify(moments, opt.classify);
  Symmetry& sym = out.classification.symmetry;
  const double sigma = out.classification.noise_rms_angle;
  const auto insufficient = [&](const char* why) {
    Symmetry none;
    none.pair = LowerPair::insufficient;
    none.reason = why;
    sym = none;
  };
  if (sym.pair != LowerPair::insufficient && sigma > opt.max_normal_noise) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "the normals scatter by %.2f rad (%.0f°) about the surface they estimate, above %.2f: too noisy, "
                  "or the points do not lie on a surface",
                  sigma, sigma * 180 / M_PI, opt.max_normal_noise);
    insufficient(why);
    return out;
  }
  if (sym.pair == LowerPair::cylindrical && sigma > opt.max_cylinder_normal_noise) {
    char why[300];
    std::snprintf(why, sizeof why,
                  "the moment matrix allows a cylinder, but the normals scatter by %.2f rad (%.0f°), above %.2f: a thread's flanks or a "
                  "shaft's grooves, which resist its slide and turn, would be as blurred",
                  sigma, sigma * 180 / M_PI, opt.max_cylinder_normal_noise);
    out.demoted_from = to_string(sym.pair);
    insufficient(why);
    return out;
  }
  if (!opt.check.enabled || !distance || sym.dof() == 0 || samples.size() == 0) return out;
  ProfileSphere profile;  // of a rotation that stands by its profile
  if (floor_surface)
    if (std::optional<Symmetry> judged = rotation_by_profile(out.classification, moments, samples, opt, profile)) {
      if (judged->dof() < sym.dof()) out.demoted_from = to_string(sym.pair);
      sym = *judged;
      if (sym.dof() == 0) return out;
    }

  out.checked = true;
  const double L = moments.frame.scale;
  const Eigen::Matrix3Xd pts = samples.thinned(opt.check.max_points).points;
  const double noise = std::max(opt.check.position_noise, samples.position_noise);
  const double threshold = opt.check.threshold + 4 * noise / L;
  // The noise floor: the unmoved centres' own squared distances, capped at nine times their mean
  // square. Only turns are compared with it (below), so a claim of slides alone does not build it.
  double floor = 0, cap = 0;
  Eigen::Matrix3Xd denoised;
  const bool turns = std::any_of(sym.twists.begin(), sym.twists.end(), [](const Twist<double>& s) { return s.omega().norm() > 0; });
  if (floor_surface && turns) {
    denoised = floor_surface.points();
    const Eigen::VectorXd own = off_surface(floor_surface.nearest, denoised);
    cap = 9 * capped_mean_square(own, std::numeric_limits<double>::infinity());
    floor = capped_mean_square(own, cap);
    if (!(floor > 0)) floor = 0;
  }
  auto needed_of = [](const Eigen::Matrix3Xd& p) { return Eigen::Index(std::max(8.0, 0.25 * double(p.cols()))); };
  const Eigen::Index needed = needed_of(pts);
  // The moved samples' distances with the ones that left the support as NaN; empty when too few stayed.
  auto moved = [&](const Twist<double>& s, double theta) {
    const SE3<double> g = exp(s * theta);
    Eigen::VectorXd d = distance((g.R * pts).colwise() + g.t);
    return known(d) < needed ? Eigen::VectorXd() : d;
  };
  auto check = [&](const Twist<double>& s, bool screw) {
    MotionCheck mc;
    mc.twist = s;
    // The RMS speed of the unit twist over the surface, to turn displacements into θ.
    const Twist<double> sn = moments.frame.to_normalised(s);
    const double speed = L * std::sqrt(sn.coeffs.dot(moments.D * sn.coeffs));
    // A moved sample the distance reports as NaN left the sampled support (an open scan, one view of
    // a part): it can neither confirm nor refute the motion. A step is judged when enough samples
    // stay inside; when none is (a small patch and large steps), the steps shrink.
    for (double shrink : {1.0, 0.25, 0.0625}) {
      for (double disp : opt.check.displacements) {
        const double theta = shrink * disp * L / speed;
        const Eigen::VectorXd d = moved(s, theta);
        if (d.size() == 0) continue;
        Eigen::VectorXd inside(d.size());
        Eigen::Index k = 0;
        for (Eigen::Index i = 0; i < d.size(); ++i)
          if (!std::isnan(d(i))) inside(k++) = std::abs(d(i));
        mc.steps.push_back(theta);
        mc.inside = std::min(mc.inside, double(k) / double(d.size()));
        mc.distance = std::max(mc.distance, quantile(inside.head(k), 0.9) / L);
      }
      if (!mc.steps.empty()) break;
    }
    if (mc.steps.empty()) mc.inside = 0;
    mc.passed = mc.distance <= threshold;
    // Rotations and screws only: the false motions noise lets through are turns (a blob or a
    // hexagon taken for a surface of revolution), and a slide of an open patch carries its edge
    // across the whole patch, which the comparison reads as deviation.
    if (floor > 0 && s.omega().norm() > 0) {
      std::vector<double> thetas;
      for (double disp : opt.check.floor_displacements) thetas.push_back(disp * L / speed);
      double moved_square = corrected_floor_ratio(moments.frame, sn, screw, thetas, denoised, floor_surface.nearest, needed_of(denoised), cap);
      if (!screw && opt.check.floor_turn > 0)
        moved_square = std::max(moved_square, corrected_floor_ratio(moments.frame, sn, screw, {opt.check.floor_turn}, denoised, floor_surface.nearest,
                                                                    needed_of(denoised), cap));
      mc.floor_ratio = moved_square / floor;
      // Deviations under a fifth of the fixed threshold do not count: on clean samples the floor is
      // the planes' sagitta alone, and a turn that moves a lattice of points off its own lattice
      // changes that by a ratio, not by any distance that matters.
      const double allowance = std::pow(0.2 * opt.check.threshold * L, 2);
      if (moved_square > (1 + opt.check.floor_margin) * floor + allowance) mc.passed = false;
    }
    return mc;
  };
  for (const Twist<double>& s : sym.twists) out.checks.push_back(check(s, sym.pair == LowerPair::helical));
  const bool all = std::all_of(out.checks.begin(), out.checks.end(), [](const MotionCheck& c) { return c.passed; });
  if (all) {
    // A rotation inside a sphere, weighed against the sphere by the positions; the turns across
    // the axis are checked as any claimed motion is, and the rotation stands if either fails.
    // (The profile is measured only with a floor: rotation_by_profile's.)
    if (std::optional<Symmetry> sphere = sphere_of_revolution(out.classification, moments, profile, opt)) {
      std::vector<MotionCheck> across;
      for (std::size_t k = 1; k < sphere->twists.size(); ++k) across.push_back(check(sphere->twists[k], false));
      if (std::all_of(across.begin(), across.end(), [](const MotionCheck& c) { return c.passed; })) {
        sym = *sphere;
        out.checks.insert(out.checks.end(), across.begin(), across.end());
      }
    }
    return out;
  }

  out.demoted_from = to_string(sym.pair);
  // A rotation about an axis far from the part moves it nearly as a slide does: a sparse extrusion
  // whose profile is almost straight, or a flat patch, fits a huge circle as well as a line. When
  // the turn fails, the slide it stands for (its velocity at the centroid) is checked in its place:
  // the simpler motion, preferred when the data cannot tell the two apart.
  const double far = opt.check.slide_beyond * L;
  if (sym.pair == LowerPair::revolute && (sym.axis_point - moments.frame.centroid).norm() > far) {
    const Twist<double>& turn = sym.twists[0];
    const Eigen::Vector3d velocity = turn.omega().cross(moments.frame.centroid) + turn.v();
    const Twist<double> slide(Eigen::Vector3d::Zero(), Eigen::Vector3d(velocity.normalized()));
    if (const MotionCheck mc = check(slide, false); mc.passed) {
      Symmetry prismatic;
      prismatic.pair = LowerPair::prismatic;
      prismatic.direction = slide.v();
      prismatic.twists = {slide};
      prismatic.twist_rms_angle = {twist_rms_angle(slide, moments, opt.classify)};
      prismatic.margin = sym.margin;
      char why[200];
      std::snprintf(why, sizeof why,
                    "the claimed rotation about an axis %.3g RMS radii away failed the finite-motion check; the slide it stands for holds",
                    (sym.axis_point - moments.frame.centroid).norm() / L);
      prismatic.reason = why;
      sym = prismatic;
      out.checks.push_back(mc);
      return out;
    }
  }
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

/// The usable samples' unweighted mean distance from `centre`, or, with a unit `axis`, from the
/// line through it along `axis`; 0 when none is usable.
double mean_distance(const SurfaceSamples& samples, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis = Eigen::Vector3d::Zero()) {
  double sum = 0;
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < samples.points.cols(); ++i) {
    if (!samples.usable(i)) continue;
    const Eigen::Vector3d q = samples.points.col(i) - centre;
    sum += (q - axis * axis.dot(q)).norm();
    ++n;
  }
  return n ? sum / double(n) : 0.0;
}

/// A sphere's centre from the positions as well (issue #37, "a partial sphere's centre from all
/// the evidence"): the normals' centre, which the moment matrix gives, is pulled by the estimated
/// normals' blur on a cap (they tilt towards its axis near the rim); Gauss–Newton on the samples'
/// geometric residuals |p − c| − R, unweighted, from there. The start is kept when the fit does not
/// lower the residual or moves the centre by more than half the radius (a cap too shallow for its
/// positions to fix the centre along its axis).
Eigen::Vector3d sphere_centre_from_positions(const SurfaceSamples& samples, const Eigen::Vector3d& start) {
  std::vector<Eigen::Index> use;
  for (Eigen::Index i = 0; i < samples.points.cols(); ++i)
    if (samples.usable(i)) use.push_back(i);
  if (use.size() < 8) return start;
  auto residual = [&](const Eigen::Vector3d& c, double r) {
    double sum = 0;
    for (const Eigen::Index i : use) sum += std::pow((samples.points.col(i) - c).norm() - r, 2);
    return sum;
  };
  Eigen::Vector3d c = start;
  double r = mean_distance(samples, c);
  const double r0 = r, before = residual(c, r);
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    for (const Eigen::Index i : use) {
      const Eigen::Vector3d q = samples.points.col(i) - c;
      const double d = q.norm();
      if (!(d > 0)) continue;
      Eigen::Vector4d J;
      J << -q / d, -1.0;
      H.noalias() += J * J.transpose();
      g.noalias() += (d - r) * J;
    }
    const Eigen::Vector4d step = H.ldlt().solve(-g);
    if (!step.allFinite()) return start;
    c += step.head<3>(), r += step(3);
    if (step.norm() < 1e-10 * r0) break;
  }
  if (!((c - start).norm() < 0.5 * r0) || !(r > 0) || !(residual(c, r) <= before)) return start;
  return c;
}

/// Issue #37: a noisy cloud's sphere or cylinder radius without the noise's bias. The classifier's
/// radius is the RMS distance from the centre or axis, which position noise σ lengthens to
/// sqrt(R² + 3σ²) for a sphere (2σ² for a cylinder, whose axial component does not count), more
/// under area weights that grow with the distance. The mean distance is less biased: a sample
/// c + R u + ε lies at R + u·ε + (|ε|² − (u·ε)²) / 2R, on average R + σ²/R (σ²/2R for a cylinder),
/// which is subtracted (once, with the measured radius in the denominator: the error left is
/// second order). Unweighted: the area weights of estimated normals correlate with the noise.
void unbiased_radius(Symmetry& sym, const SurfaceSamples& samples) {
  const double sigma = samples.position_noise;
  const bool sphere = sym.pair == LowerPair::spherical, cylinder = sym.pair == LowerPair::cylindrical;
  if (!(sigma > 0) || !(sphere || cylinder)) return;
  if (sphere) sym.center = sphere_centre_from_positions(samples, sym.center);
  const double mean = sphere ? mean_distance(samples, sym.center) : mean_distance(samples, sym.axis_point, sym.axis_direction.normalized());
  if (!(mean > 0)) return;
  const double corrected = mean - (sphere ? 1.0 : 0.5) * sigma * sigma / mean;
  if (corrected > 0) sym.radius = corrected;
}

}  // namespace

Analysis analyze(const MomentMatrix& moments, const SurfaceSamples& samples, const SurfaceDistance& distance, const AnalysisOptions& opt,
                 const FloorSurface& floor_surface) {
  Analysis out = analyze_claims(moments, samples, distance, opt, floor_surface);
  if (floor_surface) unbiased_radius(out.classification.symmetry, samples);
  return out;
}

}  // namespace reuleaux
