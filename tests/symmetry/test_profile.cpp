// The profile under a one-parameter motion (issue #37): a surface the motion keeps collapses onto
// a curve as thick as its noise; one it does not keep spreads. Truth from the generators: the
// noise σ added, the threads' pitch, the analytic surfaces' symmetries.
#include <catch2/catch.hpp>

#include <reuleaux/shapes/shapes.hpp>
#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/symmetry/profile.hpp>

#include "support.hpp"

#include <random>

using namespace reuleaux;

namespace {

/// An open shaft of radius 1 and length 3 whose radius is 1 + depth cos(lobes φ): an extrusion,
/// a cylinder when depth is 0.
shapes::Shape lobed_shaft(double depth, int lobes) {
  shapes::Shape s;
  s.name = "lobed shaft";
  const int around = 360, along = 30;
  s.mesh.vertices.resize(3, around * (along + 1));
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * i / around, r = 1 + depth * std::cos(lobes * a);
      s.mesh.vertices.col(j * around + i) = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), -1.5 + 3.0 * j / along);
    }
  s.mesh.faces.resize(3, 2 * around * along);
  for (int j = 0, f = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      s.mesh.faces.col(f++) = Eigen::Vector3i(a, b, b + around), s.mesh.faces.col(f++) = Eigen::Vector3i(a, b + around, a + around);
    }
  s.truth.pair = depth > 0 ? LowerPair::prismatic : LowerPair::cylindrical;
  s.truth.size = std::sqrt(2 * std::pow(2 * (1 + depth), 2) + 9);
  return s;
}

/// The shape placed by a random motion and scale, sampled with noise σ (a share of its diagonal)
/// and its exact normals.
SurfaceSamples exact_normals(const shapes::Shape& s, int n, double sigma, std::mt19937_64& rng) {
  SurfaceSamples out = shapes::sample(s, std::size_t(n), sigma * s.truth.size, rng);
  out.position_noise = sigma * s.truth.size;
  return out;
}

}  // namespace

TEST_CASE("a profile is as thick as the noise under the part's own motion and spreads under another", "[symmetry][profile]") {
  std::mt19937_64 rng(61);
  test::Rng poses(61);
  for (int trial = 0; trial < 3; ++trial) {
    const double scale = std::pow(10.0, trial - 1);
    const double sigma = 0.002;  // of the diagonal: a thread's depth is 28 σ
    // A V-thread of pitch 0.3 on radius 1 (shapes.cpp): its screw keeps it, the rotation does not.
    const shapes::Shape thread = shapes::place(shapes::make("thread"), test::random_motion(poses), scale);
    const SurfaceSamples t = exact_normals(thread, 20000, sigma, rng);
    const double noise = t.position_noise, across = 3 * noise, along = 0.5 * noise;
    const Eigen::Vector3d d = thread.truth.axis_direction, u = thread.truth.axis_point;
    const ProfileThickness own = profile_thickness(t, d, u, thread.truth.pitch, across, along);
    const ProfileThickness turned = profile_thickness(t, d, u, 0, across, along);
    const ProfileThickness reversed = profile_thickness(t, d, u, -thread.truth.pitch, across, along);
    INFO("trial " << trial << ": noise " << noise << ", own " << std::sqrt(own.mean_square) << ", turned " << std::sqrt(turned.mean_square) << " ("
                  << turned.measured << ")"
                  << ", reversed " << std::sqrt(reversed.mean_square));
    CHECK(own.measured > 0.8);
    // The noise is isotropic, so its component along the normal has the σ added.
    CHECK(std::sqrt(own.mean_square) == Approx(noise).epsilon(0.2));
    // Turned without its advance, or screwed the wrong way, the thread fills the strip, 3 σ either
    // side: a uniform spread of 6 σ has 1.4826 × 1.5 σ = 2.2 σ of robust thickness.
    CHECK(std::sqrt(turned.mean_square) > 1.8 * noise);
    CHECK(std::sqrt(reversed.mean_square) > 1.8 * noise);
    // A pitch under `across` folds the profile within one strip: not measurable; nor is a strip
    // far under the coordinates' rounding, nor one of no width.
    CHECK(std::isnan(profile_thickness(t, d, u, 0.5 * across, across, along).mean_square));
    CHECK(std::isnan(profile_thickness(t, d, u, 0, 1e-12 * noise, 1e-12 * noise).mean_square));
    CHECK(std::isnan(profile_thickness(t, d, u, 0, 0, along).mean_square));

    // A capped cylinder: the rotation keeps it, a screw spreads its caps along the period.
    const shapes::Shape can = shapes::place(shapes::make("capped_cylinder"), test::random_motion(poses), scale);
    const SurfaceSamples c = exact_normals(can, 20000, sigma, rng);
    const double cn = c.position_noise;
    const ProfileThickness spun = profile_thickness(c, can.truth.axis_direction, can.truth.axis_point, 0, 3 * cn, 0.5 * cn);
    const ProfileThickness screwed = profile_thickness(c, can.truth.axis_direction, can.truth.axis_point, 0.2 * can.truth.size, 3 * cn, 0.5 * cn);
    INFO("can: spun " << std::sqrt(spun.mean_square) << " (" << spun.measured << "), screwed " << std::sqrt(screwed.mean_square) << " ("
                      << screwed.measured << ") (noise " << cn << ")");
    CHECK(std::sqrt(spun.mean_square) == Approx(cn).epsilon(0.2));
    CHECK(screwed.mean_square > 1.5 * spun.mean_square);
  }
}

TEST_CASE("a thread in a sparse noisy cloud is a screw, not a rotation, and surfaces of revolution stay revolute", "[symmetry][profile]") {
  // 10 000 points at σ = 1 % of the diagonal, normals estimated: the thread's depth is 5.6 σ, but
  // the normals' neighbourhoods are as wide as half its pitch, so the moment matrix prefers the
  // rotation (its screw's gain is under the significance threshold) and the floor's planes, wider
  // than the pitch, pass it. The profile decides; without it (profile_margin = 0) the same clouds
  // are revolute.
  std::mt19937_64 rng(67);
  test::Rng poses(67);
  int revolute_without_profile = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const shapes::Shape s = shapes::place(shapes::make("thread"), test::random_motion(poses), std::pow(10.0, trial - 1));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 10000, 0.01 * s.truth.size, rng).points);
    const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
    const MomentMatrix m = moment_matrix(cloud);
    const Analysis a = analyze(m, cloud, spatial::sample_distance(cloud), {}, surface.floor);
    const Symmetry& y = a.symmetry();
    INFO("trial " << trial << ": " << to_string(y.pair) << " pitch " << y.pitch << " (truth " << s.truth.pitch << "); " << y.reason);
    CHECK(y.pair == LowerPair::helical);
    CHECK(y.pitch == Approx(s.truth.pitch).epsilon(0.1));
    CHECK(test::line_degrees(y.axis_direction, s.truth.axis_direction) < 2);
    AnalysisOptions no_profile;
    no_profile.check.profile_margin = 0, no_profile.check.profile_coherence = 0;
    if (analyze(m, cloud, spatial::sample_distance(cloud), no_profile, surface.floor).symmetry().pair == LowerPair::revolute)
      ++revolute_without_profile;
  }
  CHECK(revolute_without_profile >= 2);

  // No screw thins the profile of a part the rotation keeps, at any of the heavy noises.
  for (const std::string name : {"torus", "capped_cylinder", "cone", "revolution"})
    for (const double noise : {0.01, 0.02, 0.03}) {
      const shapes::Shape s = shapes::place(shapes::make(name), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
      const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 10000, noise * s.truth.size, rng).points);
      const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
      const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), {}, surface.floor);
      INFO(name << " at " << noise << ": " << to_string(a.symmetry().pair) << "; " << a.symmetry().reason);
      CHECK(a.symmetry().pair != LowerPair::helical);
    }
}

TEST_CASE("a surface's offsets from its profile do not depend on the angle under its own motion, a thread's do under the rotation",
          "[symmetry][profile]") {
  // 40 000 points at σ = 2 % of the diagonal, normals estimated, in random poses and scales. The
  // truth is the generators' axis and pitch. A surface the rotation keeps scores about N(0, 1)
  // under it (the estimated normals' bias adds a little); a thread (depth 2.8 σ, pitch 4 σ) turned
  // without its advance is at its crest on one side where it is at its root half a turn on, which
  // its thickness sees as 6 % of the noise's variance (too little to tell) and the regression on
  // the angle, over every sample, as a score of 30 and more; under its own screw it scores as a
  // surface the motion keeps.
  std::mt19937_64 rng(71);
  test::Rng poses(71);
  for (const std::string name : {"torus", "capped_cylinder", "cone", "revolution", "thread"}) {
    const shapes::Shape s = shapes::place(shapes::make(name), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, 0.02 * s.truth.size, rng).points);
    const double noise = cloud.position_noise, across = 3 * noise, along = 0.5 * noise;
    const Eigen::Vector3d d = s.truth.axis_direction, u = s.truth.axis_point;
    const ProfileCoherence turned = profile_coherence(cloud, d, u, 0, across, along);
    INFO(name << ": under the rotation " << turned.z << " (F " << turned.f << ", " << 100 * turned.share << " % of the variance), shared "
              << turned.shared_z << ", harmonic " << turned.harmonic << " " << turned.harmonic_z);
    REQUIRE(std::isfinite(turned.score()));
    INFO("as a helix " << turned.helix_z << " at pitch " << turned.helix_pitch << " (truth " << s.truth.pitch << ")");
    if (name != "thread") {
      CHECK(turned.z < 5);
      CHECK(turned.score() < 6);
      CHECK(turned.helix_z < 12);  // CheckOptions::profile_helix
      continue;
    }
    CHECK(turned.score() > 15);
    // The helix in the rotation's offsets gives the pitch, its sign the hand: within 1.5 % (the
    // noise along the axis, which would tilt the peak 2.5 % long, undone).
    CHECK(turned.helix_z > 50);
    CHECK(turned.helix_pitch == Approx(s.truth.pitch).epsilon(0.015));
    const ProfileCoherence screwed = profile_coherence(cloud, d, u, s.truth.pitch, across, along);
    INFO("under its screw " << screwed.score());
    CHECK(screwed.score() < 5);
    // The pitch reversed is no screw of it either.
    CHECK(profile_coherence(cloud, d, u, -s.truth.pitch, across, along).score() > 10);
  }
  // An axis 0.3 σ off and tilted by half σ over the size (six times the classification's errors
  // from noisy normals at 2 %, about 0.05 σ) leaves a surface of revolution's score within the
  // noise: the regression takes the axis's shift and tilt first. (It takes only part of a whole σ's
  // shift: the score is then 9.)
  const shapes::Shape s = shapes::place(shapes::make("revolution"), test::random_motion(poses), 1);
  const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, 0.02 * s.truth.size, rng).points);
  const double noise = cloud.position_noise;
  const Eigen::Vector3d d = s.truth.axis_direction, off = d.unitOrthogonal();
  const Eigen::Vector3d tilted = Eigen::AngleAxisd(0.5 * noise / s.truth.size, off.cross(d)) * d;
  const ProfileCoherence moved = profile_coherence(cloud, tilted, s.truth.axis_point + 0.3 * noise * off, 0, 3 * noise, 0.5 * noise);
  INFO("axis moved: " << moved.z << ", score " << moved.score());
  CHECK(moved.score() < 6);
  CHECK(std::isnan(profile_coherence(cloud, d, s.truth.axis_point, 0, 0, 0.5 * noise).z));  // no strip: not measurable
}

TEST_CASE("a thread at 2 % noise is a screw with its pitch, never revolute, and surfaces of revolution stay revolute", "[symmetry][profile]") {
  // The heavy-noise evaluation's false symmetries at σ = 2 % and 3 % were threads called revolute:
  // their thickness under the rotation and under the best screw differ by under 2 %, within its
  // error. The regression on the angle refuses the rotation (issue #37: a false symmetry must cost
  // more than a missed one); the helix in its offsets gives the pitch, and the screw about the
  // axis the offsets refit passes the regression itself. 40 000 and 10 000 points.
  std::mt19937_64 rng(73);
  test::Rng poses(73);
  for (int trial = 0; trial < 4; ++trial) {
    const shapes::Shape s = shapes::place(shapes::make("thread"), test::random_motion(poses), std::pow(10.0, trial - 1));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, trial % 2 ? 10000 : 40000, 0.02 * s.truth.size, rng).points);
    const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
    const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), {}, surface.floor);
    INFO("trial " << trial << ": " << to_string(a.symmetry().pair) << " pitch " << a.symmetry().pitch << " (truth " << s.truth.pitch << "); "
                  << a.symmetry().reason);
    CHECK(a.symmetry().pair == LowerPair::helical);
    CHECK(a.symmetry().pitch == Approx(s.truth.pitch).epsilon(0.04));
    CHECK(test::line_degrees(a.symmetry().axis_direction, s.truth.axis_direction) < 1);
  }
  for (const std::string name : {"torus", "capped_cylinder", "revolution"}) {
    const shapes::Shape s = shapes::place(shapes::make(name), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, 0.02 * s.truth.size, rng).points);
    const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
    const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), {}, surface.floor);
    INFO(name << ": " << to_string(a.symmetry().pair) << "; " << a.symmetry().reason);
    CHECK(a.symmetry().pair == LowerPair::revolute);
  }
}

TEST_CASE("the strip is taken across its own line and deep enough: an open tube scores as noise, a hexagon's sixth harmonic stands out",
          "[symmetry][profile]") {
  // With the exact axis and estimated normals. A strip turned with the query's own normal, whose
  // error its neighbours share, turns every offset with the angle; one as deep as it is long clips
  // the noise's far tail and pulls the line to the query. Before either: the open tube at 3 % and
  // 40 000 points scored 23–32; the hex bolt at 2 % and 10 000 points 3–5 pooled, its sixth
  // harmonic alone 5–7.5.
  std::mt19937_64 rng(79);
  test::Rng poses(79);
  for (int trial = 0; trial < 3; ++trial) {
    const shapes::Shape tube = shapes::place(shapes::make("tube"), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(tube, 40000, 0.03 * tube.truth.size, rng).points);
    const double noise = cloud.position_noise;
    const ProfileCoherence c = profile_coherence(cloud, tube.truth.axis_direction, tube.truth.axis_point, 0, 3 * noise, 0.5 * noise);
    INFO("tube, trial " << trial << ": " << c.z << ", shared " << c.shared_z << ", harmonic " << c.harmonic << " " << c.harmonic_z);
    CHECK(c.score() < 6);
  }
  for (int trial = 0; trial < 3; ++trial) {
    const shapes::Shape bolt = shapes::place(shapes::hex_bolt(48), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(bolt, 10000, 0.02 * bolt.truth.size, rng).points);
    const double noise = cloud.position_noise;
    const ProfileCoherence c = profile_coherence(cloud, bolt.truth.axis_direction, bolt.truth.axis_point, 0, 3 * noise, 0.5 * noise);
    INFO("hex bolt, trial " << trial << ": " << c.z << ", shared " << c.shared_z << ", harmonic " << c.harmonic << " " << c.harmonic_z);
    CHECK(c.harmonic == 6);
    CHECK(c.score() > 12);
  }
}

TEST_CASE("a shaft with shallow lobes, a cylinder to the moment matrix under noise, keeps only its slide", "[symmetry][profile]") {
  // Six lobes a quarter of the noise deep at σ = 2 % (0.02 on a radius of 1): the estimated
  // normals blur them and the moment matrix claims the cylinder; the positions refuse its rotation
  // and the slide stands. Without the test on a cylinder's rotation: cylindrical, a false symmetry;
  // without keeping the slide: none. A plain shaft stays cylindrical.
  std::mt19937_64 rng(83);
  test::Rng poses(83);
  for (const double depth : {0.02, 0.0}) {
    const shapes::Shape s = shapes::place(lobed_shaft(depth, 6), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, 0.02 * s.truth.size, rng).points);
    const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
    const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), {}, surface.floor);
    INFO("depth " << depth << ": " << to_string(a.symmetry().pair) << " (claimed " << to_string(a.classification.symmetry.pair) << "); "
                  << a.symmetry().reason);
    CHECK(a.symmetry().pair == s.truth.pair);
    const Eigen::Vector3d axis = s.mesh.vertices.col(30 * 360) - s.mesh.vertices.col(0);  // along the shaft
    const Eigen::Vector3d found = a.symmetry().pair == LowerPair::prismatic ? a.symmetry().direction : a.symmetry().axis_direction;
    CHECK(std::abs(found.normalized().dot(axis.normalized())) > std::cos(2 * M_PI / 180));
    if (depth > 0) CHECK(a.demoted_from == "cylindrical");
  }
}

TEST_CASE("the offsets give back the axis's own error: a shift and a tilt put on the true axis are undone", "[symmetry][profile]") {
  // The first-order change of a sample's offset with the axis's shift and tilt (profile.cpp, J) is
  // checked against axes moved by known amounts from the generator's: a surface of revolution and
  // a cone (whose profile's normal has both components, where the tilt's lever is n_r z − n_s r)
  // at σ = 1 %, and a thread at 2 %, whose helix takes a share of the tilt unless it is fitted
  // with it. The truth is the generator's axis.
  std::mt19937_64 rng(79);
  test::Rng poses(79);
  for (const std::string name : {"revolution", "cone", "thread"}) {
    const double sigma = name == "thread" ? 0.02 : 0.01;
    const shapes::Shape s = shapes::place(shapes::make(name), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, sigma * s.truth.size, rng).points);
    const double noise = cloud.position_noise;
    const Eigen::Vector3d d = s.truth.axis_direction, across = d.unitOrthogonal();
    for (const double tilt : {0.0, 0.02}) {
      const Eigen::Vector3d claimed = Eigen::AngleAxisd(tilt, across.cross(d)) * d;
      const Eigen::Vector3d point = s.truth.axis_point + 0.3 * noise * across.cross(d);
      const ProfileCoherence c = profile_coherence(cloud, claimed, point, 0, 3 * noise, 0.5 * noise);
      const Eigen::Vector3d off = c.axis_point - s.truth.axis_point;
      const double shift = (off - off.dot(d) * d).norm();
      INFO(name << " claimed " << tilt * 180 / M_PI << "° and 0.3 σ off: refit " << test::line_degrees(c.axis_direction, d) << "° and "
                << shift / noise << " σ off");
      // A cone's tilt is the least determined (a tilt about its apex nearly shifts it).
      CHECK(test::line_degrees(c.axis_direction, d) < (name == "revolution" ? 0.2 : name == "cone" ? 0.5 : 0.6));
      CHECK(shift < 0.1 * noise);
    }
  }
}

TEST_CASE("a noisy cap's profile is a circle about a centre on its axis, other profiles of revolution are not", "[symmetry][profile]") {
  // Truth from the generators: a sphere's and a cap's meridian is a circle of radius 1 about the
  // centre, every other surface of revolution departs from its best circle by far more than the
  // noise. The comparison is with the profile's own strips, so it holds at any noise.
  std::mt19937_64 rng(79);
  for (const double sigma : {0.01, 0.02, 0.03})
    for (const std::string name : {"sphere", "spherical_cap"}) {
      const shapes::Shape s = shapes::make(name);
      const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, sigma * s.truth.size, rng).points);
      const double noise = sigma * s.truth.size;
      const Eigen::Vector3d axis(0.6, 0, 0.8), below = s.truth.center - 0.4 * axis;  // any axis through the centre
      const ProfileSphere p = profile_coherence(cloud, axis, below, 0, 3 * cloud.position_noise, 0.5 * cloud.position_noise).sphere;
      INFO(name << " at " << sigma << ": circle / strips " << p.circle / p.local << ", radius " << p.radius << ", centre " << p.centre);
      CHECK(p.circle < 1.1 * p.local);
      CHECK(p.plane > 1.5 * p.circle);
      CHECK(std::abs(p.radius - s.truth.radius) < 0.5 * noise);
      CHECK(std::abs(p.centre - 0.4) < 0.5 * noise);
    }
  for (const std::string name : {"tube", "capped_cylinder", "cone", "torus", "revolution", "thread"}) {
    const shapes::Shape s = shapes::make(name);
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, 0.02 * s.truth.size, rng).points);
    const ProfileSphere p =
        profile_coherence(cloud, s.truth.axis_direction, s.truth.axis_point, 0, 3 * cloud.position_noise, 0.5 * cloud.position_noise).sphere;
    INFO(name << ": circle / strips " << p.circle / p.local);
    CHECK(p.circle > 1.4 * p.local);
  }
}

TEST_CASE("a spherical cap at 2 % noise is spherical by its positions, a flattened sphere stays a surface of revolution", "[symmetry][profile]") {
  // The heavy-noise evaluation's caps at σ = 2 % were revolute: their estimated normals resist
  // the turns across the axis by 1.1 × the tolerance. A sphere squashed by a fifth along its axis
  // (a spheroid: revolute, its meridian an ellipse) must not become a sphere.
  std::mt19937_64 rng(83);
  test::Rng poses(83);
  shapes::Shape spheroid = shapes::make("sphere");
  spheroid.mesh.vertices.row(2) *= 0.8;
  spheroid.truth.pair = LowerPair::revolute;
  spheroid.truth.axis_direction = Eigen::Vector3d::UnitZ();
  spheroid.truth.axis_point = Eigen::Vector3d::Zero();
  for (int trial = 0; trial < 3; ++trial) {
    const shapes::Shape s =
        shapes::place(trial < 2 ? shapes::make("spherical_cap") : spheroid, test::random_motion(poses), std::pow(10.0, trial - 1));
    const double noise = 0.02 * s.truth.size;
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, noise, rng).points);
    const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
    const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), {}, surface.floor);
    INFO("trial " << trial << ": " << to_string(a.symmetry().pair) << "; " << a.symmetry().reason);
    CHECK(a.symmetry().pair == s.truth.pair);
    if (s.truth.pair == LowerPair::spherical) {
      CHECK((a.symmetry().center - s.truth.center).norm() < 2 * noise);
      CHECK(a.symmetry().radius == Approx(s.truth.radius).epsilon(0.02));
    } else {
      CHECK(test::line_degrees(a.symmetry().axis_direction, s.truth.axis_direction) < 2);
    }
  }
}
