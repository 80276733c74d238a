// The strict format readers and the mesh repairs: hand-made files that exercise each grammar's
// corners (byte orders, list types, comments, polygons, negative indices, LZF), a property test
// that damaged bytes give a FormatError and nothing else, and orientation and T-junction repair
// checked against the solid they bound.
#include <catch2/catch.hpp>

#include <reuleaux/io/file_types.hpp>
#include <reuleaux/io/formats.hpp>
#include <reuleaux/io/mesh_file.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

#include <cctype>
#include <cstring>
#include <filesystem>
#include <set>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace reuleaux;
using namespace reuleaux::test;
namespace fs = std::filesystem;

namespace {

template <class T>
void put(std::string& s, T x, bool big = false) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

/// Signed volume by the divergence theorem, Σ a · (b × c) / 6: positive when faces wind outward.
double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f)
    v += m.vertices.col(m.faces(0, f)).dot(m.vertices.col(m.faces(1, f)).cross(m.vertices.col(m.faces(2, f)))) / 6;
  return v;
}

/// Faces whose outward side, as wound, lies inside the solid: the point just off the face's
/// centroid along (b − a) × (c − a) is tested by ray parity against every face (brute force, and
/// along another direction than orient_faces uses).
int inward_faces(const TriangleMesh& m) {
  const Eigen::Vector3d dir = Eigen::Vector3d(0.31, -0.83, 0.46).normalized();
  const double eps = 1e-5 * (m.vertices.rowwise().maxCoeff() - m.vertices.rowwise().minCoeff()).norm();
  int inward = 0;
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const Eigen::Vector3d a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)), c = m.vertices.col(m.faces(2, f));
    const Eigen::Vector3d p = (a + b + c) / 3 + eps * (b - a).cross(c - a).normalized();
    int hits = 0;
    for (Eigen::Index g = 0; g < m.faces.cols(); ++g) {
      const Eigen::Vector3d A = m.vertices.col(m.faces(0, g));
      const Eigen::Vector3d e1 = m.vertices.col(m.faces(1, g)) - A, e2 = m.vertices.col(m.faces(2, g)) - A;
      // Solve p + t dir = A + u e1 + v e2 by Cramer's rule.
      Eigen::Matrix3d M;
      M << -dir, e1, e2;
      const double det = M.determinant();
      if (std::abs(det) < 1e-300) continue;
      const Eigen::Vector3d x = M.inverse() * (p - A);
      if (x(0) > 0 && x(1) >= 0 && x(2) >= 0 && x(1) + x(2) <= 1) ++hits;
    }
    inward += hits % 2;
  }
  return inward;
}

}  // namespace

TEST_CASE("PLY: big-endian binary with list types, extra properties and an extra element", "[formats]") {
  std::string b =
      "ply\nformat binary_big_endian 1.0\ncomment made by hand\nelement vertex 4\nproperty double x\n"
      "property uchar red\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "element face 1\nproperty list ushort int vertex_indices\nproperty uchar flags\n"
      "element edge 1\nproperty list uchar uint vertex_pair\nend_header\n";
  const double xs[4] = {0, 1, 1, 0}, ys[4] = {0, 0, 2, 2};
  for (int i = 0; i < 4; ++i) {
    put(b, xs[i], true), put(b, std::uint8_t(200), true), put(b, float(ys[i]), true), put(b, float(-3), true);
    put(b, 0.f, true), put(b, 0.f, true), put(b, 1.f, true);
  }
  put(b, std::uint16_t(4), true);
  for (int i : {0, 1, 2, 3}) put(b, std::int32_t(i), true);
  put(b, std::uint8_t(7), true);
  put(b, std::uint8_t(2), true), put(b, std::uint32_t(0), true), put(b, std::uint32_t(1), true);
  const io::RawGeometry g = io::read_ply(b);
  REQUIRE(g.vertices.cols() == 4);
  CHECK(g.vertices.col(2).isApprox(Eigen::Vector3d(1, 2, -3)));
  REQUIRE(g.normals.cols() == 4);
  CHECK(g.normals.col(3).isApprox(Eigen::Vector3d(0, 0, 1)));
  REQUIRE(g.faces.cols() == 2);  // the quad as a fan
  CHECK(g.polygons_split == 1);
  CHECK(g.faces.col(1) == Eigen::Vector3i(0, 2, 3));
  // One byte short anywhere in the body is an error, not a read past the end.
  for (std::size_t cut = b.size() - 1; cut > b.find("end_header"); cut -= 7)
    CHECK_THROWS_AS(io::read_ply(std::string_view(b).substr(0, cut)), io::FormatError);
}

TEST_CASE("PLY: ascii, little-endian, out-of-range indices and hostile counts", "[formats]") {
  const std::string ascii =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
      "element face 1\r\nproperty list uchar int vertex_index\r\nend_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n";
  const io::RawGeometry g = io::read_ply(ascii);
  CHECK(g.vertices.cols() == 3);
  CHECK(g.faces.cols() == 1);
  std::string bad = ascii;
  bad.replace(bad.rfind("3 0 1 2"), 7, "3 0 1 9");
  CHECK_THROWS_WITH(io::read_ply(bad), Catch::Contains("out of range"));
  bad = ascii;
  bad.replace(bad.rfind("3 0 1 2"), 7, "3 0 1 -1");
  CHECK_THROWS_WITH(io::read_ply(bad), Catch::Contains("out of range"));
  std::string le =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  put(le, 0.f), put(le, 0.f), put(le, 0.f), put(le, std::uint32_t(4000000000u));
  CHECK_THROWS_AS(io::read_ply(le), io::FormatError);  // a list longer than the file
  CHECK_THROWS_WITH(io::read_ply("ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\nproperty float x\nend_header\n"),
                    Catch::Contains("99999999999"));
  CHECK_THROWS_WITH(io::read_ply("ply\nformat ascii 2.0\nend_header\n"), Catch::Contains("version"));
  CHECK_THROWS_WITH(io::read_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"), Catch::Contains("end_header"));
}

TEST_CASE("OFF: comments, colour columns, counts on the magic line, polygons", "[formats]") {
  const io::RawGeometry g = io::read_off(
      "# a comment\nCOFF 4 1 0   # counts here\n0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n"
      "1 1 0 255 0 0 255\n\n0 1 0 255 0 0 255 # last\n4 0 1 2 3 0.5 0.5 0.5\n");
  CHECK(g.vertices.cols() == 4);
  CHECK(g.faces.cols() == 2);
  const io::RawGeometry n = io::read_off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  REQUIRE(n.normals.cols() == 3);
  CHECK(n.normals.col(1).z() == 1);
  CHECK_THROWS_WITH(io::read_off("OFF\n3 1 0\n0 0 0\n1 0 0\n"), Catch::Contains("truncated"));
  CHECK_THROWS_WITH(io::read_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"), Catch::Contains("out of range"));
  CHECK_THROWS_WITH(io::read_off("OFF BINARY\n"), Catch::Contains("binary"));
}

TEST_CASE("OBJ: v/t/n corners, negative indices, polygons, other statements ignored", "[formats]") {
  const io::RawGeometry g = io::read_obj(
      "mtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
      "usemtl m\ns off\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -4//1 -3//1 -2//1\nl 1 2\n");
  CHECK(g.vertices.cols() == 4);
  REQUIRE(g.faces.cols() == 3);
  CHECK(g.faces.col(2) == Eigen::Vector3i(0, 1, 2));
  CHECK_THROWS_WITH(io::read_obj("v 0 0 0\nf 1 2 3\n"), Catch::Contains("out of range"));
  CHECK_THROWS_WITH(io::read_obj("v 0 0 0\nf 0 1 1\n"), Catch::Contains("bad face corner"));
  // Objects and groups name the bodies: every triangle (a quad's two included) knows its own; a
  // group named again continues; faces before any name are −1.
  const io::RawGeometry b =
      io::read_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\no base plate\nf 1 2 3 4\ng pin left\nf 2 3 4\no base plate\nf 1 3 4\n");
  CHECK(g.groups == std::vector<std::string>{"thing"});
  REQUIRE(b.groups == (std::vector<std::string>{"base plate", "pin left"}));
  CHECK(b.face_group == (std::vector<int>{-1, 0, 0, 1, 0}));
}

TEST_CASE("STL: ascii with a binary-looking name, binary that starts with 'solid'", "[formats]") {
  const io::RawGeometry a = io::read_stl(
      "solid \x01\x02 name\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
      "   vertex 0 1 0\n  endloop\n endfacet\nendsolid\n");
  CHECK(a.faces.cols() == 1);
  std::string b = "solid binary header";
  b.resize(80, ' ');
  put(b, std::uint32_t(1));
  for (int k = 0; k < 12; ++k) put(b, float(k % 3 == 0));
  put(b, std::uint16_t(0));
  const io::RawGeometry g = io::read_stl(b);
  REQUIRE(g.faces.cols() == 1);
  CHECK(g.vertices.col(0) == Eigen::Vector3d(1, 0, 0));
  CHECK_THROWS_WITH(io::read_stl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n"), Catch::Contains("three numbers"));
}

TEST_CASE("PCD: every encoding PCL writes reads back exactly, fields in any order", "[formats]") {
  const fs::path dir = temp_dir("pcd");
  Rng rng(5);
  Eigen::Matrix3Xd p(3, 777), n(3, 777);
  for (int i = 0; i < 777; ++i) p.col(i) = rng.in_ball(10), n.col(i) = rng.unit();
  p.col(5) = Eigen::Vector3d::Constant(std::nan(""));  // an organised cloud's hole
  for (const char* enc : {"ascii", "binary", "binary_compressed"}) {
    INFO(enc);
    io::write_pcd((dir / "c.pcd").string(), p, n, enc);  // PCL's writer: an independent implementation
    const io::RawGeometry g = io::read_pcd(slurp(dir / "c.pcd"));
    REQUIRE(g.vertices.cols() == 777);
    REQUIRE(g.normals.cols() == 777);
    CHECK(std::isnan(g.vertices(0, 5)));
    Eigen::Matrix3Xd dp = g.vertices - p;
    dp.col(5).setZero();
    CHECK(dp.cwiseAbs().maxCoeff() < 1e-5);
    CHECK((g.normals - n).cwiseAbs().maxCoeff() < 1e-6);
  }
  // Hand-made: a double-precision field order z, x, y with an rgb field between.
  std::string h =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS z rgb x y\nSIZE 8 4 4 4\nTYPE F U F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) put(h, double(i + 0.5)), put(h, std::uint32_t(0)), put(h, float(i)), put(h, float(-i));
  const io::RawGeometry g = io::read_pcd(h);
  REQUIRE(g.vertices.cols() == 2);
  CHECK(g.vertices.col(1) == Eigen::Vector3d(1, -1, 1.5));
  CHECK(g.normals.cols() == 0);
  CHECK_THROWS_WITH(io::read_pcd(h.substr(0, h.size() - 1)), Catch::Contains("truncated"));
  // A field of COUNT 0 has no column: refused, not read past the row (a libFuzzer finding,
  // tests/data/crashers/fuzz-pcd-*.pcd).
  CHECK_THROWS_WITH(io::read_pcd("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 0\nWIDTH 2\nDATA ascii\n0 1\n0 1\n"),
                    Catch::Contains("COUNT must be 1 to 4096"));
  fs::remove_all(dir);
}

TEST_CASE("damaged bytes of every format give a FormatError or a geometry, never anything else", "[formats][property]") {
  // Seeds in every format and encoding, made by our writers and by assimp's and PCL's.
  const fs::path dir = temp_dir("damage");
  const shapes::Shape s = shapes::make("torus", {12, 2});
  std::mt19937_64 gen(3);
  const SurfaceSamples pts = shapes::sample(s, 200, 0, gen);
  io::write_stl_binary((dir / "a.stl").string(), s.mesh);
  io::write_stl_ascii((dir / "b.stl").string(), s.mesh);
  io::write_ply_mesh((dir / "c.ply").string(), s.mesh, true);
  io::write_ply_mesh((dir / "d.ply").string(), s.mesh, false);
  io::write_off((dir / "e.off").string(), s.mesh);
  io::write_obj((dir / "f.obj").string(), s.mesh);
  io::write_mesh((dir / "g.ply").string(), s.mesh, "plyb");
  io::write_pcd((dir / "h.pcd").string(), pts.points, pts.normals, "binary_compressed");
  io::write_pcd((dir / "i.pcd").string(), pts.points, pts.normals, "binary");
  io::write_pcd((dir / "j.pcd").string(), pts.points, pts.normals, "ascii");
  io::write_xyz((dir / "k.xyz").string(), pts, true);
  using Reader = io::RawGeometry (*)(std::string_view, const io::LoadLimits&);
  const std::vector<std::pair<std::string, Reader>> seeds = {{"a.stl", io::read_stl}, {"b.stl", io::read_stl},        {"c.ply", io::read_ply},
                                                             {"d.ply", io::read_ply}, {"e.off", io::read_off},        {"f.obj", io::read_obj},
                                                             {"g.ply", io::read_ply}, {"h.pcd", io::read_pcd},        {"i.pcd", io::read_pcd},
                                                             {"j.pcd", io::read_pcd}, {"k.xyz", io::read_text_points}};
  std::mt19937_64 rng(11);
  int errors = 0, read = 0;
  for (const auto& [file, reader] : seeds) {
    const std::string good = slurp(dir / file);
    for (int trial = 0; trial < 150; ++trial) {
      std::string d = good;
      switch (trial % 4) {
        case 0: d.resize(std::uniform_int_distribution<std::size_t>(0, d.size() - 1)(rng)); break;
        case 1:
          for (int k = 0; k < 10; ++k) d[std::uniform_int_distribution<std::size_t>(0, d.size() - 1)(rng)] = char(rng());
          break;
        case 2: {  // a header byte, where counts live
          const std::size_t i = std::uniform_int_distribution<std::size_t>(0, std::min<std::size_t>(300, d.size() - 1))(rng);
          d[i] = "0123456789-.e \n\xff"[rng() % 16];
          break;
        }
        default: d.insert(std::uniform_int_distribution<std::size_t>(0, d.size())(rng), std::string(rng() % 64, char(rng())));
      }
      INFO(file << " trial " << trial);
      try {
        const io::RawGeometry g = reader(d, {});
        ++read;
        // What comes back is well-formed: indices in range, one normal per vertex or none.
        if (g.faces.cols() > 0) {
          CHECK(g.faces.minCoeff() >= 0);
          CHECK(g.faces.maxCoeff() < g.vertices.cols());
        }
        CHECK((g.normals.cols() == 0 || g.normals.cols() == g.vertices.cols()));
      } catch (const io::FormatError& e) {
        ++errors;
        CHECK(std::string(e.what()).find('\n') == std::string::npos);
      }
    }
  }
  CHECK(errors > 100);  // the damage was real
  CHECK(read > 100);    // and not everything was refused
  fs::remove_all(dir);
}

TEST_CASE("orient_faces: a box, a hollow sphere and random parts wound at random come out outward", "[mesh]") {
  Rng rng(21);
  for (const char* name : {"box", "sphere", "torus", "capped_cylinder"}) {
    INFO(name);
    const shapes::Shape s = shapes::place(shapes::make(name, {24, 4}), exp(Twist<double>(rng.unit(), rng.in_ball(5))), 3);
    TriangleMesh m = s.mesh;
    m.corner_normals.resize(3, 0);
    weld_vertices(m);
    for (Eigen::Index f = 0; f < m.faces.cols(); ++f)
      if (rng.uniform() < 0.5) std::swap(m.faces(1, f), m.faces(2, f));
    REQUIRE(inward_faces(m) > 0);
    CHECK(orient_faces(m) > 0);
    CHECK(inward_faces(m) == 0);
    CHECK(signed_volume(m) > 0);
  }
  // A hollow sphere: the inner wall's normals point into the cavity, i.e. out of the solid shell.
  TriangleMesh outer = shapes::make("sphere", {32, 4}).mesh, inner = outer;
  outer.corner_normals.resize(3, 0), inner.corner_normals.resize(3, 0);
  const Eigen::Vector3d c = outer.vertices.rowwise().mean();
  inner.vertices = ((inner.vertices.colwise() - c) * 0.5).colwise() + c;
  TriangleMesh shell;
  shell.vertices.resize(3, outer.vertices.cols() + inner.vertices.cols());
  shell.vertices << outer.vertices, inner.vertices;
  shell.faces.resize(3, outer.faces.cols() + inner.faces.cols());
  shell.faces << outer.faces, (inner.faces.array() + int(outer.vertices.cols())).matrix();
  weld_vertices(shell);
  const double v_outer = std::abs(signed_volume(outer)), v_shell = v_outer * (1 - 0.125);
  for (Eigen::Index f = 0; f < shell.faces.cols(); f += 3) std::swap(shell.faces(1, f), shell.faces(2, f));
  orient_faces(shell);
  CHECK(inward_faces(shell) == 0);
  CHECK(signed_volume(shell) == Approx(v_shell).epsilon(1e-3));
  // An open patch keeps the winding of most of its faces.
  TriangleMesh patch = shapes::make("tube_patch").mesh;
  patch.corner_normals.resize(3, 0);
  weld_vertices(patch);
  const TriangleMesh before = patch;
  std::swap(patch.faces(1, 0), patch.faces(2, 0));
  CHECK(orient_faces(patch) == 1);
  CHECK(patch.faces == before.faces);
}

TEST_CASE("split_t_junctions closes a box whose face was split on one side only", "[mesh]") {
  TriangleMesh m = shapes::make("box").mesh;
  m.corner_normals.resize(3, 0);
  weld_vertices(m);
  REQUIRE(is_closed(m));
  const double area = surface_area(m);
  // Split face 0 at the midpoint of its first edge: the neighbour across that edge keeps the
  // whole edge, so the new vertex is a T-junction and the box has a crack.
  const int a = m.faces(0, 0), b = m.faces(1, 0), c = m.faces(2, 0);
  const Eigen::Index mid = m.vertices.cols();
  m.vertices.conservativeResize(3, mid + 1);
  m.vertices.col(mid) = (m.vertices.col(a) + m.vertices.col(b)) / 2;
  m.faces.col(0) = Eigen::Vector3i(a, int(mid), c);
  m.faces.conservativeResize(3, m.faces.cols() + 1);
  m.faces.col(m.faces.cols() - 1) = Eigen::Vector3i(int(mid), b, c);
  REQUIRE_FALSE(is_closed(m));
  CHECK(boundary_edges(m).size() == 3);
  CHECK(split_t_junctions(m) == 1);
  CHECK(is_closed(m));
  CHECK(surface_area(m) == Approx(area).epsilon(1e-12));
  // A real gap (a face removed) is not closed by it, and is reported where it is.
  m.faces.conservativeResize(3, m.faces.cols() - 1);
  CHECK(split_t_junctions(m) == 0);
  CHECK_FALSE(boundary_edges(m).empty());
}

TEST_CASE("loading repairs inward faces and drops absurd coordinates, and says so", "[io]") {
  const fs::path dir = temp_dir("repair");
  TriangleMesh box = shapes::make("box").mesh;
  for (Eigen::Index f = 0; f < box.faces.cols(); f += 2) std::swap(box.faces(1, f), box.faces(2, f));
  io::write_stl_binary((dir / "inward.stl").string(), box);
  const pipeline::Part p = pipeline::load_part((dir / "inward.stl").string());
  CHECK(p.closed);
  CHECK(p.faces_flipped == std::size_t((box.faces.cols() + 1) / 2));
  CHECK(signed_volume(p.mesh) > 0);
  std::ofstream((dir / "absurd.xyz").string()) << "0 0 0\n1 0 0\n0 1 0\n1e300 0 0\nnan 1 1\n1 1 0\n0.5 0.2 0\n0.2 0.5 0\n";
  const pipeline::Part c = pipeline::load_part((dir / "absurd.xyz").string());
  CHECK(c.dropped_points >= 2);
  CHECK(c.samples.points.cwiseAbs().maxCoeff() <= 1);
  fs::remove_all(dir);
}

TEST_CASE("the extension table: one entry per extension, found whatever its case, each reader on its own format", "[formats]") {
  std::set<std::string> seen;
  for (const io::FileType& t : io::file_types()) {
    CHECK(seen.insert(t.extension).second);
    CHECK(std::string(t.extension) == io::extension_of(std::string("x.") + t.extension));
    CHECK((t.mesh || t.cloud));
    const io::FileType* back = io::file_type(std::string("dir.v2/Part.") + [&] {
      std::string e = t.extension;
      for (char& c : e) c = char(std::toupper(static_cast<unsigned char>(c)));
      return e;
    }());
    REQUIRE(back != nullptr);
    CHECK(back->reader == t.reader);
  }
  CHECK(io::file_type("part.step")->reader == io::Reader::cad);  // STEP and IGES: OpenCASCADE, not a byte reader
  CHECK(io::file_type("part.sldprt") == nullptr);
  CHECK(io::file_type("noextension") == nullptr);
  CHECK(io::extension_of("a.b/c") == "");
  // Each byte reader reads what the writers write of its own format.
  const shapes::Shape box = shapes::make("box");
  const std::filesystem::path dir = test::temp_dir("file_types");
  io::write_obj((dir / "b.obj").string(), box.mesh);
  io::write_off((dir / "b.off").string(), box.mesh);
  io::write_stl_binary((dir / "b.stl").string(), box.mesh);
  for (const char* name : {"b.obj", "b.off", "b.stl"}) {
    const io::FileType* t = io::file_type(name);
    REQUIRE(t != nullptr);
    const io::RawGeometry g = io::read_bytes_as(t->reader, test::slurp((dir / name).string()));
    CHECK(g.faces.cols() == box.mesh.faces.cols());
  }
  CHECK_THROWS_AS(io::read_bytes_as(io::Reader::scene, "x"), std::invalid_argument);
}
