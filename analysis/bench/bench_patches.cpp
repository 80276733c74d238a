// Issue #35's speed goal by stage: for each file given (meshes, or clouds whose normals are
// estimated at load), the whole-part analysis beside the segmentation's two stages, the surface
// graph and the segmenter, best of N runs each, one core. The ratio the issue asks for is
// (graph + segmenter) / analysis; for clouds the normals' estimation (at load) is given too, since
// both need it.
//
//   reuleaux_bench_patches [--runs N] [--threads K] FILE...
//
// Under `perf record` this is also the profile of one kind of input alone (the evaluation mixes
// meshes and clouds).
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/segmentation/segment.hpp>
#include <reuleaux/spatial/threads.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace reuleaux;

namespace {

template <class F>
double best_ms(int runs, F&& f) {
  double best = 1e300;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5, threads = 1;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--threads" && i + 1 < argc)
      threads = std::max(1, std::atoi(argv[++i]));
    else if (a == "--help" || a == "-h") {
      std::printf("usage: reuleaux_bench_patches [--runs N] [--threads K] FILE...\n");
      return 0;
    } else
      files.push_back(a);
  }
  spatial::set_threads(threads);
  std::printf("%-34s %9s %9s %9s %9s %9s %7s\n", "file", "load ms", "analysis", "graph", "segment", "patches", "ratio");
  double sum_analysis = 0, sum_patches = 0, sum_load = 0;
  for (const std::string& f : files) {
    try {
      pipeline::Part part;
      const double load = best_ms(runs, [&] { part = pipeline::load_part(f); });
      const double analysis = best_ms(runs, [&] { pipeline::analyze_part(part); });
      const PatchOptions po;
      SurfaceGraph g;
      const double graph = best_ms(runs, [&] { g = pipeline::surface_graph(part, 40, po.cloud_neighbour_angle_deg); });
      std::size_t patches = 0;
      const double seg = best_ms(runs, [&] { patches = segment(g, po).patches.size(); });
      sum_analysis += analysis, sum_patches += graph + seg, sum_load += load;
      std::printf("%-34s %9.2f %9.2f %9.2f %9.2f %9zu %7.2f\n", std::filesystem::path(f).filename().string().c_str(), load, analysis, graph, seg,
                  patches, (graph + seg) / analysis);
    } catch (const std::exception& e) {
      std::printf("%-34s error: %s\n", f.c_str(), e.what());
    }
  }
  std::printf("total: analysis %.1f ms, patches %.1f ms (%.2f×), load %.1f ms; patches / (analysis + load) %.2f×\n", sum_analysis, sum_patches,
              sum_patches / sum_analysis, sum_load, sum_patches / (sum_analysis + sum_load));
}
