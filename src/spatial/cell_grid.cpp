#include "cell_grid.hpp"
#include "radix_sort.hpp"

#include "../cpu_clones.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace reuleaux::spatial {
namespace {

constexpr int kBits = 21;  // bits per axis of a cube's key
constexpr std::int64_t kCells = std::int64_t(1) << kBits;

std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
  return std::uint64_t(i) << (2 * kBits) | std::uint64_t(j) << kBits | std::uint64_t(k);
}

using simd::load;
using simd::Quad;
typedef long QuadMask __attribute__((vector_size(32)));

/// |p − q|² of `size` points (SoA, padded to whole Quads) into d2.
REULEAUX_CPU_CLONES void squared_distances_kernel(const double* x, const double* y, const double* z, std::size_t size, const double* q, double* d2) {
  const Quad qx = Quad{} + q[0], qy = Quad{} + q[1], qz = Quad{} + q[2];
  std::size_t m = 0;
  for (; m + 4 <= size; m += 4) {
    const Quad dx = load(x + m) - qx, dy = load(y + m) - qy, dz = load(z + m) - qz;
    const Quad s = dx * dx + dy * dy + dz * dz;
    for (int l = 0; l < 4; ++l) d2[m + std::size_t(l)] = s[l];
  }
  for (; m < size; ++m) d2[m] = (x[m] - q[0]) * (x[m] - q[0]) + (y[m] - q[1]) * (y[m] - q[1]) + (z[m] - q[2]) * (z[m] - q[2]);
}

/// The ten sums of the points with |p − q|² < r2 (count, Σ d, Σ d dᵀ upper triangle, d = p − q),
/// four points at a time; a point outside the ball adds with weight 0. The arrays are padded to
/// whole Quads with far points (kPad), which weigh 0.
REULEAUX_CPU_CLONES void ball_sums_kernel(const double* x, const double* y, const double* z, std::size_t padded, const double* q, double r2,
                                          double* out) {
  const Quad qx = Quad{} + q[0], qy = Quad{} + q[1], qz = Quad{} + q[2], radius2 = Quad{} + r2, one = Quad{} + 1.0, zero = Quad{};
  Quad acc[10] = {};
  for (std::size_t m = 0; m < padded; m += 4) {
    const Quad dx = load(x + m) - qx, dy = load(y + m) - qy, dz = load(z + m) - qz;
    const QuadMask inside = dx * dx + dy * dy + dz * dz < radius2;
    const Quad w = inside ? one : zero;
    const Quad wx = w * dx, wy = w * dy, wz = w * dz;
    acc[0] += w, acc[1] += wx, acc[2] += wy, acc[3] += wz;
    acc[4] += wx * dx, acc[5] += wx * dy, acc[6] += wx * dz, acc[7] += wy * dy, acc[8] += wy * dz, acc[9] += wz * dz;
  }
  for (int s = 0; s < 10; ++s) out[s] = (acc[s][0] + acc[s][1]) + (acc[s][2] + acc[s][3]);
}

// Padding coordinate: its offset squares to +∞ (never inside a ball, never near), and 0 × it is 0.
constexpr double kPad = 1e300;

}  // namespace

void CellBlock::squared_distances(const Eigen::Vector3d& q, std::vector<double>& d2) const {
  d2.resize(index.size());
  squared_distances_kernel(x.data(), y.data(), z.data(), index.size(), q.data(), d2.data());
}

PointTree::Moments CellBlock::moments_within(const Eigen::Vector3d& q, double r2) const {
  double sum[10];
  ball_sums_kernel(x.data(), y.data(), z.data(), x.size(), q.data(), r2, sum);
  PointTree::Moments out;
  out.count = int(sum[0]);
  out.sum = Eigen::Vector3d(sum[1], sum[2], sum[3]);
  out.outer << sum[4], sum[5], sum[6], sum[5], sum[7], sum[8], sum[6], sum[8], sum[9];
  return out;
}

bool for_each_cell(const Eigen::Matrix3Xd& points, double cell, int threads, const std::function<void(const CellBlock& block, int thread)>& visit) {
  if (!(cell > 0) || !std::isfinite(cell)) return false;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<Eigen::Index> finite;
  finite.reserve(std::size_t(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    if (points.col(i).allFinite()) finite.push_back(i), lo = lo.cwiseMin(points.col(i)), hi = hi.cwiseMax(points.col(i));
  if (finite.empty()) return true;
  // One empty cube of margin on each side, so that a block never needs a coordinate below 0.
  lo -= Eigen::Vector3d::Constant(cell);
  if (!(((hi - lo) / cell).maxCoeff() < double(kCells - 2))) return false;

  // The points sorted by cube; runs of equal keys are the occupied cubes.
  std::vector<std::uint64_t> keys(finite.size());
  const auto cube = [&](Eigen::Index i) { return ((points.col(i) - lo) / cell).array().floor().cast<std::int64_t>().eval(); };
  for (std::size_t m = 0; m < finite.size(); ++m) {
    const auto c = cube(finite[m]);
    keys[m] = key(c(0), c(1), c(2));
  }
  const std::vector<Eigen::Index> by_cube = stable_order(keys);
  std::vector<std::uint64_t> cube_key;     // each occupied cube's key, ascending
  std::vector<std::size_t> cube_start{0};  // its points are by_cube[cube_start[c] .. cube_start[c + 1])
  for (std::size_t m = 0; m < by_cube.size(); ++m) {
    const std::uint64_t km = keys[std::size_t(by_cube[m])];
    if (m > 0 && km == cube_key.back()) continue;
    if (m > 0) cube_start.push_back(m);
    cube_key.push_back(km);
  }
  cube_start.push_back(by_cube.size());
  const auto cubes = std::int64_t(cube_key.size());
  // The points themselves in cube order, so that a block copies contiguous runs.
  Eigen::Matrix3Xd sorted(3, Eigen::Index(by_cube.size()));
  std::vector<Eigen::Index> sorted_index(by_cube.size());
  for (std::size_t m = 0; m < by_cube.size(); ++m)
    sorted_index[m] = finite[std::size_t(by_cube[m])], sorted.col(Eigen::Index(m)) = points.col(sorted_index[m]);

#pragma omp parallel num_threads(std::max(threads, 1))
  {
    CellBlock block;
    block.half_block = 1.5 * cell;
    const int thread = omp_get_thread_num();
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t c = 0; c < cubes; ++c) {
      const std::uint64_t kc = cube_key[std::size_t(c)];
      const std::int64_t ci = std::int64_t(kc >> (2 * kBits)), cj = std::int64_t(kc >> kBits & (kCells - 1)), ck = std::int64_t(kc & (kCells - 1));
      block.centre = lo + cell * Eigen::Vector3d(double(ci) + 0.5, double(cj) + 0.5, double(ck) + 0.5);
      block.members.clear(), block.x.clear(), block.y.clear(), block.z.clear(), block.index.clear();
      for (std::size_t m = cube_start[std::size_t(c)]; m < cube_start[std::size_t(c) + 1]; ++m) block.members.push_back(sorted_index[m]);
      // The three cubes along k of each (i, j) column have consecutive keys: one search per column.
      for (std::int64_t di = -1; di <= 1; ++di)
        for (std::int64_t dj = -1; dj <= 1; ++dj) {
          const std::uint64_t last = key(ci + di, cj + dj, ck + 1);
          for (auto at = std::lower_bound(cube_key.begin(), cube_key.end(), key(ci + di, cj + dj, ck - 1)); at != cube_key.end() && *at <= last;
               ++at) {
            const std::size_t n = std::size_t(at - cube_key.begin());
            for (std::size_t m = cube_start[n]; m < cube_start[n + 1]; ++m) {
              block.x.push_back(sorted(0, Eigen::Index(m)) - block.centre(0));
              block.y.push_back(sorted(1, Eigen::Index(m)) - block.centre(1));
              block.z.push_back(sorted(2, Eigen::Index(m)) - block.centre(2));
              block.index.push_back(sorted_index[m]);
            }
          }
        }
      while (block.x.size() % 4 != 0) block.x.push_back(kPad), block.y.push_back(kPad), block.z.push_back(kPad);
      visit(block, thread);
    }
  }
  return true;
}

}  // namespace reuleaux::spatial
