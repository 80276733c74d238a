// The neighbourhoods behind the normals (issue #19): the grid of cubes (src/spatial/cell_grid.hpp)
// against brute force and against the k-d tree, on clouds made to break it: a dense cluster
// (larger than a block may be), copies of one point, stray points far from the rest, NaNs.
#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/spatial/point_tree.hpp>

#include "../../src/spatial/cell_grid.hpp"
#include "../../src/spatial/radix_sort.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <numeric>
#include <random>
#include <set>

#include "support.hpp"

using namespace reuleaux;

namespace {

/// Points on a wavy sheet (a surface, as scans are) with position noise, then the hard cases.
Eigen::Matrix3Xd messy_cloud(test::Rng& rng, int surface, int cluster, int copies, int strays, int nans) {
  Eigen::Matrix3Xd p(3, surface + cluster + copies + strays + nans);
  int c = 0;
  for (int i = 0; i < surface; ++i) {
    const double u = rng.uniform(-1, 1), v = rng.uniform(-1, 1);
    p.col(c++) = Eigen::Vector3d(u, v, 0.2 * std::sin(3 * u) * std::cos(2 * v) + rng.normal(0.003));
  }
  for (int i = 0; i < cluster; ++i) p.col(c++) = Eigen::Vector3d(0.3 + rng.normal(0.002), -0.2 + rng.normal(0.002), rng.normal(0.002));
  for (int i = 0; i < copies; ++i) p.col(c++) = Eigen::Vector3d(-0.5, 0.5, 0.1);
  for (int i = 0; i < strays; ++i) p.col(c++) = Eigen::Vector3d(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
  for (int i = 0; i < nans; ++i) p.col(c++) = Eigen::Vector3d(std::nan(""), 0, 1);
  return p;
}

/// The covariance of the points nearest to `q` (brute force: a full sort).
Eigen::Matrix3d brute_covariance(const Eigen::Matrix3Xd& p, const Eigen::Vector3d& q, int k) {
  std::vector<std::pair<double, Eigen::Index>> d;
  for (Eigen::Index j = 0; j < p.cols(); ++j)
    if (p.col(j).allFinite()) d.push_back({(p.col(j) - q).squaredNorm(), j});
  std::sort(d.begin(), d.end());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int j = 0; j < k; ++j) mean += p.col(d[std::size_t(j)].second);
  mean /= k;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int j = 0; j < k; ++j) cov += (p.col(d[std::size_t(j)].second) - mean) * (p.col(d[std::size_t(j)].second) - mean).transpose();
  return cov / k;
}

}  // namespace

TEST_CASE("every block holds every point within its reach, and sums a ball as the k-d tree does", "[io][neighbourhoods]") {
  test::Rng rng(1901);
  const Eigen::Matrix3Xd p = messy_cloud(rng, 4000, 300, 50, 20, 5);
  const spatial::PointTree tree(p);
  std::atomic<int> bad_thread{0};
  for (const double cell : {0.02, 0.05, 0.3}) {
    std::vector<int> visits(std::size_t(p.cols()), 0);
    std::size_t checked = 0, missing = 0, bad_moments = 0;
    std::mutex tally;  // the blocks come on two threads
    const bool built = spatial::for_each_cell(p, cell, 2, [&](const spatial::CellBlock& b, int thread) {
      if (thread != 0 && thread != 1) ++bad_thread;
      std::vector<char> in_block(std::size_t(p.cols()), 0);
      for (const Eigen::Index j : b.index) in_block[std::size_t(j)] = 1;
      for (const Eigen::Index i : b.members) {
        const std::lock_guard<std::mutex> lock(tally);
        ++visits[std::size_t(i)];
        const Eigen::Vector3d q = p.col(i) - b.centre;
        const double reach = b.reach(q);
        if (i % 7 != 0) continue;  // a seventh of the points, each against all others
        for (Eigen::Index j = 0; j < p.cols(); ++j)
          if (p.col(j).allFinite() && (p.col(j) - p.col(i)).norm() < reach && !in_block[std::size_t(j)]) ++missing;
        // A ball within the reach, summed from the block and by the tree.
        const double r = 0.9 * reach;
        const spatial::PointTree::Moments a = b.moments_within(q, r * r), t = tree.ball_moments(p.col(i), r);
        const double scale = r * r * std::max(t.count, 1);
        if (a.count != t.count || (a.sum - t.sum).norm() > 1e-9 * r * std::max(t.count, 1) || (a.outer - t.outer).norm() > 1e-9 * scale)
          ++bad_moments;
        ++checked;
      }
    });
    REQUIRE(built);
    CHECK(bad_thread == 0);
    INFO("cube side " << cell);
    CHECK(checked > 500);
    CHECK(missing == 0);
    CHECK(bad_moments == 0);
    // Each finite point is a member of exactly one block; a NaN point of none.
    for (Eigen::Index i = 0; i < p.cols(); ++i) CHECK(visits[std::size_t(i)] == (p.col(i).allFinite() ? 1 : 0));
  }
  // Cubes too small for 2²¹ along an axis (and sides that are not sides): no grid, nothing visited.
  int visited = 0;
  CHECK_FALSE(spatial::for_each_cell(p, 1e-9, 1, [&](const spatial::CellBlock&, int) { ++visited; }));
  CHECK_FALSE(spatial::for_each_cell(p, 0.0, 1, [&](const spatial::CellBlock&, int) { ++visited; }));
  CHECK_FALSE(spatial::for_each_cell(p, std::nan(""), 1, [&](const spatial::CellBlock&, int) { ++visited; }));
  CHECK(visited == 0);
}

TEST_CASE("fixed-k normals are the PCA of the k nearest points found by brute force, on a messy cloud", "[io][neighbourhoods][normals]") {
  // 12 000 points of a dense cluster in one cube of the grid's size: more than a block may hold, so
  // its points take the tree; strays and NaNs beside them. Ties are avoided (copies only of a point
  // whose neighbourhood is all copies, which fits to nothing).
  test::Rng rng(1902);
  const Eigen::Matrix3Xd p = messy_cloud(rng, 20000, 12000, 0, 40, 3);
  spatial::NormalOptions opt;
  opt.neighbours = 24;
  const SurfaceSamples s = spatial::estimate_normals(p, opt);
  // estimate_normals keeps the input's order and drops the points without a normal (the NaNs).
  REQUIRE(Eigen::Index(s.size()) == p.cols() - 3);
  int checked = 0, wrong = 0;
  for (Eigen::Index i = 0; i < s.points.cols(); i += 97) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(brute_covariance(p, s.points.col(i), 24));
    const double agreement = std::abs(es.eigenvectors().col(0).dot(s.normals.col(i)));
    ++checked;
    if (agreement < 1 - 1e-9) {
      ++wrong;
      UNSCOPED_INFO("point " << i << " at " << s.points.col(i).transpose() << ": |n · n_brute| = " << agreement);
    }
  }
  CHECK(checked > 300);
  CHECK(wrong == 0);
}

TEST_CASE("the radix sort orders keys as a stable comparison sort does", "[io][neighbourhoods]") {
  std::mt19937_64 gen(1904);
  // Random keys; keys with few distinct values (many ties, whose input order must be kept); keys
  // differing only in their high bits, or only in their low bits (skipped digits); none; one.
  std::vector<std::vector<std::uint64_t>> cases(6);
  for (int i = 0; i < 50000; ++i) cases[0].push_back(gen());
  for (int i = 0; i < 50000; ++i) cases[1].push_back(gen() % 7);
  for (int i = 0; i < 50000; ++i) cases[2].push_back(gen() << 48);
  for (int i = 0; i < 50000; ++i) cases[3].push_back((gen() & 0xff) | (std::uint64_t(1) << 62));
  cases[5].push_back(42);
  for (const auto& keys : cases) {
    std::vector<Eigen::Index> expected(keys.size());
    std::iota(expected.begin(), expected.end(), Eigen::Index(0));
    std::stable_sort(expected.begin(), expected.end(), [&](Eigen::Index a, Eigen::Index b) { return keys[std::size_t(a)] < keys[std::size_t(b)]; });
    CHECK(spatial::stable_order(keys) == expected);
  }
}

TEST_CASE("nearest_neighbours gives every point its k nearest others, by brute force, on messy clouds", "[neighbourhoods]") {
  test::Rng rng(20261222);
  for (int trial = 0; trial < 4; ++trial) {
    // The surface graph's k = 8 and the mesh graph's k = 6, on a sheet with a dense cluster, copies
    // of one point and strays (NaNs are the loader's to drop before).
    const Eigen::Matrix3Xd p = messy_cloud(rng, 1500 + 500 * trial, 300, 12, 5, 0);
    for (const int k : {6, 8}) {
      const Eigen::MatrixXi nn = spatial::nearest_neighbours(p, k);
      REQUIRE(nn.rows() == k);
      REQUIRE(nn.cols() == p.cols());
      for (Eigen::Index i = 0; i < p.cols(); i += 7) {
        std::vector<double> all;
        for (Eigen::Index j = 0; j < p.cols(); ++j)
          if (j != i) all.push_back((p.col(j) - p.col(i)).squaredNorm());
        std::partial_sort(all.begin(), all.begin() + k, all.end());
        std::vector<double> got;
        for (int m = 0; m < k; ++m) {
          const int j = nn(m, i);
          REQUIRE(j >= 0);
          REQUIRE(j != i);
          got.push_back((p.col(j) - p.col(i)).squaredNorm());
        }
        std::sort(got.begin(), got.end());
        REQUIRE(std::set<int>(nn.col(i).data(), nn.col(i).data() + k).size() == std::size_t(k));  // no neighbour twice
        for (int m = 0; m < k; ++m) REQUIRE(got[std::size_t(m)] == Approx(all[std::size_t(m)]).margin(1e-15));
      }
    }
  }
  // Fewer points than k + 1: the others, then −1.
  const Eigen::Matrix3Xd few = Eigen::Matrix3Xd::Random(3, 4);
  const Eigen::MatrixXi nn = spatial::nearest_neighbours(few, 8);
  for (Eigen::Index i = 0; i < 4; ++i) {
    std::set<int> others(nn.col(i).data(), nn.col(i).data() + 3);
    CHECK(others.size() == 3);
    CHECK(!others.count(int(i)));
    for (int m = 3; m < 8; ++m) CHECK(nn(m, i) == -1);
  }
}
