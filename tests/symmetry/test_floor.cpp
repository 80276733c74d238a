// The finite-motion check against the noise floor (issue #37): the averaged surface measures
// heights as the noise they carry says, and a true symmetry's wide turns meet the floor at any
// noise while a part only nearly symmetric does not. Truth from the generators: the noise σ added,
// the analytic surfaces' symmetries, a blob of random bumps that has none.
#include <catch2/catch.hpp>

#include <reuleaux/shapes/shapes.hpp>
#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/symmetry/decision.hpp>

#include "support.hpp"

#include <random>

using namespace reuleaux;

namespace {

/// A square of side 2 in z = 0 with Gaussian noise σ along z, exact normals, equal areas.
SurfaceSamples noisy_square(int n, double sigma, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> N(0, sigma);
  SurfaceSamples s;
  s.points.resize(3, n), s.normals.resize(3, n);
  for (int i = 0; i < n; ++i) s.points.col(i) << U(rng), U(rng), N(rng), s.normals.col(i) << 0, 0, 1;
  s.areas = Eigen::VectorXd::Constant(n, 4.0 / n);
  s.position_noise = sigma;
  return s;
}

}  // namespace

TEST_CASE("the averaged surface measures heights above a noisy plane to a fraction of the noise", "[symmetry][floor]") {
  std::mt19937_64 rng(37);
  const double sigma = 0.02;
  const SurfaceSamples s = noisy_square(40000, sigma, rng);
  const spatial::AveragedSurface surface = spatial::averaged_surface(s);
  // Queries over the middle of the square at known heights: the distance is the height, the
  // noise averaged out of the planes (their centres hold some hundreds of samples each).
  std::uniform_real_distribution<double> U(-0.7, 0.7);
  for (const double h : {0.0, 0.5 * sigma, 2 * sigma, 5 * sigma}) {
    Eigen::Matrix3Xd q(3, 500);
    for (Eigen::Index i = 0; i < q.cols(); ++i) q.col(i) << U(rng), U(rng), h;
    const Eigen::VectorXd d = surface.distance(q);
    INFO("height " << h);
    // A few queries fall where the nearest plane is one the edge test turned away by chance.
    const Eigen::ArrayXd e = (d.array() - h).abs();
    const auto finite = e.isFinite();
    CHECK(finite.count() >= 495);
    // A plane's centre holds about a hundred samples: its height scatters by σ / 10.
    CHECK(std::sqrt(finite.select(e.square(), 0).sum() / double(finite.count())) < 0.15 * sigma);
    CHECK(finite.select(e, 0).maxCoeff() < 0.45 * sigma);
  }
  // A sample is measured without itself: the samples' own mean square distance is their noise
  // variance (the nearest-sample distance would give nearly 0 here).
  const Eigen::VectorXd own = surface.distance(s.thinned(4000).points);
  double sum = 0;
  int n = 0;
  for (Eigen::Index i = 0; i < own.size(); ++i)
    if (std::isfinite(own(i))) sum += own(i) * own(i), ++n;
  CHECK(n > 3000);  // the rest lie beside the edges, outside the planes inside the support
  CHECK(std::sqrt(sum / n) == Approx(sigma).epsilon(0.1));
  // Beyond the square's edge, along it, the surface is unknown.
  Eigen::Matrix3Xd beyond(3, 1);
  beyond << 1.5, 0, 0;
  CHECK(std::isnan(surface.distance(beyond)(0)));
  // The floor's points are the odd samples' plane centres: the noise averaged out of them.
  const Eigen::Matrix3Xd centres = surface.floor.points();
  REQUIRE(centres.cols() > 500);
  CHECK(centres.row(2).cwiseAbs().maxCoeff() < 0.5 * sigma);
}

TEST_CASE("the noise floor: true symmetries meet it at wide turns at 1 and 2 % noise, a bumpy blob does not", "[symmetry][floor]") {
  std::mt19937_64 rng(41);
  for (const std::string name : {"sphere", "torus", "revolution", "capped_cylinder"})
    for (const double noise : {1.0, 2.0}) {
      const shapes::Shape s = shapes::make(name);
      const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, noise / 100 * s.truth.size, rng).points);
      const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
      const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), {}, surface.floor);
      INFO(name << " at " << noise << " %: " << to_string(a.symmetry().pair) << " (from " << a.demoted_from << ")");
      for (const MotionCheck& c : a.checks) {
        INFO("floor ratio " << c.floor_ratio);
        CHECK(c.floor_ratio > 0.6);
        CHECK(c.floor_ratio < 1 + CheckOptions().floor_margin);
      }
      CHECK(a.symmetry().pair == s.truth.pair);
    }
  // Six random bumps on a sphere: no continuous symmetry. At 2 % noise the moment matrix passes a
  // rotation (the bumps' normals hide in the noise's tolerance), which a wide turn moves off the
  // bumps by more than the floor allows. (The profile's dependence on the angle, judged before the
  // floor, refuses it too: turned off here, so that the floor is what is tested.)
  AnalysisOptions floor_only;
  floor_only.check.profile_coherence = 0;
  int claimed = 0;
  for (const std::uint64_t seed : {11, 12, 13, 14})
    for (const double noise : {2.0}) {
      const shapes::Shape s = shapes::blob(seed);
      const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, noise / 100 * s.truth.size, rng).points);
      const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
      const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), floor_only, surface.floor);
      INFO("blob " << seed << " at " << noise << " %: " << to_string(a.symmetry().pair) << " (from " << a.demoted_from << ")");
      CHECK(a.symmetry().pair == LowerPair::none);
      if (a.demoted_from.empty()) continue;
      ++claimed;
      CHECK(std::any_of(a.checks.begin(), a.checks.end(), [](const MotionCheck& c) { return c.floor_ratio > 1 + CheckOptions().floor_margin; }));
    }
  CHECK(claimed >= 2);  // the floor is what turned them down, not the moment matrix
}

TEST_CASE("the noise floor at half a turn: a coil at 3 % noise is not a surface of revolution", "[symmetry][floor]") {
  // A spring (a helical coil: no rotation maps it onto itself) at 3 % noise, 40 000 points,
  // normals estimated, in random poses. The moment matrix claims the rotation about its axis and
  // the small steps of the floor pass it (the coil moves by a fraction of its pitch, within the
  // noise); turned by half a turn it lands between its own turns, which the floor sees. Without the
  // half turn (floor_turn = 0) the rotation passes, so it is the half turn that decides (among the
  // floor's tests; the profile's dependence on the angle, judged before them, is turned off there).
  std::mt19937_64 rng(53);
  test::Rng poses(53);
  int rotation_without_half_turn = 0;
  for (int trial = 0; trial < 2; ++trial) {
    const shapes::Shape s = shapes::place(shapes::make("spring"), test::random_motion(poses), 1.0);
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 40000, 0.03 * s.truth.size, rng).points);
    const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
    const MomentMatrix m = moment_matrix(cloud);
    const Analysis a = analyze(m, cloud, spatial::sample_distance(cloud), {}, surface.floor);
    INFO("trial " << trial << ": " << to_string(a.symmetry().pair) << " (from " << a.demoted_from << ")");
    CHECK(a.symmetry().pair != LowerPair::revolute);
    CHECK(a.symmetry().pair != LowerPair::cylindrical);
    AnalysisOptions no_half_turn;  // nor the profile's dependence on the angle, which refuses the rotation too
    no_half_turn.check.floor_turn = 0, no_half_turn.check.profile_coherence = 0;
    if (analyze(m, cloud, spatial::sample_distance(cloud), no_half_turn, surface.floor).symmetry().pair == LowerPair::revolute)
      ++rotation_without_half_turn;
  }
  CHECK(rotation_without_half_turn >= 1);
}

TEST_CASE("a noisy cloud's sphere and cylinder radii carry no bias from the noise", "[symmetry][floor]") {
  // At σ = 2 % of the diagonal the RMS distance from the centre is sqrt(R² + 3σ²), 1.5 % long on
  // a sphere (more under the area weights); the mean distance less its σ²/R is not. Truth: the
  // generator's radius, in random poses and scales.
  std::mt19937_64 rng(71);
  test::Rng poses(71);
  for (const std::string name : {"sphere", "tube"})
    for (int trial = 0; trial < 2; ++trial) {
      const shapes::Shape s = shapes::place(shapes::make(name), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
      const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 20000, 0.02 * s.truth.size, rng).points);
      const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
      const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), {}, surface.floor);
      INFO(name << " trial " << trial << ": " << to_string(a.symmetry().pair) << ", radius " << a.symmetry().radius << " (truth " << s.truth.radius
                << ")");
      REQUIRE(a.symmetry().pair == s.truth.pair);
      CHECK(a.symmetry().radius == Approx(s.truth.radius).epsilon(0.005));
      // The classification alone, without the samples, keeps the RMS distance: over 1 % long.
      CHECK(classify(moment_matrix(cloud), for_samples(ClassifyOptions{}, cloud)).symmetry.radius > 1.01 * s.truth.radius);
    }
}

TEST_CASE("a spherical cap's centre from its positions as well as its normals", "[symmetry][floor]") {
  // A cap of a unit sphere (shapes.cpp) at σ = 2 % of the diagonal, normals estimated: the
  // normals' centre is pulled along the cap's axis (0.8 % of the size on average), the positions'
  // fit is not. Truth: the generator's centre and radius, in random poses and scales.
  std::mt19937_64 rng(73);
  test::Rng poses(73);
  int spherical = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const shapes::Shape s = shapes::place(shapes::make("spherical_cap"), test::random_motion(poses), std::pow(10.0, poses.uniform(-1, 2)));
    const SurfaceSamples cloud = spatial::estimate_normals(shapes::sample(s, 20000, 0.02 * s.truth.size, rng).points);
    const spatial::AveragedSurface surface = spatial::averaged_surface(cloud);
    const Analysis a = analyze(moment_matrix(cloud), cloud, spatial::sample_distance(cloud), {}, surface.floor);
    INFO("trial " << trial << ": " << to_string(a.symmetry().pair) << ", centre off by "
                  << (a.symmetry().center - s.truth.center).norm() / s.truth.size << " of the size, radius " << a.symmetry().radius << " (truth "
                  << s.truth.radius << ")");
    if (a.symmetry().pair != LowerPair::spherical) continue;
    ++spherical;
    CHECK((a.symmetry().center - s.truth.center).norm() < 0.0025 * s.truth.size);
    CHECK(a.symmetry().radius == Approx(s.truth.radius).epsilon(0.005));
  }
  CHECK(spherical >= 2);
}
