// Frictionless grasps: the simplex certificate and ε against independent geometric facts, and
// synthesis on parts with and without symmetry.
#include <catch2/catch.hpp>

#include <reuleaux/grasp.hpp>
#include <reuleaux/io/part.hpp>
#include <reuleaux/mesh.hpp>
#include <reuleaux/shapes.hpp>

#include "support.hpp"

using namespace reuleaux;
using namespace reuleaux::test;

TEST_CASE("epsilon is the inradius of the wrench simplex about the origin (independent checks)", "[grasp]") {
  Rng rng(61);
  int closed = 0;
  for (int t = 0; t < 300; ++t) {
    std::vector<Contact> cs;
    for (int i = 0; i < 7; ++i) cs.push_back({rng.in_ball(1), rng.unit(), -1});
    const double L = rng.uniform(0.5, 2);
    const GraspQuality q = grasp_quality(cs, L);
    REQUIRE(q.rank == 6);
    Eigen::Matrix<double, 6, 7> W;
    for (int i = 0; i < 7; ++i) W.col(i) << cs[std::size_t(i)].point.cross(cs[std::size_t(i)].normal) / L, cs[std::size_t(i)].normal;
    // The multipliers combine the wrenches to zero with unit sum.
    CHECK((W * q.multipliers).norm() < 1e-9);
    CHECK(std::abs(q.multipliers.sum() - 1) < 1e-9);
    if (!q.form_closure) {
      CHECK(q.epsilon <= 0);
      // The escape twist is allowed by every contact: w · s ≥ 0 (pairing in input units).
      for (const Contact& c : cs) CHECK(c.normal.dot(q.escape.velocity(c.point)) >= -1e-9);
      continue;
    }
    ++closed;
    CHECK(q.epsilon > 0);
    // Support function: for every direction u some wrench reaches at least ε along u …
    double min_support = 1e9;
    for (int k = 0; k < 4000; ++k) {
      Vector6<double> u;
      for (int i = 0; i < 6; ++i) u(i) = rng.normal();
      u.normalize();
      min_support = std::min(min_support, (u.transpose() * W).maxCoeff());
      // … and the ε-ball lies in the hull: ε u has non-negative barycentric coordinates.
      Eigen::Matrix<double, 7, 7> M;
      M.topRows<6>() = W;
      M.row(6).setOnes();
      Eigen::Matrix<double, 7, 1> rhs;
      rhs << q.epsilon * u * (1 - 1e-9), 1;
      if (k % 20 == 0) CHECK((M.fullPivLu().solve(rhs).array() >= -1e-9).all());
    }
    CHECK(min_support >= q.epsilon - 1e-12);
  }
  CHECK(closed > 0);
}

TEST_CASE("7 contacts on a cylinder never close, and the escape is the axis motion", "[grasp]") {
  // On a cylinder every contact normal meets the axis: rotation about it is always allowed.
  Rng rng(62);
  for (int t = 0; t < 100; ++t) {
    std::vector<Contact> cs;
    for (int i = 0; i < 7; ++i) {
      const double a = rng.uniform(0, 2 * M_PI), z = rng.uniform(-1, 1);
      cs.push_back({{std::cos(a), std::sin(a), z}, {-std::cos(a), -std::sin(a), 0}});
    }
    const GraspQuality c = grasp_quality(cs, 1.0);
    CHECK_FALSE(c.form_closure);
    CHECK(c.rank <= 4);  // rotation about and translation along the axis are both free
    // The escape twist is a combination of the two: no x, y components of ω or v.
    CHECK(Eigen::Vector4d(c.escape.omega().x(), c.escape.omega().y(), c.escape.v().x(), c.escape.v().y()).norm() < 1e-9);
  }
}

TEST_CASE("grasp synthesis: asymmetric parts get certified grasps, symmetric ones the twist that defeats them", "[grasp]") {
  Rng rng(63);
  for (const std::string name : {"box", "ellipsoid", "capped_extrusion"}) {
    const shapes::Shape s = shapes::place(shapes::make(name, {48, 12}), random_motion(rng), 2.0);
    TriangleMesh m = s.mesh;
    const Classification c = classify(moment_matrix(m));
    GraspOptions opt;
    const Grasp g = synthesise_grasp(m, c.symmetry, moment_matrix(m).frame.scale, opt);
    INFO(name << ": " << g.reason << " ε " << g.quality.epsilon << " (random best " << g.best_random_epsilon << ")");
    CHECK(g.found);
    CHECK(g.contacts.size() == 7);
    CHECK(g.quality.epsilon > 0);
    CHECK(g.quality.epsilon >= g.best_random_epsilon);
    // Contacts lie on the surface and push inward.
    for (const Contact& ct : g.contacts) {
      const Eigen::Vector3d a = m.vertices.col(m.faces(0, ct.face)), b = m.vertices.col(m.faces(1, ct.face)), cc = m.vertices.col(m.faces(2, ct.face));
      CHECK(std::abs((ct.point - a).dot((b - a).cross(cc - a).normalized())) < 1e-9);
      CHECK(ct.normal.dot(ct.point - s.mesh.vertices.rowwise().mean()) < 0.5 * s.truth.size);
    }
  }
  // Exclusion zones: with half of the box's +z face forbidden (all of it would leave nothing to
  // push down, and the box would lift off), no finger touches that half.
  {
    const shapes::Shape box = shapes::make("box", {48, 12});
    GraspOptions opt;
    for (Eigen::Index f = 0; f < box.mesh.faces.cols(); ++f)
      if (box.mesh.vertices(2, box.mesh.faces(0, f)) > 0.499 && box.mesh.vertices(2, box.mesh.faces(1, f)) > 0.499 &&
          box.mesh.vertices(2, box.mesh.faces(2, f)) > 0.499 && box.mesh.vertices(1, box.mesh.faces(0, f)) > -1e-9 &&
          box.mesh.vertices(1, box.mesh.faces(1, f)) > -1e-9 && box.mesh.vertices(1, box.mesh.faces(2, f)) > -1e-9)
        opt.excluded_faces.push_back(int(f));
    REQUIRE(!opt.excluded_faces.empty());
    opt.min_distance = 0.2;
    const Grasp g = synthesise_grasp(box.mesh, classify(moment_matrix(box.mesh)).symmetry, 1.0, opt);
    CHECK(g.found);
    for (const Contact& c : g.contacts) CHECK((c.point.z() < 0.499 || c.point.y() < 1e-9));
    for (std::size_t a = 0; a < g.contacts.size(); ++a)
      for (std::size_t b = a + 1; b < g.contacts.size(); ++b) CHECK((g.contacts[a].point - g.contacts[b].point).norm() >= 0.2);
  }
  for (const std::string name : {"sphere", "capped_cylinder", "torus", "cone"}) {
    const shapes::Shape s = shapes::make(name, {48, 12});
    const Classification c = classify(moment_matrix(s.mesh));
    const Grasp g = synthesise_grasp(s.mesh, c.symmetry, 1.0);
    INFO(name << ": " << g.reason);
    CHECK_FALSE(g.found);
    CHECK(g.reason.find("rotation about the axis") != std::string::npos);
  }
}
