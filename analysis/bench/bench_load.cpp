// Benchmark of loading: a 1M-triangle binary STL through load_part (import, weld, clean,
// crease-aware normals) versus assimp's bare import of the same file, and normals for a
// 1M-point cloud versus bare PCL NormalEstimationOMP on the same cloud; the strict format readers
// versus assimp's importers and PCL's PCDReader on the same files; all in one run.
//   build/bin/reuleaux_bench_load [work_dir]
#include <reuleaux/io/formats.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <pcl/conversions.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

using namespace reuleaux;
using Clock = std::chrono::steady_clock;

namespace {
double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
template <class F>
double best_of(int n, F&& f) {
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
  for (const auto& [name, mode] : {std::pair{"load_part, face normals", pipeline::NormalMode::face},
                                   std::pair{"load_part, crease-aware normals", pipeline::NormalMode::smooth}}) {
    pipeline::PartOptions opt;
    opt.normals = mode;
    const double t = best_of(3, [&] { pipeline::load_part(stl, opt); });
    std::printf("| %s | %.3f | %.2f |\n", name, t, t / bare);
  }
  std::filesystem::remove(stl);

  // The strict readers against assimp's importers on the same bytes, format by format (reading
  // only: positions and triangles, no welding or normals on either side).
  std::printf(
      "\nreaders: the same %zu-triangle torus in each format\n\n| format | assimp ReadFile (s) | ours (s) | ours / assimp |\n|---|---|---|---|\n",
      torus.mesh.num_faces());
  struct Format {
    const char* name;
    const char* file;
    std::function<void(const std::string&)> write;
    io::RawGeometry (*read)(std::string_view, const io::LoadLimits&);
  };
  const std::vector<Format> formats = {
      {"STL binary", "b.stl", [&](const std::string& p) { io::write_stl_binary(p, torus.mesh); }, io::read_stl},
      {"STL ascii", "a.stl", [&](const std::string& p) { io::write_stl_ascii(p, torus.mesh); }, io::read_stl},
      {"PLY binary", "b.ply", [&](const std::string& p) { io::write_ply_mesh(p, torus.mesh, true); }, io::read_ply},
      {"PLY ascii", "a.ply", [&](const std::string& p) { io::write_ply_mesh(p, torus.mesh, false); }, io::read_ply},
      {"OFF", "a.off", [&](const std::string& p) { io::write_off(p, torus.mesh); }, io::read_off},
      {"OBJ", "a.obj", [&](const std::string& p) { io::write_obj(p, torus.mesh); }, io::read_obj},
  };
  for (const Format& f : formats) {
    const std::string path = (dir / (std::string("reuleaux_bench_") + f.file)).string();
    f.write(path);
    const double theirs = best_of(3, [&] {
      Assimp::Importer imp;
      if (!imp.ReadFile(path, 0)) std::abort();
    });
    const double ours = best_of(3, [&] {
      std::ifstream in(path, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), {});
      if (f.read(bytes, {}).faces.cols() == 0) std::abort();
    });
    std::printf("| %s | %.3f | %.3f | %.2f |\n", f.name, theirs, ours, ours / theirs);
    std::filesystem::remove(path);
  }

  std::mt19937_64 rng(3);
  const SurfaceSamples cloud = shapes::sample(shapes::make("torus", {256, 16}), 1'000'000, 0.002, rng);
  pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
  pc->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    (*pc)[i] =
        pcl::PointXYZ(float(cloud.points(0, Eigen::Index(i))), float(cloud.points(1, Eigen::Index(i))), float(cloud.points(2, Eigen::Index(i))));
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
  spatial::NormalOptions fixed;
  fixed.neighbours = k;
  const double ours_fixed = best_of(2, [&] { spatial::estimate_normals(cloud.points, fixed); });
  std::printf("| estimate_normals, k = %d (+ area weights, variance) | %.3f | %.2f |\n", k, ours_fixed, ours_fixed / pcl_t);
  const double ours_auto = best_of(2, [&] { spatial::estimate_normals(cloud.points); });
  std::printf("| estimate_normals, k from density and noise (2 fits) | %.3f | %.2f |\n", ours_auto, ours_auto / pcl_t);

  std::printf("\nPCD reading, %zu points with normals\n\n| encoding | PCL PCDReader (s) | ours (s) | ours / PCL |\n|---|---|---|---|\n",
              cloud.size());
  for (const char* enc : {"ascii", "binary", "binary_compressed"}) {
    const std::string path = (dir / "reuleaux_bench.pcd").string();
    io::write_pcd(path, cloud.points, cloud.normals, enc);
    const double theirs = best_of(2, [&] {
      pcl::PCLPointCloud2 blob;
      if (pcl::PCDReader().read(path, blob) < 0) std::abort();
      pcl::PointCloud<pcl::PointNormal> c;
      pcl::fromPCLPointCloud2(blob, c);
    });
    const double ours = best_of(2, [&] {
      std::ifstream in(path, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), {});
      if (io::read_pcd(bytes).vertices.cols() == 0) std::abort();
    });
    std::printf("| %s | %.3f | %.3f | %.2f |\n", enc, theirs, ours, ours / theirs);
    std::filesystem::remove(path);
  }
}
