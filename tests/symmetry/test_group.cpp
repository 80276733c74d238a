// The symmetry group up to details against truth by construction: solids whose group is fixed by
// how their corners were placed (prisms, antiprisms, box, cube, tetrahedron, icosahedron, gear,
// rim, a twisted (chiral) prism), symmetric bodies with one detail of known area, random poses and
// scales, noisy clouds, an open mesh; the deviation against a closed form; and BOP's own labels.
#include <catch2/catch.hpp>

#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/shapes/shapes.hpp>
#include <reuleaux/spatial/mesh_distance.hpp>

#include "support.hpp"

#include <nlohmann/json.hpp>

#include <fstream>

using namespace reuleaux;
using namespace reuleaux::test;

namespace {

SymmetryGroup group_of(const pipeline::Part& part, double max_deviation) {
  GroupOptions o;
  o.max_deviation = max_deviation;
  return pipeline::symmetry_group(part, pipeline::analyze_part(part), o);
}
SymmetryGroup group_of(const TriangleMesh& mesh, double max_deviation = 0.05) {
  pipeline::PartOptions po;
  po.normals = pipeline::NormalMode::face;
  return group_of(pipeline::mesh_part(mesh, po), max_deviation);
}

int count(const std::vector<SymmetryElement>& elements, ElementKind kind) {
  return int(std::count_if(elements.begin(), elements.end(), [&](const SymmetryElement& e) { return e.kind == kind; }));
}

/// The vertices where the surface is not flat (its faces there are not all coplanar): a polyhedron's
/// corners, without the centres of the fans that cap a prism.
Eigen::Matrix3Xd corners(const TriangleMesh& m) {
  std::vector<std::vector<Eigen::Vector3d>> normals(std::size_t(m.vertices.cols()));
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const Eigen::Vector3d a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)), c = m.vertices.col(m.faces(2, f));
    for (int k = 0; k < 3; ++k) normals[std::size_t(m.faces(k, f))].push_back((b - a).cross(c - a).normalized());
  }
  std::vector<Eigen::Index> keep;
  for (std::size_t v = 0; v < normals.size(); ++v)
    if (std::any_of(normals[v].begin(), normals[v].end(), [&](const Eigen::Vector3d& n) { return n.cross(normals[v][0]).norm() > 1e-6; }))
      keep.push_back(Eigen::Index(v));
  Eigen::Matrix3Xd out(3, Eigen::Index(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) out.col(Eigen::Index(k)) = m.vertices.col(keep[k]);
  return out;
}

/// Every element maps the solid's corners onto its corners (the truth of a polyhedron's group),
/// within `tolerance` of its size.
void require_maps_corners_onto_corners(const SymmetryGroup& g, const TriangleMesh& mesh, double tolerance) {
  const Eigen::Matrix3Xd c = corners(mesh);
  REQUIRE(c.cols() >= 4);
  for (const auto* list : {&g.elements, &g.improper})
    for (const SymmetryElement& e : *list) {
      INFO(to_string(e.kind) << " about " << e.direction.transpose() << " through " << e.point.transpose() << " by " << e.angle << " p99 "
                             << e.deviation.p99);
      const Eigen::Matrix3d R = e.transform.topLeftCorner<3, 3>();
      const Eigen::Vector3d t = e.transform.topRightCorner<3, 1>();
      REQUIRE((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
      for (Eigen::Index i = 0; i < c.cols(); ++i) {
        const Eigen::Vector3d q = R * c.col(i) + t;
        REQUIRE((c.colwise() - q).colwise().norm().minCoeff() < tolerance * g.diameter);
      }
    }
}

}  // namespace

TEST_CASE("Regular prisms and antiprisms have the dihedral group D_N, prisms also the mirrors of D_Nh", "[group]") {
  for (const int n : {3, 4, 5, 6, 7, 12}) {
    INFO("N = " << n);
    // Tight enough that a rotation by half a facet fails (0.8 % of the diameter at N = 12).
    const double bound = 2e-3;
    const TriangleMesh prism = shapes::extruded(shapes::regular_polygon(n, 1), 0.8);
    const SymmetryGroup g = group_of(prism, bound);
    CHECK(g.name == "D" + std::to_string(n));
    CHECK(g.order == 2 * n);
    CHECK(g.elements.size() == std::size_t(2 * n - 1));
    CHECK(g.improper.size() == std::size_t(2 * n));  // σ_h, N mirrors through the axis, N − 1 rotoreflections
    require_maps_corners_onto_corners(g, prism, 1e-4);
    REQUIRE(!g.generators.empty());
    CHECK(std::abs(g.generators[0].direction.z()) > 1 - 1e-6);
    CHECK(g.generators[0].order == n);

    const TriangleMesh anti = shapes::antiprism(n, 1, 0.8);
    const SymmetryGroup a = group_of(anti, bound);
    CHECK(a.name == "D" + std::to_string(n));
    CHECK(a.improper.size() == std::size_t(2 * n));  // N mirrors and N rotoreflections (with the inversion for odd N)
    CHECK(count(a.improper, ElementKind::rotoreflection) + count(a.improper, ElementKind::inversion) == n);
    require_maps_corners_onto_corners(a, anti, 1e-4);
  }
}

TEST_CASE("A 64-gon prism is a body of revolution up to its facets: D∞, off by the sagitta R (1 − cos π/64)", "[group]") {
  const TriangleMesh prism = shapes::extruded(shapes::regular_polygon(64, 1), 0.8);
  const SymmetryGroup g = group_of(prism, 0.05);
  CHECK(g.name == "D∞");
  const double sagitta = 1 - std::cos(M_PI / 64);  // the farthest a facet strays from the circle through its corners
  CHECK(g.continuous.deviation.max * g.diameter <= 1.05 * sagitta);
  CHECK(g.continuous.deviation.max * g.diameter >= 0.5 * sagitta);
}

TEST_CASE("A box is D2, a cube O, the tetrahedron T, the icosahedron I, each with its improper coset", "[group]") {
  struct Case {
    TriangleMesh mesh;
    std::string name;
    int order;
  };
  const std::vector<Case> cases = {
      {shapes::box(1, 2, 3), "D2", 4}, {shapes::box(1, 1, 1), "O", 24}, {shapes::tetrahedron().mesh, "T", 12}, {shapes::icosahedron(1), "I", 60}};
  for (const Case& c : cases) {
    INFO(c.name);
    const SymmetryGroup g = group_of(c.mesh, 2e-3);
    CHECK(g.name == c.name);
    CHECK(g.order == c.order);
    CHECK(g.elements.size() == std::size_t(c.order - 1));
    CHECK(g.improper.size() == std::size_t(c.order));  // all four are achiral: D2h, Oh, Td, Ih
    require_maps_corners_onto_corners(g, c.mesh, 1e-4);
  }
}

TEST_CASE("A twisted prism is chiral (D_N rotations, no mirror), a gear and a spoked rim are D_teeth and D_spokes", "[group]") {
  const TriangleMesh twisted = shapes::extruded(shapes::regular_polygon(4, 1), 1.5, 8, M_PI / 5);
  const SymmetryGroup t = group_of(twisted, 2e-3);
  CHECK(t.name == "D4");
  CHECK(t.improper.empty());
  require_maps_corners_onto_corners(t, twisted, 1e-4);

  const TriangleMesh gear = shapes::gear(17, 1, 0.85, 0.3);
  const SymmetryGroup g = group_of(gear, 2e-3);
  CHECK(g.name == "D17");
  require_maps_corners_onto_corners(g, gear, 1e-4);

  for (const int spokes : {3, 5, 6}) {
    INFO(spokes << " spokes");
    const SymmetryGroup r = group_of(shapes::spoked_rim(spokes));
    CHECK(r.name == "D" + std::to_string(spokes));
    CHECK(r.continuous.pair == LowerPair::none);
  }
}

TEST_CASE("The group moves with the part: random poses and scales give the same group and the moved axes", "[group]") {
  Rng rng(33);
  const TriangleMesh base = shapes::extruded(shapes::regular_polygon(5, 1), 0.6);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Matrix3d R = random_motion(rng).R;
    const Eigen::Vector3d t(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50));
    const double scale = std::pow(10.0, rng.uniform(-2, 3));
    TriangleMesh m = base;
    m.vertices = (scale * R * base.vertices).colwise() + t;
    const SymmetryGroup g = group_of(m, 2e-3);
    INFO("trial " << trial << ", scale " << scale);
    CHECK(g.name == "D5");
    REQUIRE(!g.generators.empty());
    CHECK(std::abs(g.generators[0].direction.dot(R.col(2))) > 1 - 1e-6);
    CHECK((g.center - t).norm() < 1e-5 * g.diameter);
    CHECK(g.diameter == Approx(scale * point_set_diameter(base.vertices)).epsilon(1e-9));  // a distance: it scales with the part
    require_maps_corners_onto_corners(g, m, 1e-4);
  }
}

TEST_CASE("Symmetric up to a detail: a can with a seam and a connector with a latch are bodies of revolution up to the detail, named", "[group]") {
  // A 96-gon can (radius 1, height 2) and a seam bar along its side: 0.06 wide, 0.04 proud.
  const TriangleMesh can = shapes::extruded(shapes::regular_polygon(96, 1), 2);
  const TriangleMesh seam = shapes::moved(shapes::box(0.08, 0.06, 1.9), Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 0, 0));
  const SymmetryGroup g = group_of(shapes::merged({can, seam}));
  CHECK(g.continuous.pair == LowerPair::revolute);
  CHECK(!g.continuous.exact);
  CHECK(std::abs(g.continuous.direction.z()) > 1 - 1e-3);
  REQUIRE(!g.continuous.breaking.empty());
  const BreakingRegion& r = g.continuous.breaking[0];
  CHECK(r.center.x() > 0.9);  // at the seam
  CHECK(std::abs(r.center.y()) < 0.1);
  // The seam's own area beside the can's: 2 (0.04 × 1.9) + 0.06 × 1.9 + ends, about 0.015 of the whole.
  CHECK(r.area_fraction > 0.002);
  CHECK(r.area_fraction < 0.04);
  CHECK(g.name == "D∞");  // the half-turn across the axis through the seam holds too

  // A connector: a 96-gon body (radius 0.5, length 2) with a latch near one end.
  const TriangleMesh body = shapes::extruded(shapes::regular_polygon(96, 0.5), 2);
  const TriangleMesh latch = shapes::moved(shapes::box(0.1, 0.2, 0.3), Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.52, 0, 0.7));
  const SymmetryGroup c = group_of(shapes::merged({body, latch}));
  CHECK(c.continuous.pair == LowerPair::revolute);
  REQUIRE(!c.continuous.breaking.empty());
  CHECK(c.continuous.breaking[0].center.z() > 0.4);  // the latch end
  CHECK(c.continuous.breaking[0].center.x() > 0.3);
  // The latch covers 2.8 % of the surface but stands only 0.07 (3.4 % of the diameter) proud: at
  // the default bound the end-for-end flip holds up to it as well, and names it.
  CHECK(c.name == "D∞");
  REQUIRE(c.elements.size() == 1);
  REQUIRE(!c.elements[0].breaking.empty());
  CHECK(c.elements[0].breaking[0].center.x() > 0.3);
  // Without the detail's allowance, nothing continuous is claimed.
  const SymmetryGroup strict = group_of(shapes::merged({body, latch}), 0.002);
  CHECK(strict.continuous.pair == LowerPair::none);
}

TEST_CASE("A thread keeps its continuous screw: helical, of the thread's pitch, measured at screws that advance 1 % of the diameter", "[group]") {
  const shapes::Shape thread = shapes::make("thread");
  const SymmetryGroup g = group_of(pipeline::mesh_part(thread.mesh), 0.05);
  CHECK(g.continuous.pair == LowerPair::helical);
  CHECK(g.continuous.exact);
  CHECK(g.continuous.pitch == Approx(thread.truth.pitch).epsilon(0.02));
  CHECK(std::abs(g.continuous.direction.dot(thread.truth.axis_direction)) > 0.999);
  CHECK(g.name.rfind("helical", 0) == 0);
}

TEST_CASE("Clouds and open meshes: a noisy sampled cube is O, an open box is C4", "[group]") {
  // A cube of edge 1 sampled with 0.2 % noise, normals estimated.
  const shapes::Shape cube{"cube", shapes::box(1, 1, 1), {}};
  std::mt19937_64 rng(5);
  const SurfaceSamples s = shapes::sample(cube, 20000, 0.002, rng);
  const pipeline::Part cloud = pipeline::cloud_part(s.points);
  const SymmetryGroup g = group_of(cloud, 0.01);
  CHECK(g.name == "O");

  // A box of 1 × 1 × 0.5 without its top: the four-fold axis and its mirrors, no flip.
  TriangleMesh open = shapes::box(1, 1, 0.5);
  std::vector<int> keep;
  for (Eigen::Index f = 0; f < open.faces.cols(); ++f)
    if (open.vertices.col(open.faces(0, f)).z() < 0.2 || open.vertices.col(open.faces(1, f)).z() < 0.2 ||
        open.vertices.col(open.faces(2, f)).z() < 0.2)
      keep.push_back(int(f));
  Eigen::Matrix3Xi faces(3, Eigen::Index(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) faces.col(Eigen::Index(k)) = open.faces.col(keep[k]);
  open.faces = faces;
  const SymmetryGroup o = group_of(open, 2e-3);
  CHECK(o.name == "C4");
  CHECK(count(o.improper, ElementKind::mirror) == 4);
}

TEST_CASE("The deviation of a rotation about an axis off a sphere's centre is the closed form 2 δ sin(θ/2) at most", "[group]") {
  // Moving a sphere (radius 1) by a rotation θ about an axis δ from its centre moves its centre by
  // 2 δ sin(θ/2): every moved point is at most that far from the sphere, and the farthest exactly.
  const shapes::Shape sphere = shapes::make("sphere");
  std::mt19937_64 rng(9);
  const Eigen::Vector3d c = sphere.truth.center;
  const double R = sphere.truth.radius;
  SurfaceSamples s = shapes::sample(sphere, 20000, 0, rng);
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) s.points.col(i) = c + R * (s.points.col(i) - c).normalized();  // onto the sphere itself
  const SurfaceDistance exact = [&](const Eigen::Matrix3Xd& q) { return Eigen::VectorXd(((q.colwise() - c).colwise().norm().array() - R).abs()); };
  for (const double theta : {0.3, 1.0, M_PI}) {
    const double delta = 0.05;
    Eigen::Matrix4d g = Eigen::Matrix4d::Identity();
    const Eigen::Matrix3d Rot = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d p = c + Eigen::Vector3d(delta, 0, 0);  // a point of the axis
    g.topLeftCorner<3, 3>() = Rot, g.topRightCorner<3, 1>() = p - Rot * p;
    const Deviation d = measure_deviation(g, s.points, exact, 2 * R);
    CHECK(d.max * 2 * R == Approx(2 * delta * std::sin(theta / 2)).epsilon(0.01));
    CHECK(d.p99 <= d.max);
    CHECK(d.rms < d.max);
    // The mesh distance (CGAL) agrees with the closed form to the tessellation's sagitta.
    const Deviation m = measure_deviation(g, s.points, spatial::mesh_distance(sphere.mesh), 2 * R);
    CHECK(m.max == Approx(d.max).margin(1e-3));
  }
}

TEST_CASE("The diameter is the farthest pair of points, as a brute-force search over all pairs finds it", "[group]") {
  Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3Xd p(3, 300);
    for (Eigen::Index i = 0; i < p.cols(); ++i) p.col(i) = Eigen::Vector3d(rng.normal(), 2 * rng.normal(), 0.5 * rng.normal());
    double brute = 0;
    for (Eigen::Index i = 0; i < p.cols(); ++i)
      for (Eigen::Index j = i + 1; j < p.cols(); ++j) brute = std::max(brute, (p.col(i) - p.col(j)).norm());
    CHECK(point_set_diameter(p) == Approx(brute).epsilon(1e-12));
  }
}

TEST_CASE("BOP's LM-O: the eggbox and glue flips BOP labels are found at the default bound, within 2° of BOP's fitted transforms", "[group]") {
  const std::string dir = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/third_party/bop-lmo/";
  std::ifstream in(dir + "models_info.json");
  const nlohmann::json info = nlohmann::json::parse(in);
  for (const std::string id : {"1", "10", "11"}) {
    INFO("object " << id);
    char name[32];
    std::snprintf(name, sizeof name, "obj_%06d.ply", std::stoi(id));
    const pipeline::Part part = pipeline::load_part(dir + name);
    const SymmetryGroup g = group_of(part, 0.05);
    CHECK(g.diameter == Approx(info[id]["diameter"].get<double>()).epsilon(1e-4));  // BOP's diameter: the farthest vertices
    if (!info[id].contains("symmetries_discrete")) {
      CHECK(g.name == "C1");
      continue;
    }
    REQUIRE(g.name == "C2");
    Eigen::Matrix4d T;
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = info[id]["symmetries_discrete"][0][std::size_t(i)].get<double>();
    const Eigen::Matrix3d D = g.elements[0].transform.topLeftCorner<3, 3>().transpose() * T.topLeftCorner<3, 3>();
    CHECK(std::acos(std::clamp((D.trace() - 1) / 2, -1.0, 1.0)) < 2 * M_PI / 180);
  }
}

TEST_CASE("An arc of a large ring keeps its rotation: steps about an axis outside the part move it by a share of its size", "[group]") {
  // A 30° arc of a torus (ring radius 10, tube 1): its axis lies 9.9 from the centroid, 2× the
  // diameter; a tenth of a turn would carry the whole arc off itself, a step of a tenth of the
  // diameter slides it along itself (deviation only at the arc's two ends).
  const double R = 10, r = 1, half = M_PI / 12;
  const int nu = 48, nv = 32;
  TriangleMesh arc;
  arc.vertices.resize(3, (nu + 1) * nv);
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = -half + 2 * half * i / nu, v = 2 * M_PI * j / nv;
      arc.vertices.col(i * nv + j) = Eigen::Vector3d((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  arc.faces.resize(3, 2 * nu * nv);
  for (int i = 0, f = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = i * nv + j, b = i * nv + (j + 1) % nv, c = a + nv, d = b + nv;
      arc.faces.col(f++) = Eigen::Vector3i(a, c, d), arc.faces.col(f++) = Eigen::Vector3i(a, d, b);
    }
  const SymmetryGroup g = group_of(arc);
  INFO("rejected " << to_string(g.rejected.pair) << " p99 " << g.rejected.deviation.p99 << " judged " << g.rejected.deviation.judged << " bound "
                   << g.bound);
  REQUIRE(g.continuous.pair == LowerPair::revolute);
  CHECK(std::abs(g.continuous.direction.z()) > 0.9999);
  CHECK(g.continuous.point.head<2>().norm() < 1e-3 * R);
  CHECK(g.continuous.deviation.judged == 1.0);  // a mesh: every moved point is measured
  CHECK(g.continuous.deviation.p99 < 0.02);
  CHECK(g.rejected.pair == LowerPair::none);
}
