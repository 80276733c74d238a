// Grasp benchmark over the grippable (no-symmetry) parts: generated shapes under random motions
// and the bundled third-party meshes without symmetry. Reports the share with a certified
// 7-finger grasp, refined ε over the best of 1000 random 7-sets, and time per part.
//   build/bin/reuleaux_bench_grasp [meshes_dir]
#include <reuleaux/grasp.hpp>
#include <reuleaux/io/part.hpp>
#include <reuleaux/shapes.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

using namespace reuleaux;

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "meshes";
  struct Row { std::string name; bool found; double eps, ratio, ms; };
  std::vector<Row> rows;
  auto run = [&](const std::string& name, const TriangleMesh& mesh) {
    const auto t0 = std::chrono::steady_clock::now();
    const MomentMatrix M = moment_matrix(mesh);
    const Classification c = classify(M);
    if (c.symmetry.dof() != 0 || c.symmetry.pair == LowerPair::insufficient) return;  // not grippable
    const Grasp g = synthesise_grasp(mesh, c.symmetry, M.frame);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back({name, g.found, g.quality.epsilon, g.best_random_epsilon > 0 ? g.quality.epsilon / g.best_random_epsilon : 0, ms});
  };
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0, 1);
  for (const std::string name : {"box", "ellipsoid", "capped_extrusion"})
    for (int r = 0; r < 5; ++r) {
      const Eigen::Vector3d w = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized() * 2;
      run(name, shapes::place(shapes::make(name, {48, 12}), exp(Twist<double>(w, Eigen::Vector3d(N(rng), N(rng), N(rng)))), 10).mesh);
    }
  for (const char* f : {"third_party/npm-stl-models/objects/gearwheel.bin.stl", "third_party/trimesh/models/featuretype.STL",
                        "third_party/cgal/data/meshes/ellipsoid.off", "third_party/cgal/data/meshes/pinion.off",
                        "third_party/geomview/dodec.off"}) {
    try {
      const io::Part p = io::load_part(dir + "/" + f);
      if (p.closed) run(f, p.mesh);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
    }
  }
  int found = 0;
  std::vector<double> ratios, times;
  std::printf("| part | certified | ε | ε / best of 1000 random sets | time (ms) |\n|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %s | %.4f | %.2f | %.0f |\n", r.name.c_str(), r.found ? "yes" : "no", r.eps, r.ratio, r.ms);
    found += r.found;
    ratios.push_back(r.ratio);
    times.push_back(r.ms);
  }
  std::sort(ratios.begin(), ratios.end());
  std::printf("\n%d of %zu grippable parts certified (%.1f %%); ε ratio median %.2f, min %.2f; time max %.0f ms\n", found, rows.size(),
              100.0 * found / double(rows.size()), ratios[ratios.size() / 2], ratios.front(), *std::max_element(times.begin(), times.end()));
}
