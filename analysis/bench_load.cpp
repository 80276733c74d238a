// Benchmark of loading: a 1M-triangle binary STL through load_part (import, weld, clean,
// crease-aware normals) versus assimp's bare import of the same file, and normals for a
// 1M-point cloud versus bare PCL NormalEstimationOMP on the same cloud, in one run.
//   build/bin/reuleaux_bench_load [work_dir]
#include <reuleaux/io/part.hpp>
#include <reuleaux/io/point_cloud.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes.hpp>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

using namespace reuleaux;
using Clock = std::chrono::steady_clock;

namespace {
double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
template <class F> double best_of(int n, F&& f) {
  double best = 1e30;
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, seconds(t0));
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : std::filesystem::temp_directory_path();
  const std::string stl = (dir / "reuleaux_bench_1M.stl").string();
  const shapes::Shape torus = shapes::make("torus", {708, 4});
  io::write_stl_binary(stl, torus.mesh);
  std::printf("mesh: %zu triangles, binary STL\n\n| step | seconds (best of 3) | ratio |\n|---|---|---|\n", torus.mesh.num_faces());
  const double bare = best_of(3, [&] {
    Assimp::Importer imp;
    const aiScene* s = imp.ReadFile(stl, 0);
    if (!s) std::abort();
  });
  std::printf("| assimp ReadFile, no post-processing | %.3f | 1.00 |\n", bare);
  // What a user of assimp alone would run to get welded vertices with smooth normals (which,
  // on STL, do not weld: JoinIdenticalVertices compares the per-face normals too).
  const double weld = best_of(3, [&] {
    Assimp::Importer imp;
    imp.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 40.f);
    const aiScene* s = imp.ReadFile(stl, aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals | aiProcess_Triangulate);
    if (!s) std::abort();
  });
  std::printf("| assimp ReadFile + JoinIdenticalVertices + GenSmoothNormals(40°) | %.3f | %.2f |\n", weld, weld / bare);
  for (const auto& [name, mode] : {std::pair{"load_part, face normals", io::NormalMode::face},
                                   std::pair{"load_part, crease-aware normals", io::NormalMode::smooth}}) {
    io::PartOptions opt;
    opt.normals = mode;
    const double t = best_of(3, [&] { io::load_part(stl, opt); });
    std::printf("| %s | %.3f | %.2f |\n", name, t, t / bare);
  }
  std::filesystem::remove(stl);

  std::mt19937_64 rng(3);
  const SurfaceSamples cloud = shapes::sample(shapes::make("torus", {256, 16}), 1'000'000, 0.002, rng);
  pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
  pc->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    (*pc)[i] = pcl::PointXYZ(float(cloud.points(0, Eigen::Index(i))), float(cloud.points(1, Eigen::Index(i))), float(cloud.points(2, Eigen::Index(i))));
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::printf("\ncloud: %zu points, %u threads\n\n| step | seconds (best of 2) | ratio |\n|---|---|---|\n", cloud.size(), threads);
  const int k = 24;
  const double pcl_t = best_of(2, [&] {
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(threads);
    ne.setInputCloud(pc);
    ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    ne.setKSearch(k);
    pcl::PointCloud<pcl::Normal> out;
    ne.compute(out);
  });
  std::printf("| PCL NormalEstimationOMP, k = %d | %.3f | 1.00 |\n", k, pcl_t);
  io::NormalOptions fixed;
  fixed.neighbours = k;
  const double ours_fixed = best_of(2, [&] { io::estimate_normals(cloud.points, fixed); });
  std::printf("| estimate_normals, k = %d (+ area weights, variance) | %.3f | %.2f |\n", k, ours_fixed, ours_fixed / pcl_t);
  const double ours_auto = best_of(2, [&] { io::estimate_normals(cloud.points); });
  std::printf("| estimate_normals, k from density and noise (2 fits) | %.3f | %.2f |\n", ours_auto, ours_auto / pcl_t);
}
