// Benchmark of the symmetry engine: samples accumulated into the moment matrix per second,
// triangles integrated per second, and the whole decision (eigen + classify + refine) in µs.
// Beside it, the same C built the obvious way (Eigen outer products) in the same run, and
// PCL's CovarianceSampling condition number (the closest peer: same matrix, no decision).
//   build/bin/reuleaux_bench_engine
#include <reuleaux/symmetry/moment_matrix.hpp>
#include <reuleaux/shapes/shapes.hpp>
#include <reuleaux/symmetry/classify.hpp>

#include <pcl/filters/covariance_sampling.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstdio>

using namespace reuleaux;
using Clock = std::chrono::steady_clock;

namespace {
double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
volatile double sink = 0;
}  // namespace

int main() {
  std::mt19937_64 rng(7);
  const shapes::Shape torus = shapes::make("torus", {256, 32});
  const SurfaceSamples samples = shapes::sample(torus, 4'000'000, 0, rng);

  std::printf("| what | rate | note |\n|---|---|---|\n");
  {
    // From memory (4 M samples, 224 MB: every pass streams from DRAM) and from cache (20 000
    // samples, 1.1 MB, summed again and again), beside the ceiling: the same bytes only read,
    // in 8 lanes (what one core's loads and the memory bus allow, with no arithmetic).
    const auto rate = [](const SurfaceSamples& s, int reps) {
      const auto t0 = Clock::now();
      for (int r = 0; r < reps; ++r) sink = sink + moment_matrix(s).C(0, 0);
      return reps * double(s.size()) / seconds(t0);
    };
    const auto read_rate = [](const SurfaceSamples& s, int reps) {
      const auto t0 = Clock::now();
      for (int r = 0; r < reps; ++r) {
        double lanes[8] = {};
        const auto add = [&](const double* x, Eigen::Index count) {
          for (Eigen::Index i = 0; i + 8 <= count; i += 8)
            for (int j = 0; j < 8; ++j) lanes[j] += x[i + j];
        };
        add(s.points.data(), 3 * s.points.cols()), add(s.normals.data(), 3 * s.normals.cols()), add(s.areas.data(), s.areas.size());
        for (double l : lanes) sink = sink + l;
      }
      return reps * double(s.size()) / seconds(t0);
    };
    SurfaceSamples small = samples;
    small.points.conservativeResize(3, 20000), small.normals.conservativeResize(3, 20000), small.areas.conservativeResize(20000);
    std::printf(
        "| samples into C (reuleaux, blocks of 256, AVX2 or AVX-512 clone when the CPU has it), from memory | %.1f M/s | one core, 4 M samples |\n",
        rate(samples, 5) / 1e6);
    std::printf("| the same samples only read (bandwidth ceiling), from memory | %.1f M/s | 56 bytes a sample |\n", read_rate(samples, 5) / 1e6);
    std::printf("| samples into C (reuleaux), from cache | %.1f M/s | 20 000 samples, 1000 passes |\n", rate(small, 1000) / 1e6);
    std::printf("| the same samples only read, from cache | %.1f M/s | |\n", read_rate(small, 1000) / 1e6);
  }
  {
    // The obvious way: per sample a 6-vector and a 6×6 outer product in Eigen.
    const auto t0 = Clock::now();
    Matrix6<double> C = Matrix6<double>::Zero();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      Vector6<double> w;
      w << samples.points.col(Eigen::Index(i)).cross(samples.normals.col(Eigen::Index(i))), samples.normals.col(Eigen::Index(i));
      C.noalias() += samples.areas(Eigen::Index(i)) * w * w.transpose();
    }
    sink = sink + C(0, 0);
    std::printf("| samples into C (naive Eigen outer products, 1 pass) | %.1f M/s | one core |\n", double(samples.size()) / seconds(t0) / 1e6);
  }
  {
    TriangleMesh flat = torus.mesh;
    flat.corner_normals.resize(3, 0);
    const int reps = 20;
    auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) sink = sink + moment_matrix(flat).C(0, 0);
    std::printf("| flat triangles integrated exactly | %.1f M/s | %zu faces |\n", reps * double(flat.num_faces()) / seconds(t0) / 1e6,
                flat.num_faces());
    t0 = Clock::now();
    for (int r = 0; r < reps; ++r) sink = sink + moment_matrix(torus.mesh).C(0, 0);
    std::printf("| smooth triangles (6-point rule) | %.1f M/s | |\n", reps * double(torus.mesh.num_faces()) / seconds(t0) / 1e6);
  }
  for (const std::string name : {"torus", "thread", "sphere", "box"}) {
    const MomentMatrix M = moment_matrix(shapes::make(name, {64, 8}).mesh);
    const int reps = 2000;
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) sink = sink + classify(M).symmetry.residual;
    std::printf("| decision (spectrum + classify + refine), %s | %.1f µs | |\n", name.c_str(), seconds(t0) / reps * 1e6);
  }
  {
    // PCL CovarianceSampling: the 6×6 matrix of (p × n, n) and its condition number only.
    pcl::PointCloud<pcl::PointNormal>::Ptr cloud(new pcl::PointCloud<pcl::PointNormal>);
    const std::size_t n = 200000;
    cloud->resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      auto& p = (*cloud)[i];
      p.x = float(samples.points(0, Eigen::Index(i))), p.y = float(samples.points(1, Eigen::Index(i))),
      p.z = float(samples.points(2, Eigen::Index(i)));
      p.normal_x = float(samples.normals(0, Eigen::Index(i))), p.normal_y = float(samples.normals(1, Eigen::Index(i))),
      p.normal_z = float(samples.normals(2, Eigen::Index(i)));
    }
    pcl::CovarianceSampling<pcl::PointNormal, pcl::PointNormal> cs;
    cs.setInputCloud(cloud);
    cs.setNormals(cloud);
    cs.setNumberOfSamples(unsigned(n));
    auto t0 = Clock::now();
    const double cond = cs.computeConditionNumber();
    const double pcl_s = seconds(t0);
    SurfaceSamples sub;
    sub.points = samples.points.leftCols(Eigen::Index(n));
    sub.normals = samples.normals.leftCols(Eigen::Index(n));
    sub.areas = samples.areas.head(Eigen::Index(n));
    t0 = Clock::now();
    const Classification c = classify(moment_matrix(sub));
    const double ours_s = seconds(t0);
    std::printf("| PCL CovarianceSampling condition number, 200k points | %.1f ms | κ = %.3g, says nothing of which motion |\n", pcl_s * 1e3, cond);
    std::printf("| reuleaux C + full decision, same 200k points | %.1f ms | %s, ratio %.2f× PCL's time |\n", ours_s * 1e3, to_string(c.symmetry.pair),
                ours_s / pcl_s);
  }
  std::printf("\n(sink %g)\n", double(sink));
}
