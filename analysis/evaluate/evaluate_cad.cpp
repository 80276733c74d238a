// STEP as engineers keep it, against the STL a CAD tool would export, and the reader's time
// against OpenCASCADE's own (issue #34):
//   1. solids built with OpenCASCADE's modelling API (shapes/cad_solids.hpp, truth by
//      construction) analysed from the STEP file (exact faces) and from STL exports of its
//      tessellation at a coarse (1 % of the diagonal) and a fine (0.05 %) chord deflection:
//      class, axis, pitch and radius errors side by side;
//   2. a STEP part of 1002 faces: Reuleaux's load and analysis against OpenCASCADE's reader alone;
//   3. MFCAD's ten real STEP parts (tests/data/third_party/mfcad): patch recall by area, every
//      face's plane found, from the B-rep and from an STL export segmented as a mesh.
// Usage: reuleaux_evaluate_cad [WORK_DIR]; writes Markdown on standard output.
#include <reuleaux/io/cad.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/shapes/cad_solids.hpp>
#include <reuleaux/spatial/point_tree.hpp>

#include "../peers/peers.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

using namespace reuleaux;
namespace fs = std::filesystem;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
double degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * 180 / M_PI; }
double line_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& d) {
  const Eigen::Vector3d r = p - q, u = d.normalized();
  return (r - r.dot(u) * u).norm();
}
std::string sci(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2g", x);
  return b;
}
double diagonal(const TriangleMesh& m) { return (m.vertices.rowwise().maxCoeff() - m.vertices.rowwise().minCoeff()).norm(); }

/// The largest patch of `type` (by area), or null.
const Patch* largest(const Segmentation& s, SurfaceType type) {
  const Patch* best = nullptr;
  for (const Patch& p : s.patches)
    if (p.surface == type && (!best || p.area > best->area)) best = &p;
  return best;
}

/// One route's row: class, axis, pitch and the named radius against the truth.
void accuracy_row(const std::string& name, const std::string& route, const pipeline::Part& part, const shapes::Truth& t) {
  const Analysis a = pipeline::analyze_part(part);
  const Symmetry& s = a.symmetry();
  PatchOptions po;
  const Segmentation seg = pipeline::segment_part(part, po, 40);
  const double size = a.moments.frame.scale;
  std::string axis = "–", offset = "–", pitch = "–", radius = "–";
  if (t.pair == LowerPair::revolute || t.pair == LowerPair::helical) {
    if (s.pair == LowerPair::revolute || s.pair == LowerPair::helical || s.pair == LowerPair::cylindrical) {
      axis = sci(degrees(s.axis_direction, t.axis_direction));
      offset = sci(100 * line_distance(s.axis_point, t.axis_point, t.axis_direction) / size);
    }
    if (t.pair == LowerPair::helical && s.pair == LowerPair::helical) pitch = sci(std::abs(s.pitch - t.pitch) / t.pitch);
  }
  if (t.pair == LowerPair::prismatic && s.pair == LowerPair::prismatic) axis = sci(degrees(s.direction, t.direction));
  if (t.pair == LowerPair::spherical && s.pair == LowerPair::spherical) {
    offset = sci(100 * (s.center - t.center).norm() / size);
    radius = "sphere " + sci(std::abs(s.radius - t.radius) / t.radius);
  }
  if (name == "cylinder")
    if (const Patch* p = largest(seg, SurfaceType::cylinder)) radius = "cylinder " + sci(std::abs(p->symmetry.radius - 5) / 5);
  if (name == "torus")
    if (const Patch* p = largest(seg, SurfaceType::torus)) radius = "tube " + sci(std::abs(p->minor_radius - 3) / 3);
  if (name == "cone")
    if (const Patch* p = largest(seg, SurfaceType::cone)) radius = "half-angle " + sci(std::abs(p->half_angle - std::atan(0.4)) / std::atan(0.4));
  std::cout << "| " << name << " | " << route << " | " << part.faces << " | " << to_string(s.pair) << (s.pair == t.pair ? "" : " ✗") << " | " << axis
            << " | " << offset << " | " << pitch << " | " << radius << " |\n";
}

pipeline::Part stl_export(const std::string& step, double deflection, const fs::path& stl) {
  io::CadOptions o;
  o.deflection = deflection;
  io::write_stl_binary(stl.string(), io::read_cad(step, o).mesh);
  return pipeline::load_part(stl.string());
}

double median3(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Area shares of a part's B-rep faces whose patch is a plane on the face's own plane (normal within
/// `angle_deg`, offset within `offset` of the size), given the patch of every face.
struct Recall {
  double area = 0, total = 0;
  int patches = 0, spurious = 0;
};

Recall plane_recall(const pipeline::CadSurface& cad, const Segmentation& seg, const std::vector<int>& face_patch,
                    const std::vector<double>& face_area, double size, double angle_deg, double offset) {
  Recall r;
  r.patches = int(seg.patches.size());
  for (const Patch& p : seg.patches)
    if (p.symmetry.pair != LowerPair::planar) ++r.spurious;
  for (std::size_t f = 0; f < cad.faces.size(); ++f) {
    r.total += face_area[f];
    const int k = face_patch[f];
    if (k < 0) continue;
    const Patch& p = seg.patches[std::size_t(k)];
    const io::CadFace& face = cad.faces[f];
    if (p.symmetry.pair == LowerPair::planar && degrees(p.symmetry.normal, face.direction) <= angle_deg &&
        std::abs((p.symmetry.point - face.location).dot(face.direction)) <= offset * size)
      r.area += face_area[f];
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "reuleaux_evaluate_cad";
  fs::create_directories(dir);

  std::cout << "## STEP against STL: exact faces against a CAD tool's export\n\n"
               "Solids built with OpenCASCADE's modelling API and placed off the axes (shapes/cad_solids.hpp; truth by "
               "construction), read from the STEP file (every face sampled on its own surface) and from STL exports of "
               "OpenCASCADE's tessellation at a coarse (1 % of the diagonal) and a fine (0.05 %) chord deflection, "
               "both analysed with default options. Errors: axis in degrees, axis or centre offset in % of the RMS "
               "radius, pitch and radii relative.\n\n"
               "| part | route | triangles | class | axis error (°) | offset (% of size) | pitch error | radius error |\n"
               "|---|---|---|---|---|---|---|---|\n";
  for (const std::string name : {"cylinder", "cone", "sphere", "torus", "revolved_spline", "extruded_spline", "thread"}) {
    const std::string step = (dir / (name + std::string(".step"))).string();
    const shapes::cad::Solid solid = shapes::cad::write(name, step);
    const pipeline::Part exact = pipeline::load_part(step);
    const double diag = diagonal(exact.mesh);
    accuracy_row(name, "STEP", exact, solid.truth);
    accuracy_row(name, "STL 1 %", stl_export(step, 0.01 * diag, dir / (name + std::string("_coarse.stl"))), solid.truth);
    accuracy_row(name, "STL 0.05 %", stl_export(step, 0.0005 * diag, dir / (name + std::string("_fine.stl"))), solid.truth);
  }

  // 2. Time: 1002 faces.
  const std::string many = (dir / "toothed_prism.step").string();
  const int faces = shapes::cad::write_toothed_prism(many, 250);
  std::vector<double> occt_read, occt_mesh, ours_load, ours_analysis;
  for (int run = 0; run < 3; ++run) {
    const double diag = std::sqrt(100.0 * 100 * 2 + 10 * 10);  // the prism's bounding box: 100 × 100 × 10
    occt_read.push_back(peers::occt_read_step_ms(many));
    occt_mesh.push_back(peers::occt_read_step_ms(many, 1e-3 * diag));
    const auto t0 = std::chrono::steady_clock::now();
    const pipeline::Part part = pipeline::load_part(many);
    ours_load.push_back(ms_since(t0));
    const auto t1 = std::chrono::steady_clock::now();
    (void)pipeline::analyze_part(part);
    ours_analysis.push_back(ms_since(t1));
  }
  const double whole = median3(ours_load) + median3(ours_analysis);
  std::printf(
      "\n## Reading a STEP part of %d faces (median of 3, one process, ratios matter)\n\n"
      "| OpenCASCADE ReadFile + TransferRoots (ms) | + BRepMesh at 0.1 %% (ms) | Reuleaux load: child process, read, mesh, exact samples (ms) | "
      "analysis (ms) | Reuleaux whole / OpenCASCADE read + mesh |\n|---|---|---|---|---|\n| %.0f | %.0f | %.0f | %.0f | %.2f |\n",
      faces, median3(occt_read), median3(occt_mesh), median3(ours_load), median3(ours_analysis), whole / median3(occt_mesh));

  // 3. MFCAD.
  const std::string mfcad = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/third_party/mfcad/";
  std::ifstream in(mfcad + "face_truth.json");
  const nlohmann::json labels = nlohmann::json::parse(in);
  std::cout << "\n## MFCAD: every face's plane, from the B-rep and from its STL export\n\n"
               "Ten real STEP parts (Cao et al. 2020; every face planar). A face counts as found when the patch that holds "
               "it (STL route: the patch holding most of its triangles) is a plane with the face's normal (within 1e-6°) "
               "and offset (within 1e-6 of the size); recall is by area. Spurious: patches that are not planes.\n\n"
               "| part | B-rep faces | STEP patches | STEP recall | STEP spurious | STL patches | STL recall | STL spurious |\n"
               "|---|---|---|---|---|---|---|---|\n";
  double step_area = 0, stl_area = 0, total = 0;
  int step_spurious = 0, stl_spurious = 0;
  for (const auto& [file, feature] : labels.items()) {
    (void)feature;
    const pipeline::Part part = pipeline::load_part(mfcad + file);
    const pipeline::CadSurface& cad = *part.cad;
    const double size = pipeline::analyze_part(part).moments.frame.scale;
    PatchOptions po;
    std::vector<double> face_area(cad.faces.size(), 0.0);
    for (std::size_t f = 0; f < cad.faces.size(); ++f) face_area[f] = cad.faces[f].area;
    // From the B-rep: each face's patch.
    const Segmentation seg = pipeline::segment_part(part, po, 40);
    std::vector<int> face_patch(cad.faces.size(), -1);
    for (const Patch& p : seg.patches)
      for (int f : p.cad_faces) face_patch[std::size_t(f)] = p.id;
    const Recall a = plane_recall(cad, seg, face_patch, face_area, size, 1e-6, 1e-6);
    // From the STL export: the triangles found back by centroid, each face's majority patch.
    const fs::path stl = dir / (file + ".stl");
    io::write_stl_binary(stl.string(), part.mesh);
    const pipeline::Part mesh = pipeline::load_part(stl.string());
    const Segmentation mseg = pipeline::segment_part(mesh, po, 40);
    Eigen::Matrix3Xd centroids(3, part.mesh.faces.cols());
    for (Eigen::Index t = 0; t < part.mesh.faces.cols(); ++t)
      centroids.col(t) = (part.mesh.vertices.col(part.mesh.faces(0, t)) + part.mesh.vertices.col(part.mesh.faces(1, t)) +
                          part.mesh.vertices.col(part.mesh.faces(2, t))) /
                         3;
    const spatial::PointTree tree(centroids);
    std::vector<std::map<int, double>> votes(cad.faces.size());
    std::vector<Eigen::Index> idx;
    std::vector<double> d2;
    for (Eigen::Index t = 0; t < mesh.mesh.faces.cols(); ++t) {
      const Eigen::Vector3d a0 = mesh.mesh.vertices.col(mesh.mesh.faces(0, t)), b0 = mesh.mesh.vertices.col(mesh.mesh.faces(1, t)),
                            c0 = mesh.mesh.vertices.col(mesh.mesh.faces(2, t));
      if (tree.neighbours((a0 + b0 + c0) / 3, 1, idx, d2) < 1 || mseg.labels[std::size_t(t)] < 0) continue;
      votes[std::size_t(cad.triangle_face[std::size_t(idx[0])])][mseg.labels[std::size_t(t)]] += 0.5 * (b0 - a0).cross(c0 - a0).norm();
    }
    std::vector<int> mesh_face_patch(cad.faces.size(), -1);
    for (std::size_t f = 0; f < cad.faces.size(); ++f)
      if (!votes[f].empty())
        mesh_face_patch[f] =
            std::max_element(votes[f].begin(), votes[f].end(), [](const auto& x, const auto& y) { return x.second < y.second; })->first;
    const Recall b = plane_recall(cad, mseg, mesh_face_patch, face_area, size, 1e-6, 1e-6);
    std::printf("| %s | %zu | %d | %.1f %% | %d | %d | %.1f %% | %d |\n", file.c_str(), cad.faces.size(), a.patches, 100 * a.area / a.total,
                a.spurious, b.patches, 100 * b.area / b.total, b.spurious);
    step_area += a.area, stl_area += b.area, total += a.total, step_spurious += a.spurious, stl_spurious += b.spurious;
  }
  std::printf("| all | | | %.1f %% | %d | | %.1f %% | %d |\n", 100 * step_area / total, step_spurious, 100 * stl_area / total, stl_spurious);
  return 0;
}
