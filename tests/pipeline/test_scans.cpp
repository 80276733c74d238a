// Accuracy on real scans and coarse CAD (issue #18): PCA noise at a scan's edges, given noisy
// normals, one-sided vertex normals of coarse open patches, and the finite-motion check on partial
// views, each against truth from the analytic shapes.
#include <catch2/catch.hpp>

#include <reuleaux/geometry/cloud_statistics.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

#include <cmath>

using namespace reuleaux;

namespace {

/// Area-weighted RMS angular error per tangent direction of estimated normals against the truth.
double rms_error(const SurfaceSamples& estimated, const SurfaceSamples& truth) {
  double e = 0, w = 0;
  for (Eigen::Index i = 0, j = 0; i < estimated.points.cols(); ++i) {
    while ((truth.points.col(j) - estimated.points.col(i)).norm() > 0) ++j;  // estimate_normals keeps the order
    const double c = std::abs(truth.normals.col(j).dot(estimated.normals.col(i)));
    e += estimated.areas(i) * (1 - c * c) / 2, w += estimated.areas(i);
  }
  return std::sqrt(e / w);
}

double predicted(const SurfaceSamples& s) { return std::sqrt(s.areas.dot(s.normal_variance) / s.areas.sum()); }

}  // namespace

TEST_CASE("the PCA noise model holds at a scan's edges, where the neighbourhood is a half disk", "[scans][statistics]") {
  // A square plane patch: a fifth of its points lie within a neighbourhood radius of the edge, where
  // the round formula underestimates the tilt (0.18 against 0.23 rad at 2 % noise).
  std::mt19937_64 rng(5);
  const shapes::Shape plane = shapes::make("plane");
  for (const double noise : {0.5, 1.0, 2.0}) {
    const SurfaceSamples truth = shapes::sample(plane, 20000, noise / 100 * plane.truth.size, rng);
    const SurfaceSamples s = spatial::estimate_normals(truth.points);
    INFO("noise " << noise << " %: actual " << rms_error(s, truth) << " rad, predicted " << predicted(s));
    CHECK(predicted(s) == Approx(rms_error(s, truth)).epsilon(0.12));
  }
  // The anisotropic formula reduces to the round one for a round neighbourhood.
  CHECK(pca_normal_variance(Eigen::Vector3d(0.01, 0.2, 0.2), 30) == Approx(pca_normal_variance(0.01 / 0.41, 30)));
  CHECK(pca_normal_variance(Eigen::Vector3d(0.01, 0.05, 0.35), 30) > pca_normal_variance(0.01 / 0.41, 30));
}

TEST_CASE("the normals' error along an open extrusion's axis is what the model predicts, its open ends included", "[scans][statistics]") {
  // The normal of an extrusion is perpendicular to its axis d, so an estimated normal's component
  // along d is its error there. A ball about a noisy point near an open end holds more of the
  // points on its own side of the sheet, tilting the fit across the edge by an amount the PCA model
  // does not predict; the fits about the point's foot on its first plane do not. Before them, at
  // 40 000 points and 2 % noise: 0.143 rad along the axis against 0.117 predicted (now 0.128
  // against 0.114).
  std::mt19937_64 rng(5);
  const shapes::Shape extrusion = shapes::make("extrusion");
  const Eigen::Vector3d d = extrusion.truth.direction.normalized();
  for (const std::size_t points : {std::size_t(10000), std::size_t(40000)}) {
    const SurfaceSamples truth = shapes::sample(extrusion, points, 0.02 * extrusion.truth.size, rng);
    const SurfaceSamples s = spatial::estimate_normals(truth.points);
    double along = 0;
    for (Eigen::Index i = 0; i < s.points.cols(); ++i) along += s.areas(i) * std::pow(s.normals.col(i).dot(d), 2);
    const double actual = std::sqrt(along / s.areas.sum());
    INFO(points << " points: actual " << actual << " rad along the axis, predicted " << predicted(s));
    CHECK(predicted(s) == Approx(actual).epsilon(0.12));
  }
}

TEST_CASE("given noisy normals (a scanner's own PCA) are classified as well as estimated ones", "[scans]") {
  // Normals from a PCA passed in as given: neighbours share their errors, so neighbour agreement alone
  // understates the noise (0/5 planes at 0.5 % and 2 % before); the second opinion of our own PCA
  // recovers it. Exact normals stay exact.
  std::mt19937_64 rng(9);
  for (const char* name : {"plane", "sphere", "tube", "tube_patch", "spherical_cap"}) {
    const shapes::Shape base = shapes::make(name);
    for (const double noise : {0.5, 2.0}) {
      test::Rng pose(std::uint64_t(noise * 10));
      const shapes::Shape s = shapes::place(base, test::random_motion(pose), 3.0);
      const SurfaceSamples raw = shapes::sample(s, 20000, noise / 100 * s.truth.size, rng);
      const pipeline::Part p = pipeline::cloud_part(raw.points, spatial::estimate_normals(raw.points).normals);  // no points dropped here
      REQUIRE(p.normals == pipeline::NormalSource::given);
      const Analysis a = pipeline::analyze_part(p);
      INFO(name << " at " << noise << " %: " << to_string(a.symmetry().pair) << ", noise " << a.classification.noise_rms_angle);
      CHECK(a.symmetry().pair == s.truth.pair);
    }
    const SurfaceSamples exact = shapes::sample(base, 5000, 0, rng);
    const pipeline::Part p = pipeline::cloud_part(exact.points, exact.normals);
    // Exact normals on a curved surface: what is left is the turning between neighbours (spacing ×
    // curvature, about 0.05 at 5 000 points on a unit sphere), which neighbour agreement reads as noise.
    CHECK(predicted(p.samples) < 0.05);
    CHECK(pipeline::analyze_part(p).symmetry().pair == base.truth.pair);
  }
}

TEST_CASE("coarse open patches: vertex normals at the boundary are extrapolated, not one-sided", "[scans][mesh]") {
  // 16 segments per turn: the boundary vertices of a tube patch and a spherical cap averaged the
  // faces on one side only, half a face off (sqrt(λ) 0.04 > the tolerance: prismatic, revolute).
  for (const char* name : {"tube_patch", "spherical_cap", "tube", "capped_cylinder", "cone", "box", "plane"}) {
    const shapes::Shape s = shapes::make(name, {16, 4});
    const pipeline::Part p = pipeline::mesh_part(s.mesh);
    INFO(name);
    CHECK(pipeline::analyze_part(p).symmetry().pair == s.truth.pair);
  }
  // The tube patch's normals against the exact radial direction (the axis is z). It spans 120° in 6
  // facets: a one-sided average is half a facet, 0.175 rad, off at every boundary vertex.
  const pipeline::Part tube = pipeline::mesh_part(shapes::make("tube_patch", {16, 4}).mesh);
  REQUIRE(!boundary_edges(tube.mesh).empty());
  double worst = 0, sum2 = 0;
  for (Eigen::Index f = 0; f < tube.mesh.faces.cols(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d v = tube.mesh.vertices.col(tube.mesh.faces(c, f));
      const Eigen::Vector3d radial = Eigen::Vector3d(v.x(), v.y(), 0).normalized();
      const double err = std::acos(std::min(1.0, std::abs(radial.dot(tube.mesh.corner_normals.col(3 * f + c)))));
      worst = std::max(worst, err), sum2 += err * err;
    }
  const double rms = std::sqrt(sum2 / double(3 * tube.mesh.faces.cols()));
  INFO("worst " << worst << " rad (at the patch's corners), RMS " << rms);
  CHECK(worst < 0.12);
  CHECK(rms < 0.03);
}

TEST_CASE("partial views down to a tenth of the surface: the check passes true symmetries and demotes false ones", "[scans][symmetry]") {
  std::mt19937_64 rng(13);
  // A patch around one point, a tenth of the area: the points within the matching geodesic-ish radius.
  auto patch = [](const SurfaceSamples& s, double fraction) {
    const Eigen::Vector3d seed = s.points.col(0);
    Eigen::VectorXd d = (s.points.colwise() - seed).colwise().norm().transpose();
    Eigen::VectorXd sorted = d;
    std::sort(sorted.data(), sorted.data() + sorted.size());
    const double r = sorted(Eigen::Index(fraction * double(sorted.size() - 1)));
    std::vector<Eigen::Index> keep;
    for (Eigen::Index i = 0; i < d.size(); ++i)
      if (d(i) <= r) keep.push_back(i);
    return s.select(keep);
  };
  for (const char* name : {"sphere", "tube", "cone"}) {
    const shapes::Shape s = shapes::make(name);
    const SurfaceSamples view = patch(shapes::sample(s, 60000, 0.001 * s.truth.size, rng), 0.1);
    const pipeline::Part p = pipeline::cloud_part(view.points);
    const Analysis a = pipeline::analyze_part(p);
    INFO(name << ": " << to_string(a.symmetry().pair) << (a.demoted_from.empty() ? "" : " demoted from " + a.demoted_from));
    // A tenth of a cone around a point is a cone patch: still revolute; of a tube, cylindrical.
    CHECK(a.symmetry().pair == s.truth.pair);
    CHECK(a.checked);
    CHECK(a.demoted_from.empty());
  }
  // False: a tenth of an ellipsoid (1 × 1.3 × 1.6), with a tolerance loose enough that the spectrum
  // claims a sphere; the samples that stay inside the patch refute it (they land 2 % of the patch's
  // radius off; exact positions, so that the check's noise allowance does not hide that).
  const shapes::Shape e = shapes::make("ellipsoid");
  const SurfaceSamples view = patch(shapes::sample(e, 60000, 0, rng), 0.1);
  const pipeline::Part p = pipeline::cloud_part(view.points);
  AnalysisOptions loose;
  loose.classify.tolerance = 0.2;
  const Analysis a = pipeline::analyze_part(p, loose);
  INFO("ellipsoid patch: claimed " << a.demoted_from << ", kept " << to_string(a.symmetry().pair));
  CHECK(!a.demoted_from.empty());
  CHECK(a.symmetry().pair != LowerPair::spherical);
}

TEST_CASE("noisy clouds with clusters of duplicate points keep their normals", "[scans][statistics]") {
  // A plane at 1 % noise (the second, noise-sized fit runs) with 300 copies of one point: the
  // copies' 24 nearest neighbours are copies (no first fit), and their noise-sized ball would have
  // radius 0; they take the cloud's median ball, which holds the plane around them.
  std::mt19937_64 rng(21);
  const shapes::Shape plane = shapes::make("plane");
  SurfaceSamples s = shapes::sample(plane, 20000, 0.01 * plane.truth.size, rng);
  for (Eigen::Index i = 1; i <= 300; ++i) s.points.col(i) = s.points.col(0);
  const SurfaceSamples e = spatial::estimate_normals(s.points);
  REQUIRE(e.size() == 20000);  // the order is the input's: the copies are samples 0 to 300
  // Within 0.1 rad: the 301 copies sit at one noisy point of their own ball, which tilts its fit a
  // little beyond the 0.03 rad the ball is sized for.
  for (Eigen::Index i = 0; i <= 300; ++i) CHECK(std::abs(e.normals.col(i).dot(plane.truth.normal)) > std::cos(0.1));
  CHECK(pipeline::analyze_part(pipeline::cloud_part(s.points)).symmetry().pair == LowerPair::planar);
}

TEST_CASE("stray points in empty space weigh nothing, and the surface keeps its weight", "[scans][statistics]") {
  // An extrusion at 0.2 % noise with 5 % of its points replaced by points drawn uniformly in its
  // bounding box (the evaluation's stray points). A stray far from the surface has a neighbourhood
  // of other strays, as thick as it is wide, and the fit's residual from its plane (against 4× the
  // median) gives it no weight, even when those few neighbours lie nearly in a plane; the slide
  // then stays within the tolerance.
  std::mt19937_64 rng(22);
  const shapes::Shape part = shapes::make("extrusion");
  const double sigma = 0.002 * part.truth.size;
  SurfaceSamples s = shapes::sample(part, 20000, sigma, rng);
  const SurfaceSamples clean = spatial::estimate_normals(s.points);
  const Eigen::Vector3d lo = s.points.rowwise().minCoeff(), hi = s.points.rowwise().maxCoeff();
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Index> strays;
  for (Eigen::Index i = 0; i < s.points.cols(); i += 20) {
    s.points.col(i) = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    strays.push_back(i);
  }
  const SurfaceSamples e = spatial::estimate_normals(s.points);
  REQUIRE(e.size() == s.size());
  // A stray's distance from the surface, from the clean cloud (brute force: nearest clean point).
  double far_weight = 0;
  int far = 0;
  for (const Eigen::Index i : strays) {
    const double d = (clean.points.colwise() - e.points.col(i)).colwise().norm().minCoeff();
    if (d > 10 * sigma) far_weight += e.areas(i), ++far;
  }
  INFO(far << " strays farther than 10 σ carry " << 100 * far_weight / e.areas.sum() << " % of the weight");
  CHECK(far > 500);
  CHECK(far_weight < 1e-3 * e.areas.sum());
  // The surface samples weigh what they weigh without strays, to within the strays' share.
  double surface = 0, surface_clean = 0;
  for (Eigen::Index i = 0; i < e.points.cols(); ++i)
    if (i % 20) surface += e.areas(i), surface_clean += clean.areas(i);
  CHECK(surface == Approx(surface_clean).epsilon(0.1));
  const Classification c = classify(moment_matrix(e));
  INFO("slide sqrt(λ) " << c.corrected_rms_angle(0) << ", tolerance " << c.tolerance);
  CHECK(c.symmetry.pair == LowerPair::prismatic);
  CHECK(c.corrected_rms_angle(0) < 0.75 * c.tolerance);
}

TEST_CASE("a screw's gain over a rotation is judged against the noise's fluctuation, not the widened tolerance", "[scans][symmetry]") {
  // The noise floor σ² is subtracted from a rotation and a screw alike, so the uncertainty of its
  // estimate (which widens the tolerance) cancels in their difference. A thread at 1 % noise (its
  // screw gains ≈ 0.12 σ over the rotation) is then helical, with its pitch; parts without a screw
  // or a sphere at 2 % noise (their fitted pitch or centre gains under 0.08 σ) keep their class.
  std::mt19937_64 rng(23);
  const auto analyse = [&](const std::string& name, double noise) {
    const shapes::Shape s = shapes::make(name);
    const SurfaceSamples raw = shapes::sample(s, 20000, noise / 100 * s.truth.size, rng);
    const SurfaceSamples e = spatial::estimate_normals(raw.points);
    return std::make_pair(s, classify(moment_matrix(e)));
  };
  for (int r = 0; r < 3; ++r) {
    const auto [thread, c] = analyse("thread", 1.0);
    INFO("thread: " << to_string(c.symmetry.pair) << ", pitch " << c.symmetry.pitch << " against " << thread.truth.pitch);
    CHECK(c.symmetry.pair == LowerPair::helical);
    // The pitch comes out low: the noise-sized neighbourhoods (radius ≈ 0.6 of the thread's pitch
    // at 1 % noise) blur the flanks. The sign and the magnitude to within a third.
    CHECK(c.symmetry.pitch * thread.truth.pitch > 0);
    CHECK(std::abs(c.symmetry.pitch - thread.truth.pitch) < std::abs(thread.truth.pitch) / 3);
  }
  for (const std::string name : {"extrusion", "revolution", "plane", "tube"})
    for (int r = 0; r < 2; ++r) {
      const auto [part, c] = analyse(name, 2.0);
      INFO(name << " at 2 %: " << to_string(c.symmetry.pair));
      CHECK(c.symmetry.pair == part.truth.pair);
    }
}

TEST_CASE("points strewn through a volume are not a surface: insufficient, not a false symmetry", "[scans][symmetry]") {
  // 1000 points uniform in a cube: their PCA normals scatter by about 0.43 rad, and with that noise
  // subtracted every motion looked nearly free (the cloud was called revolute). A 2 % noisy spring,
  // the noisiest part of the evaluation (0.25 rad), still gets a class.
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::Matrix3Xd cube(3, 1000);
  for (Eigen::Index i = 0; i < cube.cols(); ++i) cube.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  const Analysis a = pipeline::analyze_part(pipeline::cloud_part(cube));
  INFO(a.symmetry().reason);
  CHECK(a.symmetry().pair == LowerPair::insufficient);
  CHECK(a.symmetry().reason.find("do not lie on a surface") != std::string::npos);
  const shapes::Shape spring = shapes::make("spring");
  const SurfaceSamples noisy = shapes::sample(spring, 20000, 0.02 * spring.truth.size, rng);
  const Analysis b = pipeline::analyze_part(pipeline::cloud_part(noisy.points));
  CHECK(b.symmetry().pair != LowerPair::insufficient);
}
