// The symmetry group on third-party models beside two references:
//   - BOP's own labels (models_info.json of LM-O: the BOP authors' discrete symmetries, fitted
//     with HALCON and pruned by hand), each measured by Reuleaux's deviation;
//   - a brute-force baseline: every rotation about the area centroid by 2π/N (N = 2 … 8) about
//     2 000 axes spread over the hemisphere, scored by the 99th percentile of the nearest-vertex
//     distance of the moved vertices (k-d tree), the passing ones counted and timed.
// Usage: reuleaux_evaluate_groups [models_info.json-folder] [other parts…]; writes a Markdown table
// on standard output.
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/spatial/mesh_distance.hpp>
#include <reuleaux/spatial/point_tree.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

using namespace reuleaux;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = std::size_t(q * double(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

/// The brute-force baseline on a mesh's vertices: rotations passing p99 ≤ bound, by order, and the time.
struct Baseline {
  std::map<int, int> passing;  // order → rotations that pass
  double best_p99 = 1;         // over all N ≥ 2 rotations
  double ms = 0;
};

Baseline brute_force(const Eigen::Matrix3Xd& vertices, const Eigen::Vector3d& centre, double diameter, double bound) {
  const auto t0 = std::chrono::steady_clock::now();
  Baseline b;
  const spatial::PointTree tree(vertices);
  const Eigen::Index n = std::min<Eigen::Index>(vertices.cols(), 1000);
  Eigen::Matrix3Xd probe(3, n);
  for (Eigen::Index k = 0; k < n; ++k) probe.col(k) = vertices.col(k * vertices.cols() / n) - centre;
  const int axes = 2000;
  std::vector<double> d(static_cast<std::size_t>(n));
  for (int k = 0; k < axes; ++k) {
    const double z = 1 - (k + 0.5) / axes, r = std::sqrt(1 - z * z), phi = k * M_PI * (3 - std::sqrt(5.0));
    const Eigen::Vector3d a(r * std::cos(phi), r * std::sin(phi), z);
    for (int order = 2; order <= 8; ++order) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(2 * M_PI / order, a).toRotationMatrix();
      for (Eigen::Index i = 0; i < n; ++i) {
        double sq = 0;
        tree.nearest(Eigen::Vector3d(R * probe.col(i) + centre), &sq);
        d[std::size_t(i)] = std::sqrt(sq);
      }
      const double p99 = quantile(d, 0.99) / diameter;
      b.best_p99 = std::min(b.best_p99, p99);
      if (p99 <= bound) ++b.passing[order];
    }
  }
  b.ms = ms_since(t0);
  return b;
}

/// The angle (deg) between two rotations and the distance (model units) between their translations.
std::pair<double, double> difference(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  const Eigen::Matrix3d R = a.topLeftCorner<3, 3>().transpose() * b.topLeftCorner<3, 3>();
  const double angle = std::acos(std::clamp((R.trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
  return {angle, (a.topRightCorner<3, 1>() - b.topRightCorner<3, 1>()).norm()};
}

std::string percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100 * f);
  return buf;
}

void evaluate(const std::string& path, const nlohmann::json* bop, bool baseline) {
  pipeline::PipelineOptions o;
  o.group = true;
  const pipeline::Result r = pipeline::run_pipeline(path, o);
  const std::string name = std::filesystem::path(path).filename().string();
  if (!r.ok()) {
    std::cout << "| " << name << " | error: " << r.error << " |||||||\n";
    return;
  }
  const SymmetryGroup& g = *r.group;
  double worst = g.continuous.pair != LowerPair::none ? g.continuous.deviation.p99 : 0;
  for (const auto& e : g.elements) worst = std::max(worst, e.deviation.p99);
  std::string bop_cell = "—", match = "—";
  if (bop) {
    const double diameter_bop = (*bop)["diameter"].get<double>();
    bop_cell = "diameter " + std::to_string(diameter_bop).substr(0, 7) + " (ours " + std::to_string(g.diameter).substr(0, 7) + ")";
    if (bop->contains("symmetries_discrete")) {
      const SurfaceDistance distance = spatial::mesh_distance(r.part->mesh);
      for (const auto& m : (*bop)["symmetries_discrete"]) {
        Eigen::Matrix4d T;
        for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = m[std::size_t(i)].get<double>();
        const Deviation d = measure_deviation(T, r.part->mesh.vertices, distance, g.diameter);
        bop_cell += "; label p99 " + percent(d.p99) + ", max " + percent(d.max);
        double best_angle = 180, best_shift = 0;
        for (const auto& e : g.elements)
          if (const auto [angle, shift] = difference(e.transform, T); angle < best_angle) best_angle = angle, best_shift = shift;
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.2f° / %.2f mm", best_angle, best_shift);
        match = g.elements.empty() ? "not found" : buf;
      }
    } else {
      bop_cell += "; no discrete label";
    }
  }
  std::string base = "—";
  if (baseline && r.part->kind == pipeline::PartKind::mesh) {
    const Baseline b = brute_force(r.part->mesh.vertices, g.center, g.diameter, g.bound);
    base.clear();
    for (const auto& [order, count] : b.passing) base += "C" + std::to_string(order) + "×" + std::to_string(count) + " ";
    if (base.empty()) base = "none ";
    char buf[64];
    std::snprintf(buf, sizeof buf, "(best p99 %.2f %%, %.0f ms)", 100 * b.best_p99, b.ms);
    base += buf;
  }
  char timing[64];
  std::snprintf(timing, sizeof timing, "%.0f", r.timing.group);
  std::cout << "| " << name << " | " << r.part->faces << " | " << g.name
            << (g.continuous.pair != LowerPair::none && !g.continuous.exact ? " (details)" : "") << " | " << g.elements.size() << " + "
            << g.improper.size() << " | " << percent(worst) << " | " << timing << " | " << bop_cell << " | " << match << " | " << base << " |\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) args.push_back(std::string(REULEAUX_SOURCE_DIR) + "/tests/data/third_party/bop-lmo");
  std::cout << "| model | faces | group | elements + improper | worst p99 | group ms | BOP (diameter; labels by our deviation) | nearest found "
               "element to BOP's label | brute force (passing rotations by order) |\n"
               "|---|---|---|---|---|---|---|---|---|\n";
  // A part of 10⁵ faces with a known group (D24): the time goal.
  const std::string big = (std::filesystem::temp_directory_path() / "reuleaux_gear_100k.stl").string();
  io::write_stl_binary(big, shapes::extruded(shapes::gear_profile(24, 1, 0.85), 0.3, 520));  // 96 corners × 2 × 520 bands
  args.push_back(big);
  for (const std::string& a : args) {
    if (std::filesystem::is_directory(a) && std::filesystem::exists(a + "/models_info.json")) {
      std::ifstream in(a + "/models_info.json");
      const nlohmann::json info = nlohmann::json::parse(in);
      for (const auto& [id, entry] : info.items()) {
        char file[32];
        std::snprintf(file, sizeof file, "/obj_%06d.ply", std::stoi(id));
        evaluate(a + file, &entry, true);
      }
    } else {
      evaluate(a, nullptr, true);
    }
  }
}
