// Stage 2 for point clouds: normals by PCA of k nearest neighbours, area weights from spacing,
// and the noise of given normals. The neighbourhoods come from a grid of cubes visited cube by
// cube (cell_grid.hpp), with the k-d tree of spatial/point_tree.hpp for the points the grid's blocks
// cannot answer exactly; both give the same neighbours and the same sums.
#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/spatial/point_tree.hpp>
#include <reuleaux/spatial/threads.hpp>

#include "cell_grid.hpp"

#include <reuleaux/geometry/cloud_statistics.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace reuleaux::spatial {
namespace {

/// A non-negative float's bits, which order as the floats do.
std::uint32_t float_bits(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

/// Every point's k nearest neighbours (itself first), found once and shared by the spacing, the
/// first PCA fit and the given normals' agreement. Columns are points; −1 past the cloud's size.
/// Of the distances only two are kept (a table of them all would be most of the memory the normals
/// touch): the spacing's neighbour's and the last one's.
struct Neighbourhoods {
  static constexpr int kSpacing = 9;  ///< the point itself and 8 neighbours measure the spacing
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic> index;
  Eigen::VectorXf spacing_d2;  ///< squared distance of the min(kSpacing, found)-th nearest
  Eigen::VectorXf last_d2;     ///< squared distance of the last nearest found
  int k = 0;

  /// Records point i's `found` nearest, nearest first: neighbour(j) its column, d2(j) its squared distance.
  template <class Neighbour, class Distance>
  void set(Eigen::Index i, int found, Neighbour&& neighbour, Distance&& d2) {
    for (int j = 0; j < found; ++j) index(j, i) = int(neighbour(j));
    if (found > 0) spacing_d2(i) = float(d2(std::min(kSpacing, found) - 1)), last_d2(i) = float(d2(found - 1));
  }

  /// How many of point i's first `upto` neighbours exist.
  int found(Eigen::Index i, int upto) const {
    int n = 0;
    while (n < std::min(upto, k) && index(n, i) >= 0) ++n;
    return n;
  }
};

/// The distance within which a typical point has k neighbours: the median of the k-th neighbour's
/// distance over up to 256 points spread through the cloud (its spatial order), from the tree.
double typical_kth_distance(const PointTree& tree, int k) {
  const Eigen::Matrix3Xd& p = tree.points();
  const Eigen::Index step = std::max<Eigen::Index>(1, p.cols() / 256);
  std::vector<Eigen::Index> idx;
  std::vector<double> d2, kth;
  for (Eigen::Index i = step / 2; i < p.cols(); i += step)
    if (tree.neighbours(p.col(i), k, idx, d2) == k) kth.push_back(std::sqrt(d2[std::size_t(k - 1)]));
  return median(kth);
}

/// The grid's cube side per typical reach of a query (the k-th neighbour's distance, the ball's
/// radius): with h = 1.2 r a block reaches 1.2 r or more from every point of its cube
/// (cell_grid.hpp), so that about 1 % of the points are left to the tree, while it gathers about
/// 3.4 (h / r)² ≈ 5 times the points the query needs on a surface. Measured on the 200 000-point
/// scans of analysis/bench/bench_scan.cpp: 1.0 leaves 20 % to the tree and is slower, 1.4 gathers more
/// for no gain.
constexpr double kCellPerReach = 1.2;
/// A block denser than this (thousands of copies of a point, a cluster far denser than the rest)
/// is left to the tree: its members would each scan all of it.
constexpr std::size_t kLargestBlock = 8192;
/// Points whose first fit measures a large cloud's noise (a median; its relative standard error
/// is then about 1 %, well inside the third by which the second fit's size must differ).
constexpr Eigen::Index kNoiseSample = 25000;

Neighbourhoods neighbourhoods(const PointTree& tree, int k, int threads) {
  const Eigen::Matrix3Xd& p = tree.points();
  const Eigen::Index n = p.cols();
  Neighbourhoods nb;
  nb.k = int(std::min<Eigen::Index>(k, n));
  nb.index.setConstant(nb.k, n, -1);
  nb.spacing_d2.setZero(n), nb.last_d2.setZero(n);
  const auto from_tree = [&](Eigen::Index i, std::vector<Eigen::Index>& idx, std::vector<double>& d2) {
    const int found = tree.neighbours(p.col(i), nb.k, idx, d2);
    nb.set(
        i, found, [&](int j) { return idx[std::size_t(j)]; }, [&](int j) { return d2[std::size_t(j)]; });
  };
  // Cube by cube: a point's k nearest in its block are its k nearest in the cloud when the k-th
  // lies within the block's reach; else the tree is asked. Only the block's points within a
  // threshold are ranked: the previous point's k-th distance grown by a third (points of a cube
  // are close, and so are their k-th distances), widened to the reach when fewer than k fall within.
  struct Scratch {
    std::vector<double> d2;
    std::vector<std::uint64_t> ranked;  // (float d², position in block): integer order = distance order
    std::vector<Eigen::Index> idx;
    std::vector<double> tree_d2;
    double previous_kth = 0;  // squared; the blocks come in space-filling order, so it carries over
  };
  std::vector<Scratch> scratch(std::size_t(std::max(threads, 1)));
  const auto by_block = [&](const CellBlock& b, int thread) {
    Scratch& s = scratch[std::size_t(thread)];
    double& previous_kth = s.previous_kth;
    for (const Eigen::Index i : b.members) {
      if (b.index.size() > kLargestBlock) {
        from_tree(i, s.idx, s.tree_d2);
        continue;
      }
      const Eigen::Vector3d q = p.col(i) - b.centre;
      const double reach2 = std::pow(std::max(b.reach(q), 0.0), 2);
      b.squared_distances(q, s.d2);
      const auto rank_within = [&](double t2) {
        s.ranked.resize(s.d2.size());
        std::size_t c = 0;
        for (std::size_t m = 0; m < s.d2.size(); ++m) {  // branch-free: every point written, the kept ones advance
          s.ranked[c] = std::uint64_t(float_bits(float(s.d2[m]))) << 32 | m;
          c += s.d2[m] < t2;
        }
        s.ranked.resize(c);
        return c >= std::size_t(nb.k);
      };
      const double guess = previous_kth * (4.0 / 3.0);
      if ((guess > 0 && guess < reach2 && rank_within(guess)) || rank_within(reach2)) {
        std::sort(s.ranked.begin(), s.ranked.end());
        // Distances equal as floats (rare) are ordered by their exact values, as the tree orders them.
        for (auto run = s.ranked.begin(); run < s.ranked.begin() + nb.k;) {
          const auto end = std::find_if(run, s.ranked.end(), [&](std::uint64_t r) { return r >> 32 != *run >> 32; });
          if (end - run > 1) std::sort(run, end, [&](std::uint64_t a, std::uint64_t b) { return s.d2[a & 0xffffffff] < s.d2[b & 0xffffffff]; });
          run = end;
        }
        const auto at = [&](int j) { return s.ranked[std::size_t(j)] & 0xffffffff; };
        nb.set(
            i, nb.k, [&](int j) { return b.index[at(j)]; }, [&](int j) { return s.d2[at(j)]; });
        previous_kth = s.d2[s.ranked[std::size_t(nb.k - 1)] & 0xffffffff];
        continue;
      }
      from_tree(i, s.idx, s.tree_d2);
    }
  };
  if (nb.k > 0 && for_each_cell(p, kCellPerReach * typical_kth_distance(tree, nb.k), threads, by_block)) return nb;
#pragma omp parallel num_threads(threads)
  {
    std::vector<Eigen::Index> idx;
    std::vector<double> d2;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) from_tree(i, idx, d2);
  }
  return nb;
}

/// Area per point from the distance to the 8th neighbour, that distance, and the mean of the 8
/// neighbours (the point itself excluded).
void spacing_areas(const Eigen::Matrix3Xd& p, const Neighbourhoods& nb, Eigen::VectorXd& areas, Eigen::VectorXd& spacing,
                   Eigen::Matrix3Xd& neighbour_mean) {
  const Eigen::Index n = p.cols();
  const int k = std::min(Neighbourhoods::kSpacing, nb.k);
  Eigen::VectorXd r2(n);
  neighbour_mean.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int found = nb.found(i, k);
    // Scaled so that r2 / (k − 1) is the squared distance per neighbour found.
    r2(i) = found > 1 ? double(nb.spacing_d2(i)) * (k - 1) / (found - 1) : 0.0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int j = 1; j < found; ++j) c += p.col(nb.index(j, i));
    neighbour_mean.col(i) = found > 1 ? Eigen::Vector3d(c / (found - 1)) : Eigen::Vector3d(p.col(i));
  }
  areas_from_spacing(r2, k - 1, areas, spacing);
}

/// PCA of every point's k nearest neighbours (itself included, as PCL counts them).
struct Fits {
  Eigen::Matrix3Xd normals;
  Eigen::VectorXd variation;  ///< λ₀ / (λ₀ + λ₁ + λ₂)
  Eigen::VectorXd variance;   ///< the normal's predicted variance per tangent direction, rad²
  Eigen::VectorXd residual;   ///< RMS distance of the neighbours from the fitted plane, input units
};

Fits sized(Eigen::Index n) {
  Fits f;
  f.normals.resize(3, n), f.variation.resize(n), f.variance.resize(n), f.residual.resize(n);
  return f;
}

/// The PCA of one neighbourhood, from its moments about point i, into column i of f. The offsets
/// are at most the neighbourhood's radius, so forming the covariance from moments about the point
/// (one pass) loses nothing that matters.
void fit_point(const PointTree::Moments& m, Eigen::Index i, Fits& f) {
  const int found = m.count;
  const Eigen::Matrix3d cov = m.outer - m.sum * m.sum.transpose() / std::max(found, 1);
  const double trace = cov.trace();
  if (found < 3 || !(trace > 0)) {
    f.normals.col(i).setConstant(std::numeric_limits<double>::quiet_NaN());
    f.variation(i) = f.variance(i) = f.residual(i) = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov / trace);  // scaled to unit trace: the closed form stays accurate
  const Eigen::Vector3d l = es.eigenvalues().cwiseMax(0);
  f.normals.col(i) = es.eigenvectors().col(0);
  f.variation(i) = l(0) / l.sum();
  f.variance(i) = pca_normal_variance(l, found);
  f.residual(i) = std::sqrt(l(0) * trace / found);
}

/// The moments of point i's first `upto` neighbours in the table, about the point.
PointTree::Moments table_moments(const Eigen::Matrix3Xd& p, const Neighbourhoods& table, Eigen::Index i, int upto) {
  PointTree::Moments m;
  for (int j = 0, found = table.found(i, upto); j < found; ++j) m.add(p.col(table.index(j, i)) - p.col(i));
  return m;
}

/// PCA of the first k neighbours in the table (itself included, as PCL counts them) of every
/// `stride`-th point: column j of the result is point j · stride's.
Fits fit_neighbours(const Eigen::Matrix3Xd& p, const Neighbourhoods& table, int k, int threads, Eigen::Index stride = 1) {
  Fits f = sized((p.cols() + stride - 1) / stride);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index j = 0; j < f.variation.size(); ++j) fit_point(table_moments(p, table, j * stride, k), j, f);
  return f;
}

/// Where the plane fitted to moments taken about a point meets the normal through it, as an offset
/// from the point: n (n · c), c the centroid's offset and n the smallest principal direction; and
/// the variance along n. Zero offset when the moments fix no plane.
struct FootOnFit {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double thickness2 = std::numeric_limits<double>::infinity();
};
FootOnFit foot_on_fit(const PointTree::Moments& m) {
  FootOnFit out;
  if (m.count < 3) return out;
  const Eigen::Vector3d c = m.sum / m.count;
  const Eigen::Matrix3d cov = m.outer / m.count - c * c.transpose();
  const double trace = cov.trace();
  if (!(trace > 0)) return out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov / trace);
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  out.offset = n * n.dot(c);
  out.thickness2 = std::max(0.0, es.eigenvalues()(0)) * trace;
  return out;
}

/// The moments within r of q's foot on the plane of those within r of q, when that plane fits them
/// within `flat2` (a variance along its normal); else those within r of q. `within(q, r)` gives
/// the moments within r of q.
template <class Within>
PointTree::Moments about_foot(const Within& within, const Eigen::Vector3d& q, double r, double flat2) {
  const PointTree::Moments first = within(q, r);
  const FootOnFit foot = foot_on_fit(first);
  return foot.thickness2 <= flat2 ? within(Eigen::Vector3d(q + foot.offset), r) : first;
}

/// PCA of the points within radii(i) of every point i, cube by cube (cell_grid.hpp), the tree
/// summing the balls that reach past their block. A ball of fewer than 3 points (copies of the
/// point, radius 0) takes the table's neighbours instead.
///
/// Each ball is taken twice: about the point, then about its foot on the first ball's plane. A
/// ball about a noisy point holds more of the points on its own side of the surface near it than
/// far from it; where the ball is lopsided (a sheet's edge, a scan's rim) that tilts the plane
/// towards the point by an amount that grows with its own error, which the PCA model does not
/// predict: at an open edge of a sheet with noise a third of the ball's radius, 0.21 rad across the
/// edge against 0.04 inside and the model's 0.13; about the foot, 0.10. Inside a sheet the two
/// balls give the same fit. Only a ball whose plane fits it within twice the cloud's position
/// noise is taken again: at a crease the first plane cuts across the V, and a ball about the foot,
/// off the surface, would hold a lopsided piece of it (a nut's flanks at 0.2 % noise lost a tenth
/// of their area).
Fits fit_balls(const PointTree& tree, const Neighbourhoods& table, const Eigen::VectorXd& radii, int threads, double position_noise) {
  const double flat2 = 4 * position_noise * position_noise;
  const Eigen::Matrix3Xd& p = tree.points();
  Fits f = sized(p.cols());
  const auto finish = [&](PointTree::Moments m, Eigen::Index i) { fit_point(m.count < 3 ? table_moments(p, table, i, table.k) : m, i, f); };
  const auto by_block = [&](const CellBlock& b, int) {
    const auto within = [&](const Eigen::Vector3d& q, double r) {
      return r <= b.reach(q) && b.index.size() <= kLargestBlock ? b.moments_within(q, r * r) : tree.ball_moments(q + b.centre, r);
    };
    for (const Eigen::Index i : b.members) finish(about_foot(within, Eigen::Vector3d(p.col(i) - b.centre), radii(i), flat2), i);
  };
  // Non-finite points are in no cube; their fits are NaN.
  for (Eigen::Index i = 0; i < p.cols(); ++i)
    if (!p.col(i).allFinite()) fit_point({}, i, f);
  const std::vector<double> r(radii.data(), radii.data() + radii.size());
  if (for_each_cell(p, kCellPerReach * median(r), threads, by_block)) return f;
  const auto within = [&](const Eigen::Vector3d& q, double radius) { return tree.ball_moments(q, radius); };
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index i = 0; i < p.cols(); ++i) finish(about_foot(within, Eigen::Vector3d(p.col(i)), radii(i), flat2), i);
  return f;
}

/// The columns of m in the given order. The clouds are processed in spatial_order: neighbours in
/// space are then neighbours in memory, which roughly halves the time of the neighbour searches
/// and fits on clouds stored in scan or random order.
Eigen::Matrix3Xd in_order(const Eigen::Matrix3Xd& m, const std::vector<Eigen::Index>& order) {
  Eigen::Matrix3Xd out(3, Eigen::Index(order.size()));
  for (Eigen::Index j = 0; j < out.cols(); ++j) out.col(j) = m.col(order[std::size_t(j)]);
  return out;
}

/// Undoes in_order: element order[j] of the result is element j of x (columns of a matrix).
Eigen::Matrix3Xd to_input_order(const Eigen::Matrix3Xd& x, const std::vector<Eigen::Index>& order) {
  Eigen::Matrix3Xd out(3, x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) out.col(order[std::size_t(j)]) = x.col(j);
  return out;
}
Eigen::VectorXd to_input_order(const Eigen::VectorXd& x, const std::vector<Eigen::Index>& order) {
  Eigen::VectorXd out(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) out(order[std::size_t(j)]) = x(j);
  return out;
}
template <class T>
std::vector<T> to_input_order(const std::vector<T>& x, const std::vector<Eigen::Index>& order) {
  std::vector<T> out(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) out[std::size_t(order[j])] = x[j];
  return out;
}

/// Fits of balls holding about k points each: the table's last neighbour's distance grown by
/// sqrt(k / found) (points on a surface), searched by radius, which is far cheaper than keeping
/// hundreds of neighbours sorted; the fits use the count found.
Fits fits_of_about(const PointTree& tree, const Neighbourhoods& table, int k, int threads, double position_noise) {
  const Eigen::Index n = tree.points().cols();
  Eigen::VectorXd radii(n);
  std::vector<double> positive;
  for (Eigen::Index i = 0; i < n; ++i) {
    const int found = std::max(table.found(i, table.k), 1);
    radii(i) = std::sqrt(double(table.last_d2(i)) * double(k) / double(found));
    if (radii(i) > 0) positive.push_back(radii(i));
  }
  // A point with k copies of itself has a ball of radius 0; it takes the cloud's median ball,
  // which holds the surface around the copies.
  const double typical = median(positive);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(radii(i) > 0)) radii(i) = typical;
  return fit_balls(tree, table, radii, threads, position_noise);
}

/// The normals' target RMS error (rad) when k is chosen from the cloud; for a depth camera's,
/// whose error falls only as 1/k, a looser one: 0.03 would take disks of 3 cm on a Kinect's table
/// at 1 m, wider than a can's side.
constexpr double kTargetAngle = 0.03;
constexpr double kDepthTargetAngle = 0.05;

/// What caps a cloud's neighbourhoods (largest_neighbourhood): the median area per point, and the
/// RMS distance of the finite points from their mean (a NaN must not make the cap NaN).
struct CloudExtent {
  double area_per_point = 0, rms_radius = 0;
  int largest_neighbourhood() const { return reuleaux::largest_neighbourhood(area_per_point, rms_radius); }
};
CloudExtent extent_of(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& areas) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double count = 0, squares = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    if (points.col(i).allFinite()) mean += points.col(i), ++count;
  mean /= std::max(count, 1.0);
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    if (points.col(i).allFinite()) squares += (points.col(i) - mean).squaredNorm();
  return {median(std::vector<double>(areas.data(), areas.data() + areas.size())), std::sqrt(squares / std::max(count, 1.0))};
}

/// The fits with k chosen as estimate_normals documents (24, then sized to the noise).
Fits sized_fits(const PointTree& tree, const NormalOptions& opt, const Eigen::VectorXd& areas, const CloudExtent& extent, int threads, int& k,
                const Neighbourhoods& table) {
  const Eigen::Matrix3Xd& points = tree.points();
  const int n = int(points.cols());
  k = std::min(opt.neighbours > 0 ? opt.neighbours : 24, n);
  if (opt.neighbours > 0) return fit_neighbours(points, table, k, threads);
  // A first fit of 24 neighbours measures the noise; a second one sized to it follows when it
  // differs by more than a third. The noise is a median over the points, so on large clouds the
  // first fit of every stride-th point (about kNoiseSample of them, spread over the whole surface
  // by the spatial order) measures it, and the whole first fit is made only when it is the answer.
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / kNoiseSample);
  Fits f = fit_neighbours(points, table, k, threads, stride);
  Eigen::VectorXd sampled_areas(f.variation.size());
  for (Eigen::Index j = 0; j < sampled_areas.size(); ++j) sampled_areas(j) = areas(j * stride);
  const double noise = position_noise_from_fits(f.variation, k, sampled_areas);
  const int k2 = std::min(neighbours_for_noise(noise, extent.area_per_point, extent.rms_radius, kTargetAngle), n);
  if (k2 <= k + k / 3) return stride == 1 ? f : fit_neighbours(points, table, k, threads);
  k = k2;
  // A depth camera's error is shared by neighbouring pixels, not the point's own (NormalOptions::
  // viewpoint): its balls are not taken again about the foot (0: no plane is that flat).
  return fits_of_about(tree, table, k2, threads, opt.viewpoint ? 0.0 : noise);
}

/// Points of a depth camera's cloud whose fits are compared with wider ones to measure its error
/// (medians; their relative standard error is then about 2 %).
constexpr Eigen::Index kCalibrationSample = 5000;
/// How many times the points of a fit its wider comparison holds (a disk 4 × as wide): its own
/// error is then small beside the fit's (1/256 of it under independent noise, about 1/16 under a
/// depth camera's), and its normal at the centre of a smooth surface is the surface's.
constexpr int kWiderFit = 16;

/// The normal at point i of the quadric height field z = f + d x + e y + a x² + b xy + c y² fitted
/// by least squares to the points within `radius`, in a frame whose z is `normal`: (−d, −e, 1)
/// normalised. Unlike a plane's, its tilt at i is unbiased on a curved surface also where the ball
/// is lopsided (a scan's edge, uneven density). Also the fit's RMS residual and its sagitta (the
/// height its curvature reaches over the ball's radius), input units. NaN when fewer than 12
/// points or a singular fit.
struct QuadricFit {
  Eigen::Vector3d normal = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double rms_residual = 0, sagitta = 0;
};
QuadricFit fit_quadric(const PointTree& tree, Eigen::Index i, const Eigen::Vector3d& normal, double radius, std::vector<Eigen::Index>& ball) {
  const Eigen::Matrix3Xd& p = tree.points();
  QuadricFit out;
  if (tree.within(p.col(i), radius, ball) < 12) return out;
  Eigen::Matrix3d frame;  // rows: tangent u, tangent v, normal
  frame.row(2) = normal.normalized().transpose();
  const Eigen::Vector3d t = std::abs(normal(0)) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  frame.row(0) = normal.cross(t).normalized().transpose();
  frame.row(1) = frame.row(2).cross(frame.row(0));
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  double zz = 0;
  const double s = 1 / radius;  // scaled to the ball: the normal equations stay well conditioned
  for (const Eigen::Index j : ball) {
    const Eigen::Vector3d d = frame * (p.col(j) - p.col(i)) * s;
    Eigen::Matrix<double, 6, 1> row;
    row << 1, d(0), d(1), d(0) * d(0), d(0) * d(1), d(1) * d(1);
    A.selfadjointView<Eigen::Lower>().rankUpdate(row);
    b += row * d(2);
    zz += d(2) * d(2);
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(A.selfadjointView<Eigen::Lower>());
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-10)) return out;
  const Eigen::Matrix<double, 6, 1> x = ldlt.solve(b);
  // Σ (z − rowᵀx)² = Σ z² − 2 xᵀb + xᵀA x = Σ z² − xᵀb at the solution.
  out.rms_residual = std::sqrt(std::max(0.0, zz - x.dot(b)) / double(ball.size())) * radius;
  // The quadric's height over the ball's rim: its largest curvature |κ| times radius² / 2.
  out.sagitta =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>((Eigen::Matrix2d() << 2 * x(3), x(4), x(4), 2 * x(5)).finished(), Eigen::EigenvaluesOnly)
          .eigenvalues()
          .cwiseAbs()
          .maxCoeff() /
      2 * radius;
  out.normal = frame.transpose() * Eigen::Vector3d(-x(1), -x(2), 1).normalized();
  return out;
}

/// A depth camera's error, measured on its cloud's flat regions: the points whose wider quadric fit
/// (kWiderFit × their k neighbours) bends by less than twice its residual over the ball and fits
/// within 3 × their own fit's residual (no crease, no feature inside). `normal_ratio` is the median
/// over them of θ² / σ²_k / (2 ln 2): θ the angle between the point's fit and the wider one, σ²_k
/// the model's variance (pca_normal_variance) and 2 ln 2 the median of χ²₂ (a tilt has two
/// tangent components); under independent noise it is 1. `position_noise` is the median RMS
/// residual of the wider fits: the surface's error at the scale of the normals' fits, where the
/// model sees only the neighbourhood's own thickness (on mOSD's Kinect tables 0.75 mm against
/// 1.7 mm about the table's plane). Measured on the tables: θ² matches the normals' error about
/// the plane to 6 % (ratio 7.0 at k = 24, 12.3 at k = 50; the truth 7.4 and 12.0). Fewer than 50
/// flat points: nothing measured (ratio 1, noise 0).
struct DepthNoise {
  double normal_ratio = 1, position_noise = 0;
};
DepthNoise measured_depth_noise(const PointTree& tree, const Neighbourhoods& table, const Fits& f, int k, int threads, double max_bend = 2) {
  const Eigen::Matrix3Xd& p = tree.points();
  const Eigen::Index n = p.cols(), stride = std::max<Eigen::Index>(1, n / kCalibrationSample);
  const Eigen::Index m = (n + stride - 1) / stride;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd ratio = Eigen::VectorXd::Constant(m, nan), residual = Eigen::VectorXd::Constant(m, nan);
#pragma omp parallel num_threads(threads)
  {
    std::vector<Eigen::Index> ball;
#pragma omp for schedule(static)
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Index i = j * stride;
      const int found = table.found(i, table.k);
      if (found < 3 || !f.normals.col(i).allFinite() || !(f.variance(i) > 0) || !(table.last_d2(i) > 0)) continue;
      const QuadricFit wide = fit_quadric(tree, i, f.normals.col(i), std::sqrt(double(table.last_d2(i)) * kWiderFit * k / found), ball);
      if (!wide.normal.allFinite() || !(wide.rms_residual < 3 * f.residual(i)) || !(wide.sagitta < max_bend * wide.rms_residual)) continue;
      const double theta = std::acos(std::min(1.0, std::abs(f.normals.col(i).dot(wide.normal))));
      ratio(j) = theta * theta / f.variance(i) / (2 * std::log(2.0));
      residual(j) = wide.rms_residual;
    }
  }
  if (ratio.array().isFinite().count() < 50) return {};
  return {median_of_finite(ratio), median_of_finite(residual)};
}

/// measured_depth_noise on the flat regions; when a cloud has too few (a can's side cut out of its
/// scene), on the regions its wider quadric fits still follow (bending by up to 8 × their residual:
/// the quadric carries the curvature, and a creased neighbourhood fails the residual test).
DepthNoise measured_depth_noise_anywhere(const PointTree& tree, const Neighbourhoods& table, const Fits& f, int k, int threads) {
  const DepthNoise flat = measured_depth_noise(tree, table, f, k, threads);
  return flat.position_noise > 0 ? flat : measured_depth_noise(tree, table, f, k, threads, 8);
}

}  // namespace

SurfaceSamples estimate_normals(const Eigen::Matrix3Xd& input, const NormalOptions& opt) {
  if (input.cols() < 3) return {};
  // Processed in spatial order (in_order); the per-point results go back to the input's order.
  const std::vector<Eigen::Index> order = spatial_order(input);
  const Eigen::Matrix3Xd points = in_order(input, order);
  const int threads = spatial::threads();
  const PointTree tree(points);
  // One search of 24 neighbours (or the fixed k) serves the spacing and the first fit.
  const Neighbourhoods table = neighbourhoods(tree, std::max(9, opt.neighbours > 0 ? opt.neighbours : 24), threads);
  Eigen::VectorXd areas, spacing;
  Eigen::Matrix3Xd neighbour_mean;
  spacing_areas(points, table, areas, spacing, neighbour_mean);
  int k = 0;
  const CloudExtent extent = opt.neighbours > 0 ? CloudExtent{} : extent_of(points, areas);  // only a chosen k needs it
  Fits f = sized_fits(tree, opt, areas, extent, threads, k, table);
  DepthNoise depth;
  if (opt.viewpoint) {
    depth = measured_depth_noise_anywhere(tree, table, f, k, threads);
    // A depth camera's normals' error falls about as 1/k where independent noise's falls as
    // 1/k² (mOSD's tables: variance 0.021, 0.011, 0.0049, 0.0019, 0.00076 at k = 24, 50, 100,
    // 200, 400). So when k is the cloud's to choose, the fits grow by the measured variance over
    // the target's, within the same cap, and the error is measured again.
    if (opt.neighbours == 0) {
      const double measured = depth.normal_ratio * median_of_finite(f.variance);
      const int most = std::min(extent.largest_neighbourhood(), int(points.cols()));
      const int k2 = std::min(most, int(std::ceil(k * measured / (kDepthTargetAngle * kDepthTargetAngle))));
      if (k2 > k + k / 3) {
        f = fits_of_about(tree, table, k2, threads, 0.0), k = k2;
        depth = measured_depth_noise_anywhere(tree, table, f, k, threads);
      }
    }
    depth.normal_ratio = std::max(1.0, depth.normal_ratio);  // never below the model
    f.variance *= depth.normal_ratio;
    for (Eigen::Index i = 0; i < f.normals.cols(); ++i)  // facing the camera
      if (f.normals.col(i).dot(*opt.viewpoint - points.col(i)) < 0) f.normals.col(i) *= -1;
  }
  const auto back = [&](const auto& x) { return to_input_order(x, order); };
  SurfaceSamples out = weigh_estimated_normals(input, back(f.normals), back(f.variation), back(f.variance), back(f.residual), k, back(areas),
                                               back(spacing), back(neighbour_mean));
  out.structured_noise = depth.normal_ratio;
  out.position_noise = std::max(out.position_noise, depth.position_noise);
  return out;
}

SurfaceSamples with_given_normals(const Eigen::Matrix3Xd& input, const Eigen::Matrix3Xd& given) {
  const Eigen::Index n = input.cols();
  if (n == 0) return {};
  const std::vector<Eigen::Index> order = spatial_order(input);
  const Eigen::Matrix3Xd points = in_order(input, order), normals = in_order(given, order);
  const int threads = spatial::threads();
  const PointTree tree(points);
  const Neighbourhoods table = neighbourhoods(tree, 24, threads);
  Eigen::VectorXd areas, spacing;
  Eigen::Matrix3Xd neighbour_mean;
  spacing_areas(points, table, areas, spacing, neighbour_mean);
  Eigen::Matrix3Xd unit(3, n);
  std::vector<bool> valid(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double len = normals.col(i).norm();
    valid[std::size_t(i)] = std::isfinite(len) && len > 1e-12;
    unit.col(i) = valid[std::size_t(i)] ? Eigen::Vector3d(normals.col(i) / len) : Eigen::Vector3d::Zero();
  }
  // Angle of each normal to its neighbours' (orientation ignored), median over 10 neighbours, and
  // the neighbours' median offset from its tangent plane.
  const int k = std::min(11, table.k);
  std::vector<double> angle(static_cast<std::size_t>(n), 0.0), offset(static_cast<std::size_t>(n), 0.0);
#pragma omp parallel num_threads(threads)
  {
    std::vector<double> a, off;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!valid[std::size_t(i)]) continue;
      a.clear(), off.clear();
      const int found = table.found(i, k);
      for (int j = 1; j < found; ++j) {
        const Eigen::Index nb = table.index(j, i);
        off.push_back(std::abs(unit.col(i).dot(points.col(nb) - points.col(i))));
        if (valid[std::size_t(nb)]) a.push_back(std::acos(std::min(1.0, std::abs(unit.col(i).dot(unit.col(nb))))));
      }
      angle[std::size_t(i)] = median(a);
      offset[std::size_t(i)] = median(off);
    }
  }
  int kp = 0;
  Fits f = sized_fits(tree, NormalOptions{}, areas, extent_of(points, areas), threads, kp, table);
  // Back to the input's order (the work above ran in spatial order, as in estimate_normals).
  unit = to_input_order(unit, order), valid = to_input_order(valid, order), angle = to_input_order(angle, order);
  offset = to_input_order(offset, order), areas = to_input_order(areas, order);
  f.normals = to_input_order(f.normals, order), f.variance = to_input_order(f.variance, order);
  SurfaceSamples out = weigh_given_normals(input, unit, valid, angle, offset, areas);
  // Neighbours' normals share the errors of whatever smoothed them (a scanner's or an exporter's own
  // PCA), so their agreement understates the noise. Our PCA of the positions is a second opinion with
  // a known variance σ²_pca: the given normals' difference from it has per-direction variance
  // σ²_diff = E[θ²] / 2, which is σ²_given + σ²_pca when the two errors are independent and
  // σ²_pca − σ²_given when the given normals come from a wider fit of the same points; so
  // |σ²_diff − σ²_pca| is right in both cases, and 0 for exact normals. Both are means under the
  // weights the analysis gives the samples (stray points and flipped normals weigh little there),
  // and the noise is the larger of this and the neighbours' estimate.
  double diff = 0, pca = 0, w = 0;
  for (Eigen::Index i = 0, m = 0; i < n; ++i) {
    if (!valid[std::size_t(i)]) continue;
    const double a = out.areas(m++);
    if (!f.normals.col(i).allFinite() || !std::isfinite(f.variance(i))) continue;
    const double th = std::acos(std::min(1.0, std::abs(unit.col(i).dot(f.normals.col(i)))));
    diff += a * th * th / 2, pca += a * f.variance(i), w += a;
  }
  if (w > 0) {
    const double consistency = std::abs(diff - pca) / w;
    for (Eigen::Index i = 0; i < out.normal_variance.size(); ++i) out.normal_variance(i) = std::max(out.normal_variance(i), consistency);
  }
  return out;
}

Eigen::MatrixXi nearest_neighbours(const Eigen::Matrix3Xd& points, int k) {
  const Eigen::Index n = points.cols();
  Eigen::MatrixXi out = Eigen::MatrixXi::Constant(k, n, -1);
  if (n < 2 || k < 1) return out;
  // The normals' blocked search (neighbourhoods), in spatial order, with one more neighbour for
  // the point itself; the columns and indices go back to the input's order.
  const std::vector<Eigen::Index> order = spatial_order(points);
  const PointTree tree(in_order(points, order));
  const Neighbourhoods table = neighbourhoods(tree, k + 1, spatial::threads());
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index i = order[std::size_t(j)];
    int c = 0;
    for (int m = 0; m < table.k && c < k; ++m)
      if (const int q = table.index(m, j); q >= 0 && q != j) out(c++, i) = int(order[std::size_t(q)]);
  }
  return out;
}

}  // namespace reuleaux::spatial
