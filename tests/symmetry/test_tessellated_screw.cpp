// Coarse helices (issue #37): a swept tessellation's own screw gives the surface's pitch, which
// the facets' chords bias in the moment matrix. Truth: the generators' analytic pitch and axis.
#include <catch2/catch.hpp>

#include <reuleaux/shapes/shapes.hpp>
#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/symmetry/tessellated_screw.hpp>

#include "support.hpp"

using namespace reuleaux;

TEST_CASE("a coarse helix's pitch from its tessellation's screw: within 0.5 % at 16 segments per turn, 2 % at 8", "[symmetry][helix]") {
  test::Rng rng(16);
  // The spring and the helicoid are swept (rings along the helix); the thread is not, below.
  for (const std::string name : {"spring", "helicoid"})
    for (const int per_turn : {8, 12, 16, 32}) {
      const double scale = 0.01 * std::pow(10.0, per_turn % 5);
      const shapes::Shape s = shapes::place(shapes::make(name, {per_turn, 24}), test::random_motion(rng), scale);
      Analysis a;
      a.moments = moment_matrix(s.mesh);
      a.classification = classify(a.moments);
      const double before = a.symmetry().pair == LowerPair::helical ? a.symmetry().pitch / s.truth.pitch - 1 : std::nan("");
      INFO(name << " at " << per_turn << " segments per turn: " << to_string(a.symmetry().pair) << ", pitch error before " << 100 * before << " %");
      REQUIRE(take_tessellated_screw(s.mesh, a));
      CHECK(a.symmetry().pair == LowerPair::helical);
      CHECK(std::abs(a.symmetry().pitch / s.truth.pitch - 1) < (per_turn >= 16 ? 0.005 : 0.02));
      CHECK(std::abs(a.symmetry().axis_direction.dot(s.truth.axis_direction)) > std::cos(0.1 * M_PI / 180));
      const Eigen::Vector3d off = a.symmetry().axis_point - s.truth.axis_point;
      CHECK((off - off.dot(s.truth.axis_direction) * s.truth.axis_direction).norm() < 1e-3 * s.truth.size);
    }
}

TEST_CASE("the tessellation's screw: discrete rotations and unswept threads are left alone, a claim a little off is corrected", "[symmetry][helix]") {
  // A hexagonal head on a shank maps onto itself by a 7.5° step of its rings, with no advance: a
  // discrete rotation, not a screw; a tube is revolute (not a claim to refine).
  for (const shapes::Shape& s : {shapes::hex_bolt(48), shapes::make("tube", {16, 4}), shapes::make("capped_cylinder", {16, 4})}) {
    Analysis a;
    a.moments = moment_matrix(s.mesh);
    a.classification = classify(a.moments);
    const LowerPair before = a.symmetry().pair;
    INFO(s.name << ": " << to_string(before));
    CHECK_FALSE(take_tessellated_screw(s.mesh, a));
    CHECK(a.symmetry().pair == before);
  }
  // Started from a claim 0.3° and 2 % off, the step's fit to its vertex pairs finds the spring's own.
  const shapes::Shape spring = shapes::make("spring", {16, 24});
  const Twist<double> off = Twist<double>::screw(Eigen::AngleAxisd(0.3 * M_PI / 180, Eigen::Vector3d::UnitX()) * spring.truth.axis_direction,
                                                 spring.truth.axis_point, 1.02 * spring.truth.pitch);
  const TessellatedScrew t = tessellated_screw(spring.mesh, off);
  REQUIRE(t.found);
  CHECK(t.pitch == Approx(spring.truth.pitch).epsilon(1e-9));
  CHECK(std::abs(t.axis_direction.dot(spring.truth.axis_direction)) > std::cos(1e-6));
  CHECK(t.step_angle == Approx(2 * M_PI / 16).epsilon(1e-9));
  CHECK(t.mapped == 1.0);
  // The thread is meshed on a grid in height and angle whose height step does not divide the
  // thread's advance per step: no screw maps it onto itself, and its claim is left as it was.
  const shapes::Shape thread = shapes::make("thread", {16, 24});
  Analysis a;
  a.moments = moment_matrix(thread.mesh);
  a.classification = classify(a.moments);
  REQUIRE(a.symmetry().pair == LowerPair::helical);
  const double pitch = a.symmetry().pitch;
  CHECK_FALSE(take_tessellated_screw(thread.mesh, a));
  CHECK(a.symmetry().pitch == pitch);
}
