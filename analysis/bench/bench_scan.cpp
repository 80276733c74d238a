// Issue #19's first goal: a 200 000-point noisy scan without normals through the whole of
// `reuleaux analyze` (load + normals + decision + check) against PCL's NormalEstimation alone
// (k = 24) on the same cloud, one core each, in one run.
//
// Ours is the program itself, `reuleaux analyze --threads 1 --json FILE` in a process of its own
// (wall time, process start included), as a user runs it; PCL's is a plain PCL program's call in
// this process. Beside it, the library call pipeline::run_pipeline in this process: the program also
// asks for huge pages at start-up (src/cli/huge_pages.hpp), which a library call does not get.
//
//   reuleaux_bench_scan [POINTS]
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/spatial/threads.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <nlohmann/json.hpp>

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

using namespace reuleaux;

namespace {

template <class F>
double best_of(int n, F&& f) {
  double best = 1e300;
  for (int i = 0; i < n; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

/// The first line `command` prints (the program's JSON result).
std::string first_line(const std::string& command) {
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + command);
  std::string line;
  char buf[65536];
  if (std::fgets(buf, sizeof buf, p)) line = buf;
  while (std::fgets(buf, sizeof buf, p)) {
  }
  ::pclose(p);
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::stoul(argv[1]) : 200000;
  omp_set_num_threads(1);
  const std::string program = std::string(REULEAUX_BINARY_DIR) + "/bin/reuleaux analyze --threads 1 --json ";
  std::mt19937_64 rng(19);
  std::printf(
      "| part | points | PCL NormalEstimation k = 24 (s) | reuleaux analyze, whole (s) | of which normals (s) | ratio (goal ≤ 0.5) | class | "
      "with --neighbours 24 (s) | ratio | library call, this process (s) |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"torus", "extrusion", "capped_cylinder"}) {
    const shapes::Shape s = shapes::make(name);
    const SurfaceSamples cloud = shapes::sample(s, n, 0.002 * s.truth.size, rng);
    const std::string path = (std::filesystem::temp_directory_path() / (std::string("reuleaux_bench_scan_") + name + ".xyz")).string();
    io::write_xyz(path, cloud, false);
    pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
    for (Eigen::Index i = 0; i < cloud.points.cols(); ++i)
      pc->push_back(pcl::PointXYZ(float(cloud.points(0, i)), float(cloud.points(1, i)), float(cloud.points(2, i))));
    const double theirs = best_of(2, [&] {
      pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
      ne.setInputCloud(pc);
      ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
      ne.setKSearch(24);
      pcl::PointCloud<pcl::Normal> out;
      ne.compute(out);
    });
    // Best of two, and the normals' share read from that fastest run's own report.
    std::string json;
    double ours = 1e300;
    for (int run = 0; run < 2; ++run) {
      const auto t0 = std::chrono::steady_clock::now();
      std::string line = first_line(program + path);
      if (const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); t < ours) ours = t, json = std::move(line);
    }
    const nlohmann::json r = nlohmann::json::parse(json);
    const double normals = r["timing_ms"]["normals"].get<double>() / 1000;
    const std::string found = r["error"].is_string() ? r["error"].get<std::string>() : r["symmetry"]["class"].get<std::string>();
    // The first pass alone: 24 neighbours, no noise-sized second fit.
    const double fixed = best_of(2, [&] { first_line(program + "--neighbours 24 " + path); });
    pipeline::PipelineOptions opt;
    spatial::set_threads(1);
    const double library = best_of(2, [&] { pipeline::run_pipeline(path, opt); });
    std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.2f | %s | %.3f | %.2f | %.3f |\n", name, cloud.size(), theirs, ours, normals, ours / theirs,
                found.c_str(), fixed, fixed / theirs, library);
    std::filesystem::remove(path);
  }
  return 0;
}
