// Loading parts: every format written and read back, a corpus of broken files with the reason
// each must give, crease-aware and estimated normals against the analytic surface.
#include <catch2/catch.hpp>

#include <reuleaux/io/mesh_file.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/spatial/point_tree.hpp>
#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

#include <cstdio>
#include <cstring>
#include <functional>
#include <numeric>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace reuleaux;
using namespace reuleaux::test;
namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

/// Area, area-weighted centroid and bounding box: what any faithful copy of a mesh keeps.
struct Geometry {
  double area;
  Vec3 centroid, lo, hi;
};
Geometry geometry(const TriangleMesh& m) {
  Geometry g{0, Vec3::Zero(), m.vertices.rowwise().minCoeff(), m.vertices.rowwise().maxCoeff()};
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const Vec3 a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)), c = m.vertices.col(m.faces(2, f));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    g.area += A;
    g.centroid += A * (a + b + c) / 3;
  }
  g.centroid /= g.area;
  return g;
}

std::string load_error(const fs::path& p, const pipeline::PartOptions& opt = {}) {
  try {
    pipeline::load_part(p.string(), opt);
  } catch (const io::LoadError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("every mesh format round-trips through the loader", "[io]") {
  const fs::path dir = temp_dir("formats");
  const shapes::Shape s = shapes::place(shapes::make("cone", {32, 6}), exp(Twist<double>(Vec3(0.3, -0.2, 1), Vec3(1, 2, 3))), 10);
  const Geometry ref = geometry(s.mesh);
  struct Case {
    std::string file;
    std::function<void(const std::string&)> write;
  };
  const std::vector<Case> cases = {
      {"a.stl", [&](const std::string& p) { io::write_stl_binary(p, s.mesh); }},
      {"b.stl", [&](const std::string& p) { io::write_stl_ascii(p, s.mesh); }},
      {"c.obj", [&](const std::string& p) { io::write_obj(p, s.mesh); }},
      {"d.off", [&](const std::string& p) { io::write_off(p, s.mesh); }},
      {"e.ply", [&](const std::string& p) { io::write_ply_mesh(p, s.mesh, true); }},
      {"f.ply", [&](const std::string& p) { io::write_ply_mesh(p, s.mesh, false); }},
      {"g.gltf", [&](const std::string& p) { io::write_mesh(p, s.mesh, "gltf2"); }},
      {"h.glb", [&](const std::string& p) { io::write_mesh(p, s.mesh, "glb2"); }},
      {"j.dae", [&](const std::string& p) { io::write_mesh(p, s.mesh, "collada"); }},
      // assimp's own writers, independent of ours, for the formats our strict readers take.
      {"k.stl", [&](const std::string& p) { io::write_mesh(p, s.mesh, "stl"); }},
      {"l.stl", [&](const std::string& p) { io::write_mesh(p, s.mesh, "stlb"); }},
      {"m.ply", [&](const std::string& p) { io::write_mesh(p, s.mesh, "ply"); }},
      {"n.ply", [&](const std::string& p) { io::write_mesh(p, s.mesh, "plyb"); }},
      {"o.obj", [&](const std::string& p) { io::write_mesh(p, s.mesh, "obj"); }},
  };
  for (const Case& c : cases) {
    const std::string path = (dir / c.file).string();
    c.write(path);
    INFO(c.file);
    const pipeline::Part part = pipeline::load_part(path);
    CHECK(part.kind == pipeline::PartKind::mesh);
    CHECK(part.faces == s.mesh.num_faces());
    const Geometry g = geometry(part.mesh);
    CHECK(g.area == Approx(ref.area).epsilon(1e-5));
    CHECK((g.centroid - ref.centroid).norm() < 1e-4);
    CHECK((g.lo - ref.lo).norm() < 1e-4);
    CHECK((g.hi - ref.hi).norm() < 1e-4);
    // Welded: a closed cone of a single surface has as many vertices as the generator made,
    // less the duplicate seam and pole vertices.
    CHECK(part.closed);
    const Analysis a = pipeline::analyze_part(part);
    CHECK(a.symmetry().pair == LowerPair::revolute);
  }
  fs::remove_all(dir);
}

TEST_CASE("3MF: a hand-made package (tests/data/make_3mf.py) loads with its geometry", "[io]") {
  const pipeline::Part part = pipeline::load_part(std::string(REULEAUX_SOURCE_DIR) + "/tests/data/box.3mf");
  CHECK(part.format == "3mf");
  CHECK(part.faces == 12);
  CHECK(part.vertices == 8);
  CHECK(part.closed);
  CHECK(geometry(part.mesh).area == Approx(2 * (20 * 14 + 14 * 10 + 20 * 10)).epsilon(1e-6));
  CHECK(pipeline::analyze_part(part).symmetry().pair == LowerPair::none);
}

TEST_CASE("every point-cloud format round-trips, with and without normals", "[io]") {
  const fs::path dir = temp_dir("clouds");
  std::mt19937_64 gen(41);
  const shapes::Shape s = shapes::place(shapes::make("sphere", {64, 8}), SE3<double>::translation(Vec3(5, -3, 2)), 2);
  const SurfaceSamples ref = shapes::sample(s, 3000, 0, gen);
  struct Case {
    std::string file;
    bool normals;
    std::function<void(const std::string&)> write;
  };
  const std::vector<Case> cases = {
      {"a.xyz", false, [&](const std::string& p) { io::write_xyz(p, ref, false); }},
      {"b.pwn", true, [&](const std::string& p) { io::write_xyz(p, ref, true); }},
      {"c.ply", true, [&](const std::string& p) { io::write_ply_cloud(p, ref, true, true); }},
      {"d.ply", false, [&](const std::string& p) { io::write_ply_cloud(p, ref, false, false); }},
      {"e.pcd", true, [&](const std::string& p) { io::write_pcd(p, ref.points, ref.normals, "ascii"); }},
      {"f.pcd", false, [&](const std::string& p) { io::write_pcd(p, ref.points, Eigen::Matrix3Xd(), "binary"); }},
      {"g.pcd", true, [&](const std::string& p) { io::write_pcd(p, ref.points, ref.normals, "binary_compressed"); }},
      {"h.pcd", false, [&](const std::string& p) { io::write_pcd_ascii(p, ref, false); }},
  };
  for (const Case& c : cases) {
    const std::string path = (dir / c.file).string();
    c.write(path);
    INFO(c.file);
    const pipeline::Part part = pipeline::load_part(path);
    CHECK(part.kind == pipeline::PartKind::points);
    CHECK(part.normals == (c.normals ? pipeline::NormalSource::given : pipeline::NormalSource::estimated));
    CHECK(part.points == ref.size());
    // Points come back in order to float precision.
    CHECK(max_abs(part.samples.points - ref.points) < 1e-5);
    const Analysis a = pipeline::analyze_part(part);
    CHECK(a.symmetry().pair == LowerPair::spherical);
    CHECK((a.symmetry().center - Vec3(5, -3, 2)).norm() < 0.01);
    CHECK(a.symmetry().radius == Approx(2).epsilon(0.01));
  }
  fs::remove_all(dir);
}

TEST_CASE("a corpus of broken files: each gives one clear line naming the file and the reason", "[io]") {
  const fs::path dir = temp_dir("broken");
  const shapes::Shape s = shapes::make("box", {8, 2});
  io::write_stl_binary((dir / "good.stl").string(), s.mesh);
  std::string good;
  {
    std::ifstream in(dir / "good.stl", std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), {});
  }
  write_text(dir / "truncated.stl", good.substr(0, good.size() - 30));
  std::string billions = good.substr(0, 84);
  const std::uint32_t huge = 2'000'000'000u;
  std::memcpy(&billions[80], &huge, 4);
  write_text(dir / "billions.stl", billions + good.substr(84, 500));
  write_text(dir / "short.stl", "abc");
  write_text(dir / "empty.obj", "");
  write_text(dir / "nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  write_text(dir / "huge.ply",
             "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
             "property float y\nproperty float z\nend_header\n0000");
  write_text(dir / "huge.off", "OFF\n3000000000 1 0\n0 0 0\n");
  write_text(dir / "huge.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3000000000\n"
             "HEIGHT 1\nPOINTS 3000000000\nDATA binary\n0000");
  write_text(dir / "garbage.xyz", "1 2 3\n4 5 six\n");
  write_text(dir / "ragged.xyz", "1 2 3\n4 5 6 7\n");
  write_text(dir / "nan.xyz", "nan 0 0\ninf 1 1\n");
  write_text(dir / "identical.xyz", "1 2 3\n1 2 3\n1 2 3\n1 2 3\n1 2 3\n1 2 3\n1 2 3\n1 2 3\n1 2 3\n1 2 3\n");
  {
    std::ofstream z(dir / "zero_normals.pwn");
    for (int i = 0; i < 50; ++i) z << i << ' ' << (i * 7) % 11 << ' ' << (i * 3) % 5 << " 0 0 0\n";
  }
  write_text(dir / "part.step", "ISO-10303-21;");
  write_text(dir / "part.sldprt", "not readable here");
  write_text(dir / "drawing.step", "solid x\nendsolid x\n");
  write_text(dir / "noext", "solid x\nendsolid x\n");
  write_text(dir / "junk.stl", std::string(200, '\x07'));
  fs::create_directories(dir / "folder.stl");

  const std::vector<std::pair<std::string, std::string>> expected = {
      {"missing.stl", "no such file"},
      {"folder.stl", "is a directory"},
      {"truncated.stl", "truncated binary STL"},
      {"billions.stl", "2000000000"},
      {"short.stl", "truncated binary STL"},
      {"empty.obj", "the file is empty"},
      {"nofaces.obj", "no triangles"},
      {"huge.ply", "4000000000"},
      {"huge.off", "3000000000"},
      {"huge.pcd", "3000000000"},
      {"garbage.xyz", "line 2: not a number"},
      {"ragged.xyz", "line 2: expected 3 or 6 numbers"},
      {"nan.xyz", "no finite points"},
      {"identical.xyz", "all points are identical"},
      {"zero_normals.pwn", "no point has a usable normal"},
      {"part.step", "the STEP reader (OpenCASCADE) could not parse the file"},
      {"drawing.step", "not a STEP file (no ISO-10303-21 header)"},
      {"part.sldprt", "unknown extension '.sldprt'"},
      {"noext", "no file extension"},
      {"junk.stl", "truncated binary STL"},
  };
  for (const auto& [file, reason] : expected) {
    const std::string e = load_error(dir / file);
    INFO(file << " → " << e);
    CHECK(e.find((dir / file).string()) == 0);   // names the file first
    CHECK(e.find(reason) != std::string::npos);  // and says why
    CHECK(e.find('\n') == std::string::npos);    // on one line
  }
  // The configurable limits refuse a good file before reading it.
  pipeline::PartOptions small;
  small.limits.max_elements = 10;
  CHECK(load_error(dir / "good.stl", small).find("limit") != std::string::npos);
  small = {};
  small.limits.max_file_bytes = 100;
  CHECK(load_error(dir / "good.stl", small).find("over the limit") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("crease-aware normals on a capped cylinder: sides radial, caps axial", "[io][normals]") {
  const fs::path dir = temp_dir("crease");
  shapes::Shape s = shapes::make("capped_cylinder", {24, 4});  // 24 segments: 15° between side facets
  io::write_stl_binary((dir / "c.stl").string(), s.mesh);
  const pipeline::Part part = pipeline::load_part((dir / "c.stl").string());
  REQUIRE(part.normals == pipeline::NormalSource::smooth);
  const TriangleMesh& m = part.mesh;
  int side = 0, cap = 0;
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Vec3 p = m.vertices.col(m.faces(c, f));
      const Vec3 n = m.corner_normals.col(3 * f + c);
      const Vec3 face = (m.vertices.col(m.faces(1, f)) - m.vertices.col(m.faces(0, f)))
                            .cross(m.vertices.col(m.faces(2, f)) - m.vertices.col(m.faces(0, f)))
                            .normalized();
      if (std::abs(face.z()) > 0.99) {  // a cap face: its corners keep the axial normal
        CHECK(std::abs(n.z()) > 1 - 1e-12);
        ++cap;
      } else {  // a side face: its corners get the radial direction of the vertex
        const Vec3 radial = Vec3(p.x(), p.y(), 0).normalized();
        CHECK(std::abs(n.dot(radial)) > 1 - 1e-9);
        ++side;
      }
    }
  CHECK(side > 0);
  CHECK(cap > 0);
  // With face normals the coarse side is a prism and the rotation is resisted; smooth keeps it.
  pipeline::PartOptions face;
  face.normals = pipeline::NormalMode::face;
  const Analysis flat = pipeline::analyze_part(pipeline::load_part((dir / "c.stl").string(), face));
  const Analysis smooth = pipeline::analyze_part(part);
  CHECK(smooth.symmetry().pair == LowerPair::revolute);
  CHECK(flat.classification.spectrum.rms_angle()(0) > 0.05);
  fs::remove_all(dir);
}

namespace {

/// The face normal of face f.
Vec3 face_normal(const TriangleMesh& m, Eigen::Index f) {
  return (m.vertices.col(m.faces(1, f)) - m.vertices.col(m.faces(0, f)))
      .cross(m.vertices.col(m.faces(2, f)) - m.vertices.col(m.faces(0, f)))
      .normalized();
}

}  // namespace

TEST_CASE("a face of its own keeps its plane's normal beside a 35° chamfer and a tangent fillet, while a coarse prism's facets stay smooth",
          "[io][normals]") {
  // A profile extruded along z: the top y = 7 from x = 0 to 8 turns by 35° into a chamfer down to
  // x = 10 (the chamfer then meets the side x = 10 at 55°, a crease); its left end rounds into the
  // side x = 0 by a quarter circle of radius 2 about (2, 5) in 8 facets (11.25° each).
  std::vector<Eigen::Vector2d> profile{{10, 0}, {10, 7 - 2 * std::tan(35 * M_PI / 180)}, {8, 7}};
  const Eigen::Vector2d centre(2, 5);
  for (int k = 0; k <= 8; ++k) {
    const double a = M_PI / 2 + k * (M_PI / 2) / 8;  // from straight up (the top) to straight left (the side)
    profile.push_back(centre + 2 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  profile.push_back({0, 0});
  TriangleMesh m = shapes::extruded(profile, 5);
  weld_vertices(m);
  compute_crease_normals(m);
  const Vec3 chamfer = Vec3(std::sin(35 * M_PI / 180), std::cos(35 * M_PI / 180), 0);
  double worst_top = 0, worst_chamfer = 0, worst_fillet = 0, tangent_fillet = 0;
  int fillet = 0;
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const Vec3 face = face_normal(m, f);
    for (int c = 0; c < 3; ++c) {
      const Vec3 p = m.vertices.col(m.faces(c, f)), n = m.corner_normals.col(3 * f + c);
      if (face.dot(Vec3::UnitY()) > 1 - 1e-12) worst_top = std::max(worst_top, std::acos(std::min(1.0, n.dot(Vec3::UnitY()))));
      if (face.dot(chamfer) > 1 - 1e-12) worst_chamfer = std::max(worst_chamfer, std::acos(std::min(1.0, n.dot(chamfer))));
      // A fillet facet's corners: the arc's own normal there, radial from its centre.
      const bool on_fillet = std::abs(face.z()) < 1e-9 && face.x() < -1e-6 && face.y() > 1e-6;
      if (!on_fillet) continue;
      ++fillet;
      const Vec3 radial = Vec3(p.x() - centre.x(), p.y() - centre.y(), 0).normalized();
      const double err = std::acos(std::min(1.0, n.dot(radial)));
      worst_fillet = std::max(worst_fillet, err);
      if (p.y() > 7 - 1e-9) tangent_fillet = std::max(tangent_fillet, err);
    }
  }
  INFO("top " << worst_top << ", chamfer " << worst_chamfer << ", fillet " << worst_fillet << " (at the tangent edge " << tangent_fillet << ") rad");
  CHECK(worst_top < 1e-9);      // averaged with the chamfer it would lean by about 17°
  CHECK(worst_chamfer < 1e-9);  // its edges are the top's (cut) and a crease
  REQUIRE(fillet > 0);
  // Where the fillet leaves the top tangentially, averaging the top's normal with the first
  // facet's gives a quarter of the facet turn, 2.8°; extrapolated along the arc it is nearer.
  CHECK(tangent_fillet < 0.5 * (11.25 / 4) * M_PI / 180);
  CHECK(worst_fillet < (11.25 / 2) * M_PI / 180);
  // The top is a face of its own; the chamfer, narrower, and the fillet's facets are not.
  const std::vector<int> own = own_flats(m);
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const Vec3 face = face_normal(m, f);
    if (face.dot(Vec3::UnitY()) > 1 - 1e-12) CHECK(own[std::size_t(f)] >= 0);
    if (face.dot(chamfer) > 1 - 1e-12 || (std::abs(face.z()) < 1e-9 && face.x() < -1e-6 && face.y() > 1e-6)) CHECK(own[std::size_t(f)] < 0);
  }
  // A coarse regular prism's facets (10 and 16 per turn) are each as wide as the next: none is a
  // face of its own, and the smooth side normals stay radial.
  for (int n : {10, 16}) {
    TriangleMesh prism = shapes::extruded(shapes::regular_polygon(n, 3), 4);
    weld_vertices(prism);
    const std::vector<int> none = own_flats(prism);
    for (Eigen::Index f = 0; f < prism.faces.cols(); ++f)
      if (std::abs(face_normal(prism, f).z()) < 0.5) CHECK(none[std::size_t(f)] < 0);
  }
}

TEST_CASE("estimated normals on a sampled sphere point radially, with a calibrated variance", "[io][normals]") {
  std::mt19937_64 gen(42);
  const shapes::Shape s = shapes::make("sphere", {64, 8});
  for (double noise : {0.0, 0.005, 0.02}) {
    const SurfaceSamples raw = shapes::sample(s, 20000, noise, gen);
    const SurfaceSamples est = spatial::estimate_normals(raw.points);
    REQUIRE(est.size() > 19000);
    double err2 = 0, predicted = 0;
    for (Eigen::Index i = 0; i < est.points.cols(); ++i) {
      const double c = std::abs(est.normals.col(i).dot(est.points.col(i).normalized()));
      err2 += 1 - c * c;
      predicted += est.normal_variance(i);
    }
    const double rms = std::sqrt(err2 / double(est.size()) / 2), pred = std::sqrt(predicted / double(est.size()));
    INFO("noise " << noise << ": tangential error " << rms << " rad, predicted " << pred);
    CHECK(rms < 0.05);  // the neighbourhood is sized for about 0.03 rad
    // The per-sample variance that the engine subtracts matches the real error within 25 %.
    if (noise > 0) CHECK(pred == Approx(rms).epsilon(0.25));
    if (noise > 0) CHECK(est.position_noise == Approx(noise).epsilon(0.3));
  }
}

TEST_CASE("noisy point samples with estimated normals: every shape classified", "[io][symmetry]") {
  // σ = 0.5 % of the bounding-box diagonal, normals estimated by PCA from the noisy points.
  Rng rng(43);
  std::mt19937_64 gen(43);
  for (const std::string& name : shapes::names()) {
    const shapes::Shape s = shapes::place(shapes::make(name, {96, 24}), random_motion(rng), rng.uniform(0.5, 20));
    const SurfaceSamples raw = shapes::sample(s, 30000, 0.005 * s.truth.size, gen);
    const SurfaceSamples est = spatial::estimate_normals(raw.points);
    const Analysis a = analyze(moment_matrix(est), est, spatial::sample_distance(est));
    const shapes::Errors e = shapes::compare(s.truth, a.symmetry());
    INFO(name << ": found " << to_string(a.symmetry().pair) << " (" << a.demoted_from << "), corrected spectrum "
              << a.classification.corrected_rms_angle.transpose() << ", noise " << a.classification.noise_rms_angle);
    CHECK(e.class_ok);
    CHECK(e.axis_deg <= 1.0);
    CHECK(e.pitch <= 0.02);
  }
}

TEST_CASE("a few percent of wrong normals and stray points do not flip the verdict", "[io][symmetry]") {
  Rng rng(44);
  std::mt19937_64 gen(44);
  for (const std::string name : {"sphere", "tube", "torus", "helicoid", "extrusion", "plane", "ellipsoid"}) {
    const shapes::Shape s = shapes::place(shapes::make(name, {96, 24}), random_motion(rng), 3.0);
    SurfaceSamples raw = shapes::sample(s, 20000, 0, gen);
    // 3 % of the normals replaced by random directions (given-normal clouds: a bad exporter).
    for (Eigen::Index i = 0; i < raw.points.cols(); i += 33) raw.normals.col(i) = rng.unit();
    const SurfaceSamples given = spatial::with_given_normals(raw.points, raw.normals);
    const Analysis a = analyze(moment_matrix(given), given, spatial::sample_distance(given));
    INFO(name << " with wrong normals: " << to_string(a.symmetry().pair) << ", spectrum " << a.classification.corrected_rms_angle.transpose());
    CHECK(a.symmetry().pair == s.truth.pair);
    // 2 % stray points scattered in the bounding box, normals estimated from the points.
    SurfaceSamples stray = shapes::sample(s, 20000, 0, gen);
    const Vec3 lo = stray.points.rowwise().minCoeff(), hi = stray.points.rowwise().maxCoeff();
    for (Eigen::Index i = 0; i < stray.points.cols(); i += 50)
      for (int k = 0; k < 3; ++k) stray.points(k, i) = rng.uniform(lo(k), hi(k));
    const SurfaceSamples est = spatial::estimate_normals(stray.points);
    const Analysis b = analyze(moment_matrix(est), est, spatial::sample_distance(est));
    INFO(name << " with stray points: " << to_string(b.symmetry().pair) << " (" << b.demoted_from << "), spectrum "
              << b.classification.corrected_rms_angle.transpose());
    CHECK(b.symmetry().pair == s.truth.pair);
  }
}

TEST_CASE("parts from memory are prepared as files are: mesh_part and cloud_part", "[io]") {
  // A box wound inside out, written and loaded, and handed over in memory: the same part.
  TriangleMesh box = shapes::make("box").mesh;
  box.faces.row(1).swap(box.faces.row(2));
  box.corner_normals.resize(3, 0);
  const fs::path dir = temp_dir("memory_parts");
  io::write_obj((dir / "box.obj").string(), box);
  const pipeline::Part file = pipeline::load_part((dir / "box.obj").string());
  const pipeline::Part memory = pipeline::mesh_part(box);
  CHECK(memory.closed);
  CHECK(memory.faces_flipped == file.faces_flipped);
  CHECK(memory.faces_flipped == box.num_faces());
  CHECK(memory.mesh.corner_normals.isApprox(file.mesh.corner_normals, 1e-9));
  CHECK(pipeline::analyze_part(memory).symmetry().pair == LowerPair::none);
  CHECK_THROWS_AS(pipeline::mesh_part(TriangleMesh{}), io::LoadError);

  std::mt19937_64 rng(3);
  const SurfaceSamples s = shapes::sample(shapes::make("sphere"), 4000, 0, rng);
  const pipeline::Part given = pipeline::cloud_part(s.points, s.normals), estimated = pipeline::cloud_part(s.points);
  CHECK(given.normals == pipeline::NormalSource::given);
  CHECK(estimated.normals == pipeline::NormalSource::estimated);
  CHECK(pipeline::analyze_part(given).symmetry().pair == LowerPair::spherical);
  CHECK(pipeline::analyze_part(estimated).symmetry().pair == LowerPair::spherical);
  Eigen::Matrix3Xd bad = s.points;
  bad(0, 7) = std::nan("");
  CHECK(pipeline::cloud_part(bad).dropped_points >= 1);
  CHECK_THROWS_AS(pipeline::cloud_part(s.points, s.normals.leftCols(10)), io::LoadError);
  CHECK_THROWS_AS(pipeline::cloud_part(Eigen::Matrix3Xd::Zero(3, 5)), io::LoadError);  // all identical
  fs::remove_all(dir);
}

TEST_CASE("the k-d tree answers as a brute-force search does, for clouds in any order", "[io][tree]") {
  // PointTree stores its points in Morton order and maps its answers back to the input's indices;
  // against an exhaustive search over random, clustered and duplicated points (and a NaN point).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Index n = trial == 0 ? 1 : 400 * trial;
    Eigen::Matrix3Xd p(3, n);
    for (Eigen::Index i = 0; i < n; ++i) p.col(i) = Vec3(g(rng), g(rng), trial == 2 ? 1e-3 * g(rng) : g(rng)) * (1 + 10 * (i % 3));
    if (n > 10) p.col(7) = p.col(3), p.col(9).setConstant(std::numeric_limits<double>::quiet_NaN());
    const std::vector<Eigen::Index> order = spatial::spatial_order(p);
    std::vector<Eigen::Index> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<Eigen::Index> identity(static_cast<std::size_t>(n));
    std::iota(identity.begin(), identity.end(), Eigen::Index(0));
    CHECK(sorted == identity);  // a permutation

    const spatial::PointTree tree(p);
    for (int q = 0; q < 50; ++q) {
      const Vec3 x(g(rng), g(rng), g(rng));
      std::vector<std::pair<double, Eigen::Index>> all;
      for (Eigen::Index i = 0; i < n; ++i)
        if (p.col(i).allFinite()) all.push_back({(p.col(i) - x).squaredNorm(), i});
      std::sort(all.begin(), all.end());
      double d2 = 0;
      const Eigen::Index nearest = tree.nearest(x, &d2);
      CHECK(d2 == Approx(all[0].first));
      CHECK((p.col(nearest) - x).squaredNorm() == Approx(all[0].first));
      const int k = int(std::min<std::size_t>(12, all.size()));
      std::vector<Eigen::Index> idx;
      std::vector<double> dist;
      REQUIRE(tree.neighbours(x, k, idx, dist) == k);
      for (int j = 0; j < k; ++j) CHECK((p.col(idx[std::size_t(j)]) - x).squaredNorm() == Approx(all[std::size_t(j)].first));
      const double r = std::sqrt(all[std::size_t(k - 1)].first) * 1.0000001;
      tree.within(x, r, idx);
      std::sort(idx.begin(), idx.end());
      std::vector<Eigen::Index> expected;
      for (const auto& [dd, i] : all)
        if (dd <= r * r) expected.push_back(i);
      std::sort(expected.begin(), expected.end());
      CHECK(idx == expected);
    }
  }
}
