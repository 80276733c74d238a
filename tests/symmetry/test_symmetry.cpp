// The symmetry engine on analytic surfaces whose lower pair and parameters are known in closed
// form, placed by random rigid motions and scales from 1e-3 to 1e3.
#include <catch2/catch.hpp>

#include <reuleaux/lie/describe.hpp>
#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

using namespace reuleaux;
using namespace reuleaux::test;

namespace {

/// max over samples of |n·v(p)| / |v(p)|, from raw input-coordinate samples (not from C).
double worst_normal_velocity(const SurfaceSamples& s, const Twist<double>& t) {
  double worst = 0;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const Vec3 v = t.velocity(s.points.col(i));
    if (v.norm() < 1e-12) continue;
    worst = std::max(worst, std::abs(s.normals.col(i).dot(v)) / v.norm());
  }
  return worst;
}

}  // namespace

TEST_CASE("clean fine meshes: every class right with accurate parameters at every scale", "[symmetry]") {
  Rng rng(31);
  int cases = 0;
  for (const std::string& name : shapes::names()) {
    const shapes::Shape base = shapes::make(name, {192, 32});
    for (double scale : {1e-3, 1.0, 1e3}) {
      const shapes::Shape s = shapes::place(base, random_motion(rng), scale);
      const Classification c = classify(moment_matrix(s.mesh));
      const shapes::Errors e = shapes::compare(s.truth, c.symmetry);
      INFO(name << " at scale " << scale << ": found " << to_string(c.symmetry.pair) << ", spectrum " << c.corrected_rms_angle.transpose());
      CHECK(e.class_ok);
      CHECK(e.axis_deg <= 0.1);
      CHECK(e.offset <= 1e-3);
      CHECK(e.pitch <= 5e-3);
      if (s.truth.radius > 0) CHECK(e.radius <= 1e-2);
      ++cases;
    }
  }
  CHECK(cases == int(shapes::names().size()) * 3);
}

TEST_CASE("symmetry twists annihilate the raw normal-line wrenches", "[symmetry]") {
  Rng rng(32);
  std::mt19937_64 gen(32);
  for (const std::string& name : shapes::names()) {
    const shapes::Shape s = shapes::place(shapes::make(name, {96, 24}), random_motion(rng), rng.uniform(0.5, 2));
    const Classification c = classify(moment_matrix(s.mesh));
    const SurfaceSamples raw = shapes::sample(s, 5000, 0, gen);
    for (const Twist<double>& t : c.symmetry.twists) {
      INFO(name << ": " << describe(t));
      // Tessellation leaves a residual of the order of the chord error of the fine mesh.
      CHECK(worst_normal_velocity(raw, t) < 0.02);
    }
  }
}

TEST_CASE("the tolerance separates a long capped rod from a cylinder", "[symmetry]") {
  // A capped cylinder of length 80 and radius 1: the ends resist sliding only weakly,
  // sqrt(λ) = sqrt(A_ends / A) = sqrt(2π / (2π + 160π)) = 1/9 (unit translation, |v| = 1 everywhere).
  shapes::Shape s = shapes::make("capped_cylinder", {64, 24});
  s.mesh.vertices.row(2) *= 40;
  const Classification c = classify(moment_matrix(s.mesh));
  CHECK(c.symmetry.pair == LowerPair::revolute);
  // The second weakest motion is the slide, with the closed-form sqrt(λ).
  CHECK(c.spectrum.rms_angle()(1) == Approx(1.0 / 9).epsilon(1e-3));
}

TEST_CASE("a screw of small pitch is not taken for a rotation", "[symmetry]") {
  // The thread's flanks tilt away from planes through the axis by the helix angle; a pure
  // rotation is resisted, the screw is not.
  const shapes::Shape s = shapes::make("thread", {128, 24});
  const Classification c = classify(moment_matrix(s.mesh));
  REQUIRE(c.symmetry.pair == LowerPair::helical);
  CHECK(c.symmetry.pitch == Approx(0.3).epsilon(5e-3));
}

TEST_CASE("finite-motion check: true symmetries land on themselves, demotion works", "[symmetry]") {
  Rng rng(33);
  std::mt19937_64 gen(33);
  for (const std::string name : {"torus", "tube", "sphere", "helicoid"}) {
    const shapes::Shape s = shapes::place(shapes::make(name, {96, 24}), random_motion(rng), 2.0);
    const MomentMatrix M = moment_matrix(s.mesh);
    const SurfaceSamples raw = shapes::sample(s, 4000, 0, gen);
    // Independent distance: to the nearest of a dense sample set, point-to-plane.
    const SurfaceSamples dense = shapes::sample(s, 60000, 0, gen);
    const SurfaceDistance dist = [&](const Eigen::Matrix3Xd& q) {
      Eigen::VectorXd d(q.cols());
      for (Eigen::Index i = 0; i < q.cols(); ++i) {
        Eigen::Index j;
        (dense.points.colwise() - q.col(i)).colwise().squaredNorm().minCoeff(&j);
        d(i) = std::abs(dense.normals.col(j).dot(q.col(i) - dense.points.col(j)));
      }
      return d;
    };
    AnalysisOptions opt;
    opt.check.max_points = 300;
    const Analysis a = analyze(M, raw, dist, opt);
    INFO(name);
    CHECK(a.checked);
    CHECK(a.demoted_from.empty());
    for (const MotionCheck& mc : a.checks) CHECK(mc.passed);
    // A distance function of another surface makes the same claim fail and be demoted.
    const SurfaceDistance far = [](const Eigen::Matrix3Xd& q) { return Eigen::VectorXd::Constant(q.cols(), 1.0); };
    const Analysis b = analyze(M, raw, far, opt);
    CHECK(b.demoted_from == to_string(a.symmetry().pair));
    CHECK(b.symmetry().pair == LowerPair::none);
  }
}

TEST_CASE("describe gives the motion in plain words", "[symmetry]") {
  CHECK(describe(Twist<double>::rotation(Vec3::UnitZ(), Vec3(1, 0, 0))) == "rotation about the axis through (1, 0, 0) along (0, 0, 1)");
  CHECK(describe(Twist<double>::translation(Vec3(0, 2, 0))) == "translation along (0, 1, 0)");
  CHECK(describe(Twist<double>::screw(Vec3::UnitX(), Vec3::Zero(), -3)).find("pitch -3 per turn (left-handed)") != std::string::npos);
}

TEST_CASE("lower-pair subgroups: what a found class may be without claiming a motion the truth resists", "[symmetry]") {
  // The continuous subgroups of the Reuleaux pairs (the lecture's lattice): a rotation, a slide and a
  // screw about one axis lie in the cylindrical pair; a rotation in the spherical one; a rotation
  // about the normal and a slide in the planar one.
  using P = LowerPair;
  for (P p : {P::none, P::revolute, P::prismatic, P::helical, P::cylindrical, P::spherical, P::planar}) {
    CHECK(is_subgroup(p, p));
    CHECK(is_subgroup(P::none, p));
    CHECK(is_subgroup(p, P::none) == (p == P::none));  // any symmetry claimed on a part without one is false
  }
  CHECK(is_subgroup(P::revolute, P::cylindrical));
  CHECK(is_subgroup(P::helical, P::cylindrical));
  CHECK(is_subgroup(P::prismatic, P::cylindrical));
  CHECK(is_subgroup(P::revolute, P::spherical));
  CHECK_FALSE(is_subgroup(P::prismatic, P::spherical));
  CHECK(is_subgroup(P::prismatic, P::planar));
  CHECK_FALSE(is_subgroup(P::helical, P::planar));
  CHECK_FALSE(is_subgroup(P::revolute, P::helical));  // a screw's group holds no rotation
  CHECK_FALSE(is_subgroup(P::cylindrical, P::revolute));
  // Every subgroup has fewer degrees of freedom, or is the group itself.
  for (P a : {P::revolute, P::prismatic, P::helical, P::cylindrical, P::spherical, P::planar})
    for (P b : {P::revolute, P::prismatic, P::helical, P::cylindrical, P::spherical, P::planar})
      if (a != b && is_subgroup(a, b)) CHECK(degrees_of_freedom(a) < degrees_of_freedom(b));
}
