// Frictionless grasps: the simplex certificate and ε against independent geometric facts, and
// synthesis on parts with and without symmetry.
#include <catch2/catch.hpp>

#include <reuleaux/grasp/grasp.hpp>
#include <reuleaux/grasp/certificate.hpp>
#include <reuleaux/grasp/refine.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/shapes/shapes.hpp>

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
    const Vec3 origin = rng.in_ball(0.5);
    const GraspQuality q = grasp_quality(cs, L, origin);
    REQUIRE(q.rank == 6);
    Eigen::Matrix<double, 6, 7> W;
    for (int i = 0; i < 7; ++i) W.col(i) << (cs[std::size_t(i)].point - origin).cross(cs[std::size_t(i)].normal) / L, cs[std::size_t(i)].normal;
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
    const Grasp g = synthesise_grasp(m, c.symmetry, moment_matrix(m).frame, opt);
    INFO(name << ": " << g.reason << " ε " << g.quality.epsilon << " (random best " << g.best_random_epsilon << ")");
    CHECK(g.found);
    CHECK(g.contacts.size() == 7);
    CHECK(g.quality.epsilon > 0);
    CHECK(g.quality.epsilon >= g.best_random_epsilon);
    // Contacts lie on the surface and push inward.
    for (const Contact& ct : g.contacts) {
      const Eigen::Vector3d a = m.vertices.col(m.faces(0, ct.face)), b = m.vertices.col(m.faces(1, ct.face)),
                            cc = m.vertices.col(m.faces(2, ct.face));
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
    const Grasp g = synthesise_grasp(box.mesh, classify(moment_matrix(box.mesh)).symmetry, Frame{}, opt);
    CHECK(g.found);
    for (const Contact& c : g.contacts) CHECK((c.point.z() < 0.499 || c.point.y() < 1e-9));
    for (std::size_t a = 0; a < g.contacts.size(); ++a)
      for (std::size_t b = a + 1; b < g.contacts.size(); ++b) CHECK((g.contacts[a].point - g.contacts[b].point).norm() >= 0.2);
  }
  for (const std::string name : {"sphere", "capped_cylinder", "torus", "cone"}) {
    const shapes::Shape s = shapes::place(shapes::make(name, {48, 12}), random_motion(rng), 3.0);
    const Classification c = classify(moment_matrix(s.mesh));
    const Grasp g = synthesise_grasp(s.mesh, c.symmetry, Frame{});
    INFO(name << ": " << g.reason);
    CHECK_FALSE(g.found);
    CHECK(g.reason.find("rotation about the axis") != std::string::npos);
    // The right twist: a rotation about the true axis (through the true centre for the sphere),
    // hence tangent to the exact surface normals at every vertex.
    REQUIRE(!c.symmetry.twists.empty());
    const Twist<double>& t = c.symmetry.twists[0];
    if (name != "sphere") CHECK(t.omega().normalized().cross(s.truth.axis_direction).norm() < 1e-3);
    double worst = 0;
    for (Eigen::Index k = 0; k < s.mesh.corner_normals.cols(); ++k) {
      const Vec3 p = s.mesh.vertices.col(s.mesh.faces(k % 3, k / 3)), v = t.velocity(p);
      if (v.norm() > 1e-6 * s.truth.size) worst = std::max(worst, std::abs(s.mesh.corner_normals.col(k).dot(v)) / v.norm());
    }
    CHECK(worst < 2e-3);
  }
}

namespace {

// Weights of corners 1 and 2 of the contact's face at its point (least squares on the edges).
Eigen::Vector2d barycentric(const TriangleMesh& mesh, const Contact& c) {
  const Vec3 a = mesh.vertices.col(mesh.faces(0, c.face));
  Eigen::Matrix<double, 3, 2> E;
  E << mesh.vertices.col(mesh.faces(1, c.face)) - a, mesh.vertices.col(mesh.faces(2, c.face)) - a;
  return E.colPivHouseholderQr().solve(c.point - a);
}

std::vector<Contact> random_contacts(Rng& rng, int k) {
  std::vector<Contact> cs;
  for (int i = 0; i < k; ++i) cs.push_back({rng.in_ball(1), rng.unit(), -1});
  return cs;
}

}  // namespace

TEST_CASE("hull facets: enumeration, the simplex formula and CGAL's dD hull agree, and the exact LP agrees on closure", "[grasp]") {
  Rng rng(64);
  for (int k = 7; k <= 12; ++k) {
    int closed = 0, open = 0;
    for (int t = 0; t < (k <= 9 ? 60 : 20); ++t) {
      const std::vector<Contact> cs = random_contacts(rng, k);
      const double L = rng.uniform(0.5, 2);
      const WrenchMatrix W = contact_wrenches(cs, L);
      const std::vector<WrenchFacet> facets = wrench_hull_facets(W);
      REQUIRE(!facets.empty());
      double eps = 1e9;
      for (const WrenchFacet& f : facets) {
        // Every facet supports the whole set and passes through its six wrenches.
        CHECK(((f.normal.transpose() * W).array() <= f.offset + 1e-9).all());
        for (int s = 0; s < 6; ++s) CHECK(std::abs(f.normal.dot(W.col(f.vertices[std::size_t(s)])) - f.offset) < 1e-9);
        eps = std::min(eps, f.offset);
      }
      const GraspQuality q = grasp_quality(cs, L);
      CHECK(std::abs(eps - q.epsilon) < 1e-9);  // for k = 7 this is the simplex formula
      const double cgal = hull_epsilon(W);
      if (q.epsilon > 0 || cgal > 0) CHECK(std::abs(cgal - q.epsilon) < 1e-9 * std::max(1.0, std::abs(q.epsilon)));
      const ClosureCertificate c = certify_form_closure(cs, L);
      CHECK(c.form_closure == q.form_closure);
      if (c.form_closure) {
        ++closed;
        CHECK((c.multipliers.array() >= 1 - 1e-12).all());
        CHECK((W * c.multipliers).norm() < 1e-9 * c.multipliers.norm());
      } else {
        ++open;
        // Both escapes are allowed by every contact, and the LP's separates at least one.
        double most = 0;
        for (const Contact& ct : cs) {
          CHECK(ct.normal.dot(c.escape.velocity(ct.point)) >= -1e-9);
          CHECK(ct.normal.dot(q.escape.velocity(ct.point)) >= -1e-9);
          most = std::max(most, ct.normal.dot(c.escape.velocity(ct.point)));
        }
        CHECK(most > 1e-9);
      }
    }
    INFO("k = " << k);
    CHECK(closed > 0);
    if (k <= 9) CHECK(open > 0);
  }
}

TEST_CASE("facet offsets: the gradient matches central differences", "[grasp]") {
  Rng rng(65);
  for (int t = 0; t < 50; ++t) {
    const WrenchMatrix W = contact_wrenches(random_contacts(rng, 9), 1.0);
    const std::vector<WrenchFacet> facets = wrench_hull_facets(W);
    const WrenchFacet& f = facets[std::size_t(t) % facets.size()];
    Eigen::Matrix<double, 6, 6> grad;
    const double h0 = facet_offset(W, f, &grad);
    CHECK(std::abs(h0 - f.offset) < 1e-9);
    const double step = 1e-6;
    for (int s = 0; s < 6; ++s)
      for (int r = 0; r < 6; ++r) {
        WrenchMatrix Wp = W, Wm = W;
        Wp(r, f.vertices[std::size_t(s)]) += step, Wm(r, f.vertices[std::size_t(s)]) -= step;
        const double fd = (facet_offset(Wp, f) - facet_offset(Wm, f)) / (2 * step);
        CHECK(std::abs(fd - grad(r, s)) < 1e-6 * std::max(1.0, std::abs(fd)));
      }
  }
}

TEST_CASE("the k >= 1 test is what rejects a cylinder: antipodal contacts balance but leave the axis free", "[grasp]") {
  // Pairs of opposite contacts on a cylinder: each pair's wrenches are w and −w, so W k = 0 has a
  // solution with every k = 1, yet rotation about and sliding along the axis stay free.
  Rng rng(66);
  std::vector<Contact> cs;
  for (int i = 0; i < 4; ++i) {
    const double a = rng.uniform(0, 2 * M_PI), z = rng.uniform(-1, 1);
    const Vec3 n(std::cos(a), std::sin(a), 0);
    cs.push_back({n + Vec3(0, 0, z), -n});
    cs.push_back({-n + Vec3(0, 0, z), n});
  }
  const WrenchMatrix W = contact_wrenches(cs, 1.0);
  CHECK((W * Eigen::VectorXd::Ones(8)).norm() < 1e-12);  // balanced with all multipliers 1
  const ClosureCertificate c = certify_form_closure(cs, 1.0);
  CHECK_FALSE(c.form_closure);
  CHECK(c.rank <= 4);
  CHECK(Eigen::Vector4d(c.escape.omega().x(), c.escape.omega().y(), c.escape.v().x(), c.escape.v().y()).norm() < 1e-9);
  CHECK_FALSE(grasp_quality(cs, 1.0).form_closure);
}

TEST_CASE("continuous refinement raises epsilon on the cube, tetrahedron, ellipsoid and a bolt, to a local maximum", "[grasp]") {
  Rng rng(67);
  std::vector<std::pair<std::string, TriangleMesh>> parts = {
      {"cube", shapes::make("box", {48, 12}).mesh},
      {"tetrahedron", shapes::tetrahedron().mesh},
      {"ellipsoid", shapes::place(shapes::make("ellipsoid", {48, 12}), random_motion(rng), 2.0).mesh},
      {"bolt", shapes::hex_bolt().mesh}};
  for (auto& [name, mesh] : parts) {
    weld_vertices(mesh);  // the shapes' faces come unshared; crossings need the adjacency
    compute_crease_normals(mesh);
    INFO(name);
    REQUIRE(is_closed(mesh));
    const MomentMatrix M = moment_matrix(mesh);
    const Classification cls = classify(M);
    INFO(name << " is " << to_string(cls.symmetry.pair));
    REQUIRE(cls.symmetry.dof() == 0);
    GraspOptions opt;
    const Grasp sampled = synthesise_grasp(mesh, cls.symmetry, M.frame, opt);
    REQUIRE(sampled.found);
    RefineReport report;
    const Grasp g = refine_grasp(mesh, sampled, opt, 40, &report);
    INFO("random " << sampled.best_random_epsilon << ", searched " << sampled.searched_epsilon << ", refined " << g.quality.epsilon << " in "
                   << report.rounds << " rounds, " << report.crossings << " crossings");
    CHECK(g.found);
    CHECK(g.quality.epsilon >= sampled.searched_epsilon);
    CHECK(g.quality.epsilon >= sampled.best_random_epsilon);
    CHECK(g.quality.epsilon > 1.01 * sampled.searched_epsilon);  // the discrete search leaves room
    // The exact certificate agrees, and the contacts are on their faces with the mesh's normals.
    CHECK(certify_form_closure(g.contacts, g.torque_scale, g.torque_origin).form_closure);
    const double inward = inward_sign(mesh);
    for (const Contact& c : g.contacts) {
      const Vec3 a = mesh.vertices.col(mesh.faces(0, c.face)), b = mesh.vertices.col(mesh.faces(1, c.face)),
                 cc = mesh.vertices.col(mesh.faces(2, c.face));
      const Vec3 fn = (b - a).cross(cc - a).normalized();
      CHECK(std::abs((c.point - a).dot(fn)) < 1e-9);
      const Eigen::Vector2d bary = barycentric(mesh, c);
      CHECK((bary.array() >= -1e-9).all());
      CHECK(bary.sum() <= 1 + 1e-9);
      CHECK((c.normal - inward * normal_at(mesh, {c.face, bary(0), bary(1)})).norm() < 1e-9);
    }
    // Local maximum: moving any one contact a little within its face does not raise ε (beyond
    // the optimiser's tolerance).
    int tried = 0;
    for (int t = 0; t < 300; ++t) {
      std::vector<Contact> moved = g.contacts;
      Contact& c = moved[std::size_t(t) % moved.size()];
      Eigen::Vector2d bary = barycentric(mesh, c);
      bary += 1e-3 * Eigen::Vector2d(rng.normal(), rng.normal());
      if (bary.minCoeff() < 0 || bary.sum() > 1) continue;
      ++tried;
      c = contact_at(mesh, {c.face, bary(0), bary(1)}, inward);
      CHECK(grasp_quality(moved, g.torque_scale, g.torque_origin).epsilon <= g.quality.epsilon * (1 + 1e-4));
    }
    CHECK(tried > 30);
  }
}

TEST_CASE("more fingers: 8, 10 and 12-finger grasps are certified exactly", "[grasp]") {
  const TriangleMesh box = shapes::make("box", {48, 12}).mesh;
  const Symmetry none = classify(moment_matrix(box)).symmetry;
  for (int k : {8, 10, 12}) {
    GraspOptions opt;
    opt.fingers = k;
    opt.random_sets = 200;
    opt.refine_rounds = 5;
    const Grasp g = synthesise_grasp(box, none, Frame{}, opt);
    INFO(k << " fingers: " << g.reason);
    CHECK(g.found);
    CHECK(g.contacts.size() == std::size_t(k));
    const ClosureCertificate c = certify_form_closure(g.contacts, 1.0, g.torque_origin);
    CHECK(c.form_closure);
    CHECK(std::abs(hull_epsilon(contact_wrenches(g.contacts, 1.0, g.torque_origin)) - g.quality.epsilon) < 1e-9);
  }
  // Three or more contacts on one flat face give wrenches that are coplanar in exact arithmetic
  // but not in floating point (slivers for CGAL's exact hull): the tetrahedron with 12 fingers.
  {
    const TriangleMesh tet = shapes::tetrahedron().mesh;
    const MomentMatrix M = moment_matrix(tet);
    GraspOptions opt;
    opt.fingers = 12;
    opt.random_sets = 300;
    const Grasp g = synthesise_grasp(tet, classify(M).symmetry, M.frame, opt);
    REQUIRE(g.found);
    const WrenchMatrix W = contact_wrenches(g.contacts, g.torque_scale, g.torque_origin);
    CHECK(std::abs(hull_epsilon(W) - g.quality.epsilon) < 1e-9);
    // ε is at most the support function in any direction.
    Rng rng(68);
    for (int t = 0; t < 20000; ++t) {
      Vector6<double> u;
      for (int i = 0; i < 6; ++i) u(i) = rng.normal();
      u.normalize();
      if ((u.transpose() * W).maxCoeff() < g.quality.epsilon - 1e-12) FAIL("a direction with support below ε");
    }
  }
  GraspOptions bad;
  bad.fingers = 6;
  CHECK_FALSE(synthesise_grasp(box, none, Frame{}, bad).found);
}

TEST_CASE("epsilon and the certificate do not depend on the frame or the unit of length", "[grasp]") {
  // Moving contacts and torque origin together, or measuring in other units with the torque length
  // converted too, changes no wrench pairing: ε, the closure verdict and the multipliers stay.
  Rng rng(69);
  for (int t = 0; t < 200; ++t) {
    const int k = 7 + t % 3;
    const std::vector<Contact> cs = random_contacts(rng, k);
    const Vec3 origin = rng.in_ball(0.3);
    const double L = rng.uniform(0.5, 2), unit = std::pow(10.0, rng.uniform(-3, 3));
    const SE3<double> g = random_motion(rng);
    std::vector<Contact> moved = cs;
    for (Contact& c : moved) c.point = unit * (g * c.point), c.normal = g.R * c.normal;
    const GraspQuality a = grasp_quality(cs, L, origin), b = grasp_quality(moved, unit * L, unit * (g * origin));
    CHECK(a.form_closure == b.form_closure);
    CHECK(std::abs(a.epsilon - b.epsilon) < 1e-9);
    if (k == 7 && a.form_closure) CHECK((a.multipliers - b.multipliers).norm() < 1e-9);
    CHECK(certify_form_closure(moved, unit * L, unit * (g * origin)).form_closure == a.form_closure);
  }
}

TEST_CASE("refinement keeps exclusion zones and the finger distance", "[grasp]") {
  // Half of the box's +z face is forbidden and fingers must stay 0.6 apart (the box is 2 × 1.4 × 1).
  TriangleMesh box = shapes::make("box", {48, 12}).mesh;
  weld_vertices(box);
  compute_crease_normals(box);
  GraspOptions opt;
  std::vector<bool> forbidden(std::size_t(box.faces.cols()), false);
  for (Eigen::Index f = 0; f < box.faces.cols(); ++f) {
    const Vec3 c = (box.vertices.col(box.faces(0, f)) + box.vertices.col(box.faces(1, f)) + box.vertices.col(box.faces(2, f))) / 3;
    if (c.z() > 0.499 && c.y() > 0) opt.excluded_faces.push_back(int(f)), forbidden[std::size_t(f)] = true;
  }
  opt.min_distance = 0.6;
  const MomentMatrix M = moment_matrix(box);
  const Grasp start = synthesise_grasp(box, classify(M).symmetry, M.frame, opt);
  REQUIRE(start.found);
  RefineReport report;
  const Grasp g = refine_grasp(box, start, opt, 40, &report);
  INFO("searched " << start.quality.epsilon << ", refined " << g.quality.epsilon << ", crossings " << report.crossings);
  CHECK(g.found);
  CHECK(g.quality.epsilon >= start.quality.epsilon);
  for (const Contact& c : g.contacts) CHECK_FALSE(forbidden[std::size_t(c.face)]);
  for (std::size_t a = 0; a < g.contacts.size(); ++a)
    for (std::size_t b = a + 1; b < g.contacts.size(); ++b) CHECK((g.contacts[a].point - g.contacts[b].point).norm() >= 0.6 * (1 - 1e-9));
}

TEST_CASE("fewer than 7 contacts never close, and always leave an escape every contact allows", "[grasp]") {
  Rng rng(70);
  for (int t = 0; t < 300; ++t) {
    const int k = 1 + t % 6;
    const std::vector<Contact> cs = random_contacts(rng, k);
    const GraspQuality q = grasp_quality(cs, 1.0, rng.in_ball(0.5));
    CHECK_FALSE(q.form_closure);
    CHECK(q.escape.coeffs.norm() == Approx(1.0));
    for (const Contact& c : cs) CHECK(c.normal.dot(q.escape.velocity(c.point)) >= -1e-9);
    CHECK_FALSE(certify_form_closure(cs, 1.0).form_closure);
  }
  CHECK_THROWS_AS(grasp_quality(random_contacts(rng, max_fingers + 1), 1.0), std::invalid_argument);
}

TEST_CASE("the refinement's walk: wrench derivatives match central differences, contacts cross smooth edges only", "[grasp]") {
  const shapes::Shape s = shapes::make("sphere", {16, 2});
  TriangleMesh m = s.mesh;  // exact corner normals: a smooth surface
  Rng rng(9);
  const double inward = inward_sign(m);
  for (int t = 0; t < 50; ++t) {
    const SurfacePoint p{Eigen::Index(rng.uniform(0, double(m.faces.cols() - 1))), rng.uniform(0.1, 0.4), rng.uniform(0.1, 0.4)};
    const MovingContact mc = moving_contact(m, p, inward, 1.7, Vec3(0.1, 0.2, -0.3));
    for (int j = 0; j < 2; ++j) {
      const double h = 1e-6;
      SurfacePoint a = p, b = p;
      (j == 0 ? a.b1 : a.b2) += h, (j == 0 ? b.b1 : b.b2) -= h;
      const Vector6<double> fd =
          (moving_contact(m, a, inward, 1.7, Vec3(0.1, 0.2, -0.3)).wrench - moving_contact(m, b, inward, 1.7, Vec3(0.1, 0.2, -0.3)).wrench) / (2 * h);
      CHECK((fd - mc.dwrench.col(j)).norm() < 1e-6 * std::max(1.0, fd.norm()));
    }
    // locate inverts point_at.
    const SurfacePoint back = locate(m, p.face, point_at(m, p));
    CHECK(std::abs(back.b1 - p.b1) + std::abs(back.b2 - p.b2) < 1e-9);
  }
  // A flat square of two triangles: a contact on the diagonal crosses, one on the border does not,
  // and an excluded neighbour stops it.
  TriangleMesh sq;
  sq.vertices.resize(3, 4);
  sq.vertices << 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0;
  sq.faces.resize(3, 2);
  sq.faces << 0, 0, 1, 2, 2, 3;
  const Eigen::Matrix3Xi nb = face_neighbours(sq);
  SurfacePoint on_diagonal{0, 0, 0.5};  // b1 = 0: on the edge from corner 2 to corner 0 of face 0, the diagonal
  const Eigen::Vector3d where = point_at(sq, on_diagonal);
  CHECK(cross_smooth_edge(sq, nb, {}, on_diagonal));
  CHECK(on_diagonal.face == 1);
  CHECK((point_at(sq, on_diagonal) - where).norm() < 1e-5);
  SurfacePoint border{0, 0.5, 0};  // b2 = 0: the edge from corner 0 to corner 1, the square's boundary
  CHECK_FALSE(cross_smooth_edge(sq, nb, {}, border));
  SurfacePoint blocked{0, 0, 0.5};
  CHECK_FALSE(cross_smooth_edge(sq, nb, {false, true}, blocked));
}
