// Regenerates the bundled sample parts in meshes/ with their ground truth meshes/labels.json:
//   build/bin/reuleaux_make_samples meshes
// Every analytic shape of reuleaux::shapes, placed by a seeded random rigid motion at the scale of
// a small machined part (tens of mm), as meshes in several formats and as point clouds, some
// noisy and without normals; and CAD solids as STEP and IGES (meshes/cad/).
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/cad_solids.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include <reuleaux/report/format.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

using namespace reuleaux;
using nlohmann::json;

namespace {

json label(const shapes::Shape& s, const std::string& kind) {
  const shapes::Truth& t = s.truth;
  json j = {{"class", to_string(t.pair)}, {"kind", kind}, {"size", t.size}, {"shape", s.name}};
  report::put_pair_parameters(j, t.pair, t);
  return j;
}

}  // namespace

/// `--scans DIR COUNT POINTS`: COUNT noisy scans (1 % of the diagonal, no normals, binary PLY) of
/// the analytic shapes in turn, for batch throughput (analysis/bench/bench_batch.sh); not bundled.
int write_scans(const std::filesystem::path& dir, int count, int points) {
  std::filesystem::create_directories(dir);
  std::mt19937_64 rng(20261215);
  const std::vector<std::string> names = shapes::names();
  for (int k = 0; k < count; ++k) {
    const std::string& name = names[std::size_t(k) % names.size()];
    const shapes::Shape s = shapes::place(shapes::make(name, {96, 24}), SE3<double>(), 10.0);
    char file[64];
    std::snprintf(file, sizeof file, "%05d_%s.ply", k, name.c_str());
    io::write_ply_cloud((dir / file).string(), shapes::sample(s, std::size_t(points), 0.01 * s.truth.size, rng), false, true);
  }
  std::cout << "wrote " << count << " scans of " << points << " points to " << dir.string() << "\n";
  return 0;
}

int main(int argc, char** argv) {
  if (argc == 5 && argv[1] == std::string("--scans")) return write_scans(argv[2], std::atoi(argv[3]), std::atoi(argv[4]));
  if (argc != 2 || argv[1][0] == '-') {
    std::cerr << "usage: reuleaux_make_samples OUTPUT_DIR\n"
                 "       reuleaux_make_samples --scans DIR COUNT POINTS\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir / "generated");
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> U(-1, 1);
  // Entries that this program did not make (third_party/...) are kept as they are.
  json kept = json::object();
  if (std::ifstream in((dir / "labels.json").string()); in) {
    const json old = json::parse(in, nullptr, false);
    if (old.is_object())
      for (auto it = old.begin(); it != old.end(); ++it)
        if (it.key().rfind("generated/", 0) != 0 && it.key().rfind("cad/", 0) != 0 && it.key() != "_about") kept[it.key()] = it.value();
  }
  json labels = {{"_about",
                  "Ground truth of the bundled parts, made by analysis/evaluate/make_samples.cpp (regenerate with "
                  "`build/bin/reuleaux_make_samples meshes`). Names as in the reuleaux/analysis-1 output; "
                  "lengths in the files' units (mm); size = bounding-box diagonal. third_party/ holds real "
                  "parts from other projects with their licences."}};
  const char* formats[] = {"stl", "obj", "ply", "off"};
  int i = 0;
  for (const std::string& name : shapes::names()) {
    const Eigen::Vector3d axis(U(rng), U(rng), U(rng));
    const SE3<double> g(exp(Eigen::Vector3d(axis.normalized() * M_PI * std::abs(U(rng)))), Eigen::Vector3d(U(rng), U(rng), U(rng)) * 50);
    const shapes::Shape s = shapes::place(shapes::make(name, {48, 6}), g, 10.0);
    const std::string fmt = formats[i++ % 4];
    const std::string mesh_file = "generated/" + name + "." + fmt;
    const std::string path = (dir / mesh_file).string();
    if (fmt == std::string("stl"))
      io::write_stl_binary(path, s.mesh);
    else if (fmt == std::string("obj"))
      io::write_obj(path, s.mesh);
    else if (fmt == std::string("ply"))
      io::write_ply_mesh(path, s.mesh, true);
    else
      io::write_off(path, s.mesh);
    labels[mesh_file] = label(s, "mesh");
  }
  // Point clouds: clean with normals, and noisy (0.5 % of the diagonal) without; formats alternate.
  int j = 0;
  for (const std::string name : {"sphere", "tube", "torus", "helicoid", "extrusion", "plane", "box", "cone"}) {
    const Eigen::Vector3d axis(U(rng), U(rng), U(rng));
    const SE3<double> g(exp(Eigen::Vector3d(axis.normalized() * 2.0)), Eigen::Vector3d(U(rng), U(rng), U(rng)) * 50);
    const shapes::Shape s = shapes::place(shapes::make(name, {96, 24}), g, 10.0);
    const bool even = j++ % 2 == 0;
    const SurfaceSamples clean = shapes::sample(s, 4000, 0, rng);
    const std::string a = "generated/" + name + (even ? "_points.xyz" : "_points.ply");
    if (even)
      io::write_xyz((dir / a).string(), clean, true);
    else
      io::write_ply_cloud((dir / a).string(), clean, true, true);
    labels[a] = label(s, "points");
    const SurfaceSamples noisy = shapes::sample(s, 5000, 0.005 * s.truth.size, rng);
    const std::string b = "generated/" + name + (even ? "_noisy.pcd" : "_noisy.ply");
    if (even)
      io::write_pcd_ascii((dir / b).string(), noisy, false);
    else
      io::write_ply_cloud((dir / b).string(), noisy, false, false);
    labels[b] = label(s, "points");
  }
  // CAD parts as engineers keep them: STEP and IGES written by OpenCASCADE's modelling API, placed
  // off the axes (shapes/cad_solids.hpp), in millimetres.
  std::filesystem::create_directories(dir / "cad");
  const std::pair<const char*, const char*> cad_parts[] = {
      {"thread", "step"}, {"filleted_block", "step"}, {"revolved_spline", "stp"}, {"cylinder", "igs"}, {"extruded_spline", "step"}};
  for (const auto& [name, ext] : cad_parts) {
    const std::string file = std::string("cad/") + name + "." + ext;
    const shapes::cad::Solid s = shapes::cad::write(name, (dir / file).string());
    json j = {{"class", to_string(s.truth.pair)}, {"kind", "cad"}, {"shape", name}};
    report::put_pair_parameters(j, s.truth.pair, s.truth);
    labels[file] = j;
  }
  for (auto it = kept.begin(); it != kept.end(); ++it) labels[it.key()] = it.value();
  std::ofstream((dir / "labels.json").string()) << labels.dump(1) << "\n";
  std::cout << "wrote " << labels.size() - 1 - kept.size() << " generated parts to " << dir.string() << "\n";
  return 0;
}
