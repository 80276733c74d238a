// STEP and IGES against truth by construction: solids built with OpenCASCADE's modelling API
// (shapes/cad_solids.hpp), placed off the axes, written, read back through the reader and the
// whole pipeline, and checked against the numbers they were built from; the product structure of a
// written assembly; units; damaged files; and MFCAD's real STEP parts, every face's plane found.
#include <catch2/catch.hpp>

#include <reuleaux/assembly/joints.hpp>
#include <reuleaux/io/cad.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/shapes/cad_solids.hpp>

#include "support.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

using namespace reuleaux;
using namespace reuleaux::test;
namespace fs = std::filesystem;

namespace {

/// The face counts by CAD type that each solid has by construction.
std::map<std::string, int> expected_faces(const std::string& name) {
  if (name == "box") return {{"plane", 6}};
  if (name == "cylinder" || name == "cone") return {{name, 1}, {"plane", 2}};
  if (name == "sphere" || name == "torus") return {{name, 1}};
  if (name == "revolved_spline") return {{"revolution", 1}, {"plane", 2}};
  if (name == "extruded_spline") return {{"extrusion", 1}};
  if (name == "filleted_block") return {{"plane", 6}, {"cylinder", 12}, {"sphere", 8}};  // faces, edge blends, corner blends
  if (name == "chamfered_block") return {{"plane", 26}};                                 // 6 faces, 12 edge and 8 corner chamfers
  if (name == "thread") return {{"bspline", 1}};                                         // a ruled surface between two helices
  // The L's planes (its sides split where the two boxes were fused), the inner-corner fillet and
  // the three holes.
  if (name == "bracket") return {{"plane", 14}, {"cylinder", 4}};
  if (name == "stepped_shaft") return {{"plane", 4}, {"cylinder", 3}, {"cone", 2}};  // ends and shoulders; three diameters; two chamfers
  return {};
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))); }
double distance_to_line(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& d) {
  const Eigen::Vector3d r = p - q;
  return (r - r.dot(d.normalized()) * d.normalized()).norm();
}

/// Each patch agrees with the B-rep faces it is the union of: one CAD type, and the engine's class
/// and parameters those of the faces' surface, to `tol` of the part's size.
void require_patches_match_faces(const pipeline::Part& part, const Segmentation& s, double size, double tol) {
  const pipeline::CadSurface& cad = *part.cad;
  std::vector<int> covered(cad.faces.size(), 0);
  for (const Patch& p : s.patches) {
    REQUIRE(!p.cad_faces.empty());
    const io::CadFace& f = cad.faces[std::size_t(p.cad_faces[0])];
    INFO("patch " << p.id << " " << to_string(p.symmetry.pair) << " CAD " << p.cad_type);
    CHECK(p.cad_type == io::to_string(f.type));
    for (int k : p.cad_faces) ++covered[std::size_t(k)];
    switch (f.type) {
      case io::CadSurfaceType::plane:
        CHECK(p.symmetry.pair == LowerPair::planar);
        CHECK(angle_between(p.symmetry.normal, f.direction) < tol);
        CHECK(p.symmetry.normal.dot(f.direction) > 0);  // outward, as the B-rep says
        CHECK(std::abs((p.symmetry.point - f.location).dot(f.direction)) < tol * size);
        break;
      case io::CadSurfaceType::cylinder:
        CHECK(p.symmetry.pair == LowerPair::cylindrical);
        CHECK(angle_between(p.symmetry.axis_direction, f.direction) < tol);
        CHECK(distance_to_line(p.symmetry.axis_point, f.location, f.direction) < tol * size);
        CHECK(p.symmetry.radius == Approx(f.radius).epsilon(tol));
        break;
      case io::CadSurfaceType::sphere:
        CHECK(p.symmetry.pair == LowerPair::spherical);
        CHECK((p.symmetry.center - f.location).norm() < tol * size);
        CHECK(p.symmetry.radius == Approx(f.radius).epsilon(tol));
        break;
      default: break;
    }
  }
  for (int c : covered) CHECK(c == 1);  // every face in exactly one patch
}

pipeline::Part written_and_read(const std::string& name, const fs::path& file, shapes::cad::Solid& solid, const std::string& unit = "MM") {
  solid = shapes::cad::write(name, file.string(), unit);
  return pipeline::load_part(file.string());
}

}  // namespace

TEST_CASE("STEP solids read back exact: class, axis, pitch and radii as built, to 1e-9", "[cad]") {
  const fs::path dir = temp_dir("cad_solids");
  for (const std::string& name : shapes::cad::names()) {
    INFO(name);
    shapes::cad::Solid solid;
    const pipeline::Part part = written_and_read(name, dir / (name + ".step"), solid);
    REQUIRE(part.cad);
    // The faces OpenCASCADE reports back are those the solid was built with, and the builder's own
    // count before writing agrees (a round trip through the file).
    std::map<std::string, int> types;
    for (const io::CadFace& f : part.cad->faces) ++types[io::to_string(f.type)];
    CHECK(types == expected_faces(name));
    CHECK(std::map<std::string, int>(solid.face_types.begin(), solid.face_types.end()) == expected_faces(name));
    CHECK(part.normals == pipeline::NormalSource::exact);
    CHECK(part.unit_in_metres == Approx(1e-3));

    const Analysis a = pipeline::analyze_part(part);
    const Symmetry& s = a.symmetry();
    const shapes::Truth& t = solid.truth;
    const double size = a.moments.frame.scale;
    CHECK(s.pair == t.pair);
    switch (t.pair) {
      case LowerPair::revolute:
      case LowerPair::helical:
        CHECK(angle_between(s.axis_direction, t.axis_direction) < 1e-9);
        CHECK(distance_to_line(s.axis_point, t.axis_point, t.axis_direction) < 1e-9 * size);
        if (t.pair == LowerPair::helical) CHECK(s.pitch == Approx(t.pitch).epsilon(1e-9));
        break;
      case LowerPair::spherical:
        CHECK((s.center - t.center).norm() < 1e-9 * size);
        CHECK(s.radius == Approx(t.radius).epsilon(1e-9));
        break;
      case LowerPair::prismatic: CHECK(angle_between(s.direction, t.direction) < 1e-9); break;
      default: break;
    }
    // Patches: unions of faces, each with its face's surface.
    PatchOptions po;
    const Segmentation seg = pipeline::segment_part(part, po, 40);
    require_patches_match_faces(part, seg, size, 1e-9);
    if (name == "filleted_block" || name == "chamfered_block" || name == "box") CHECK(seg.patches.size() == part.cad->faces.size());
  }
}

TEST_CASE("Exact quadrature: the samples' weights sum to the faces' closed-form areas", "[cad]") {
  const fs::path dir = temp_dir("cad_area");
  shapes::cad::Solid solid;
  const pipeline::Part box = written_and_read("box", dir / "box.step", solid);
  CHECK(box.cad->samples.areas.sum() == Approx(2 * (10 * 20 + 20 * 30 + 10 * 30)).epsilon(1e-12));
  // A sphere's parameter rectangle is covered exactly; the area element cos(v) is integrated by the
  // 7-point rule over each triangle.
  const pipeline::Part sphere = written_and_read("sphere", dir / "sphere.step", solid);
  CHECK(sphere.cad->samples.areas.sum() == Approx(4 * M_PI * 49).epsilon(1e-7));
  shapes::cad::Solid other;
  const pipeline::Part cylinder = written_and_read("cylinder", dir / "cylinder.step", other);
  CHECK(cylinder.cad->samples.areas.sum() == Approx(2 * M_PI * 5 * 20 + 2 * M_PI * 25).epsilon(1e-7));
  // Every sample lies on its face's own surface: on the sphere, at the radius, with the radial normal.
  for (Eigen::Index i = 0; i < sphere.cad->samples.points.cols(); ++i) {
    const Eigen::Vector3d r = sphere.cad->samples.points.col(i) - solid.truth.center;
    CHECK(r.norm() == Approx(7).epsilon(1e-12));
    CHECK(r.normalized().dot(sphere.cad->samples.normals.col(i)) > 1 - 1e-12);  // outward
    if (i > 50) break;
  }
}

TEST_CASE("IGES solids read back as STEP ones do", "[cad]") {
  const fs::path dir = temp_dir("cad_iges");
  for (const std::string name : {"box", "cylinder", "sphere", "filleted_block"}) {
    INFO(name);
    shapes::cad::Solid solid;
    const pipeline::Part part = written_and_read(name, dir / (name + ".igs"), solid);
    REQUIRE(part.cad);
    CHECK(part.format == "igs");
    std::map<std::string, int> types;
    for (const io::CadFace& f : part.cad->faces) ++types[io::to_string(f.type)];
    CHECK(types == expected_faces(name));
    const Analysis a = pipeline::analyze_part(part);
    CHECK(a.symmetry().pair == solid.truth.pair);
    if (solid.truth.pair == LowerPair::revolute) CHECK(angle_between(a.symmetry().axis_direction, solid.truth.axis_direction) < 1e-9);
    if (solid.truth.pair == LowerPair::spherical) CHECK((a.symmetry().center - solid.truth.center).norm() < 1e-9 * solid.truth.radius);
    PatchOptions po;
    require_patches_match_faces(part, pipeline::segment_part(part, po, 40), a.moments.frame.scale, 1e-9);
  }
}

TEST_CASE("Units: a STEP file in inches is read in inches and reported so, --unit converts", "[cad]") {
  const fs::path dir = temp_dir("cad_units");
  shapes::cad::Solid solid;
  const fs::path file = dir / "box_in.step";
  shapes::cad::write("box", file.string(), "INCH");
  const pipeline::Part in = pipeline::load_part(file.string());
  CHECK(in.unit_in_metres == Approx(0.0254));
  std::string unit = in.cad->file_unit;
  for (char& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
  CHECK(unit == "INCH");
  // The box's edges, 10, 20 and 30 as built, in the file's unit: its area in square inches.
  CHECK(in.cad->samples.areas.sum() == Approx(2200).epsilon(1e-12));
  pipeline::PartOptions mm;
  mm.unit_in_metres = 1e-3;
  const pipeline::Part converted = pipeline::load_part(file.string(), mm);
  CHECK(converted.unit_in_metres == Approx(1e-3));
  CHECK(converted.cad->samples.areas.sum() == Approx(2200 * 25.4 * 25.4).epsilon(1e-12));
  const Eigen::Vector3d extent = converted.mesh.vertices.rowwise().maxCoeff() - converted.mesh.vertices.rowwise().minCoeff();
  const Eigen::Vector3d inches = in.mesh.vertices.rowwise().maxCoeff() - in.mesh.vertices.rowwise().minCoeff();
  CHECK((extent - 25.4 * inches).norm() < 1e-9 * extent.norm());
  // A format that states no unit is taken to be in the one asked for.
  io::write_stl_binary((dir / "plain.stl").string(), in.mesh);
  CHECK(!pipeline::load_part((dir / "plain.stl").string()).unit_in_metres);
  CHECK(pipeline::load_part((dir / "plain.stl").string(), mm).unit_in_metres == Approx(1e-3));
}

TEST_CASE("A STEP assembly's product structure: named instances at their placements, a repeated part shared, joints found", "[cad]") {
  const fs::path file = temp_dir("cad_assembly") / "fixture.step";
  const auto truth = shapes::cad::write_assembly(file.string());
  const std::vector<pipeline::Part> parts = pipeline::load_parts(file.string());
  REQUIRE(parts.size() == truth.size());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    INFO(truth[k].first);
    CHECK(parts[k].node == truth[k].first);
    REQUIRE(parts[k].cad);
    REQUIRE(parts[k].cad->parts.size() == 1);
    CHECK((parts[k].cad->parts[0].placement - truth[k].second).norm() < 1e-12);
  }
  CHECK(parts[1].cad->parts[0].prototype == parts[2].cad->parts[0].prototype);
  CHECK(parts[0].cad->parts[0].prototype != parts[1].cad->parts[0].prototype);
  // The pins (radius 2) stand on the plate's top (z = 3 + 5 = 8): each touches it in a disk of
  // area 4π, a planar contact.
  const auto joints = assembly::find_joints(parts);
  REQUIRE(joints.size() == 2);
  for (const auto& j : joints) {
    CHECK(j.parent == 0);
    CHECK(j.symmetry.pair == LowerPair::planar);
    CHECK(j.contact_area == Approx(4 * M_PI).epsilon(0.02));
    CHECK(j.clearance.max < 1e-9);  // modelled touching
  }
  // A tree (one base, two pins): the serial chain holds one branch and names the other.
  std::vector<std::size_t> left_out;
  const Chain chain = assembly::chain_from_joints(parts, joints, &left_out);
  CHECK(chain.joints.size() == 3);  // the first pin's planar pair: two slides and a turn
  REQUIRE(left_out.size() == 1);
  CHECK(joints[left_out[0]].child == 2);
}

TEST_CASE("Damaged STEP and IGES files: one clear error each, never a crash, and the sandboxed reader agrees with the direct one", "[cad]") {
  const fs::path dir = temp_dir("cad_damaged");
  shapes::cad::Solid solid;
  shapes::cad::write("filleted_block", (dir / "good.step").string());
  shapes::cad::write("cylinder", (dir / "good.igs").string());
  const std::string good = slurp(dir / "good.step"), iges = slurp(dir / "good.igs");
  auto put = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {put("half.step", good.substr(0, good.size() / 2)), "STEP reader (OpenCASCADE)"},
      {put("header_only.step", good.substr(0, good.find("DATA;"))), "STEP reader (OpenCASCADE)"},
      {put("garbage.step", "ISO-10303-21;\nHEADER;\n" + std::string(5000, '#') + "\n"), "STEP reader (OpenCASCADE)"},
      {put("not_step.stp", "solid cube\nendsolid cube\n"), "not a STEP file"},
      {put("empty.step", ""), "the file is empty"},
      {put("half.igs", iges.substr(0, iges.size() / 2)), "IGES reader (OpenCASCADE)"},
      {put("not_iges.iges", "hello\n"), "not an IGES file"},
  };
  for (const auto& [path, reason] : cases) {
    INFO(path);
    try {
      (void)pipeline::load_part(path);
      FAIL("no error");
    } catch (const io::LoadError& e) {
      const std::string what = e.what();
      CHECK(what.rfind(path + ": ", 0) == 0);
      CHECK(what.find(reason) != std::string::npos);
      CHECK(what.find('\n') == std::string::npos);
    }
  }
  // The child's result is the direct reader's, field for field.
  const io::CadModel direct = io::read_cad((dir / "good.step").string());
  const io::CadModel isolated = io::read_cad_isolated((dir / "good.step").string(), {}, {}, 60);
  CHECK(isolated.faces.size() == direct.faces.size());
  CHECK(isolated.points == direct.points);
  CHECK(isolated.weights == direct.weights);
  CHECK(isolated.mesh.faces == direct.mesh.faces);
  CHECK(isolated.sample_triangle == direct.sample_triangle);
  CHECK(isolated.file_unit == direct.file_unit);
}

TEST_CASE("MFCAD's real STEP parts: every B-rep face's plane is found as a planar patch of that plane", "[cad]") {
  const std::string dir = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/third_party/mfcad/";
  std::ifstream in(dir + "face_truth.json");
  const nlohmann::json labels = nlohmann::json::parse(in);
  REQUIRE(labels.size() == 10);
  for (const auto& [file, feature] : labels.items()) {
    INFO(file);
    const pipeline::Part part = pipeline::load_part(dir + file);
    REQUIRE(part.cad);
    CHECK(part.cad->faces.size() == feature.size());  // the labels count the faces in OpenCASCADE's order
    PatchOptions po;
    const Segmentation seg = pipeline::segment_part(part, po, 40);
    require_patches_match_faces(part, seg, pipeline::analyze_part(part).moments.frame.scale, 1e-9);
    // Faces merge only when they lie on one plane (a face split along a feature's edge).
    for (const Patch& p : seg.patches)
      for (int k : p.cad_faces) {
        const io::CadFace& f = part.cad->faces[std::size_t(k)];
        CHECK(f.type == io::CadSurfaceType::plane);
        CHECK(f.surface == part.cad->faces[std::size_t(p.cad_faces[0])].surface);
      }
  }
}
