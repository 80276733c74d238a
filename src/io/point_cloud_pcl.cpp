// The PCL adapter: NormalEstimationOMP, k-d tree queries, the PCD writer.
#include <reuleaux/io/point_cloud.hpp>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/console/print.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <thread>

namespace reuleaux::io {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr to_pcl(const Eigen::Matrix3Xd& pts) {
  Cloud::Ptr c(new Cloud);
  c->resize(std::size_t(pts.cols()));
  for (Eigen::Index i = 0; i < pts.cols(); ++i)
    (*c)[std::size_t(i)] = pcl::PointXYZ(float(pts(0, i)), float(pts(1, i)), float(pts(2, i)));
  return c;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Variance (rad², per tangent direction) of a PCA normal fitted to k points whose surface
/// variation is c = λ₀ / (λ₀ + λ₁ + λ₂): first-order perturbation of the eigenvector,
/// λ₀ λₜ / (k (λₜ − λ₀)²) with λₜ = (λ₁ + λ₂)/2, i.e. 2c(1 − c) / (k (1 − 3c)²). It reduces to
/// the least-squares slope variance λ₀ / (k λₜ) for thin neighbourhoods, and grows as the
/// neighbourhood turns isotropic (c → 1/3, no surface left), where the slope formula
/// underestimates the error by 2× and more (measured on noisy planes and spheres).
double normal_variance(double c, int k) {
  c = std::min(c, 0.3);
  return 2 * c * (1 - c) / (k * (1 - 3 * c) * (1 - 3 * c));
}

/// RMS position noise of a cloud from its PCA fits: λ₀ = c (λ₀ + λ₁ + λ₂), the total being about
/// r²/2 = k a / 2π for a disk of k samples of area a each; the median over the points.
double position_noise(const pcl::PointCloud<pcl::Normal>& normals, int k, const Eigen::VectorXd& areas) {
  std::vector<double> sig2;
  sig2.reserve(normals.size());
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (std::isfinite(normals[i].curvature)) sig2.push_back(normals[i].curvature * k * areas(Eigen::Index(i)) / (2 * M_PI));
  return std::sqrt(std::max(0.0, median(sig2)));
}

/// Tukey's biweight of r relative to the cut-off: 1 at 0, 0 beyond.
double biweight(double r) { return r >= 1 ? 0.0 : (1 - r * r) * (1 - r * r); }

/// Area per point from the distance to the 8th neighbour, and that distance (threads share the
/// read-only tree).
void spacing_areas(const pcl::search::KdTree<pcl::PointXYZ>& tree, const Cloud& cloud, Eigen::VectorXd& areas,
                   Eigen::VectorXd& spacing, Eigen::Matrix3Xd* neighbour_mean = nullptr) {
  const int k = std::min<int>(9, int(cloud.size()));
  const auto n = std::int64_t(cloud.size());
  areas.resize(n);
  spacing.resize(n);
  if (neighbour_mean) neighbour_mean->resize(3, n);
#pragma omp parallel
  {
    std::vector<int> idx(static_cast<std::size_t>(k));
    std::vector<float> d2(static_cast<std::size_t>(k));
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      const int found = tree.nearestKSearch(cloud[std::size_t(i)], k, idx, d2);
      const double r2 = found > 1 ? double(d2[std::size_t(found - 1)]) : 0.0;
      areas(i) = M_PI * r2 / std::max(1, found - 1);
      spacing(i) = std::sqrt(r2 / std::max(1, found - 1));
      if (neighbour_mean) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (int j = 1; j < found; ++j) c += cloud[std::size_t(idx[std::size_t(j)])].getVector3fMap().cast<double>();
        neighbour_mean->col(i) = found > 1 ? Eigen::Vector3d(c / (found - 1)) : cloud[std::size_t(i)].getVector3fMap().cast<double>();
      }
    }
  }
  // Duplicate points (r = 0) would get no weight: give them the median.
  std::vector<double> a(areas.data(), areas.data() + areas.size());
  const double med = median(a);
  for (Eigen::Index i = 0; i < areas.size(); ++i)
    if (!(areas(i) > 0)) areas(i) = med > 0 ? med : 1.0;
}

}  // namespace

SurfaceSamples estimate_normals(const Eigen::Matrix3Xd& points, const NormalOptions& opt) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  SurfaceSamples out;
  if (points.cols() < 3) return out;
  const Cloud::Ptr cloud = to_pcl(points);
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  const unsigned threads = opt.threads > 0 ? unsigned(opt.threads) : std::max(1u, std::thread::hardware_concurrency());
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(threads);
  ne.setInputCloud(cloud);
  ne.setSearchMethod(tree);
  pcl::PointCloud<pcl::Normal> normals;

  Eigen::VectorXd areas, spacing;
  Eigen::Matrix3Xd neighbour_mean;
  spacing_areas(*tree, *cloud, areas, spacing, &neighbour_mean);  // the same tree serves the normals

  const int n = int(points.cols());
  int k = opt.neighbours > 0 ? opt.neighbours : 24;
  k = std::min(k, n - 1);
  ne.setKSearch(k);
  ne.compute(normals);
  if (opt.neighbours <= 0) {
    // k = sqrt(4πρ) σ_p / σ_n for the target σ_n, ρ = 1 / (area per point); see the header.
    const double sigma_p = position_noise(normals, k, areas);
    const double area_per_point = median(std::vector<double>(areas.data(), areas.data() + areas.size()));
    const double target = 0.03;
    const Eigen::Vector3d mean = points.rowwise().mean();  // evaluated once, not per column
    const double rms = std::sqrt((points.colwise() - mean).colwise().squaredNorm().mean());
    const double k_cap = M_PI * std::pow(0.2 * rms, 2) / area_per_point;
    int k2 = int(std::ceil(std::sqrt(4 * M_PI / area_per_point) * sigma_p / target));
    k2 = std::clamp(k2, 16, std::clamp(int(k_cap), 16, 500));
    k2 = std::min(k2, n - 1);
    if (k2 > k + k / 3) {
      k = k2;
      ne.setKSearch(k);
      ne.compute(normals);
    }
  }

  std::vector<double> curv;
  for (const auto& nn : normals)
    if (std::isfinite(nn.curvature)) curv.push_back(nn.curvature);
  out.position_noise = position_noise(normals, k, areas);
  const double med_c = median(curv);
  const double cut = 4 * med_c + 1e-6;  // biweight: half weight at 2.2× the median, none at 4×
  // Stray points: a point far off the plane of its nearest neighbours is not on the surface,
  // whatever normal its (mostly surface) neighbourhood gives it.
  // Points in empty space are stray too: their 8 neighbours are much farther than the cloud's
  // typical spacing (and their area weight π r₈²/8 would otherwise magnify them).
  const double med_spacing = median(std::vector<double>(spacing.data(), spacing.data() + spacing.size()));
  const double off_cut = std::max(6 * out.position_noise, 0.5 * med_spacing);
  const double sparse_cut = 8 * med_spacing;
  out.points.resize(3, n);
  out.normals.resize(3, n);
  out.areas.resize(n);
  out.normal_variance.resize(n);
  Eigen::Index m = 0;
  for (int i = 0; i < n; ++i) {
    const auto& nn = normals[std::size_t(i)];
    const Eigen::Vector3d v(nn.normal_x, nn.normal_y, nn.normal_z);
    if (!v.allFinite() || v.norm() < 0.5 || !std::isfinite(nn.curvature)) continue;
    const double c = std::min<double>(nn.curvature, 0.3);
    const double off = std::abs(v.normalized().dot(points.col(i) - neighbour_mean.col(i)));
    out.points.col(m) = points.col(i);
    out.normals.col(m) = v.normalized();
    out.areas(m) = areas(i) * biweight(c / cut) * biweight(off / (off_cut + 1e-300)) * biweight(spacing(i) / (sparse_cut + 1e-300));
    out.normal_variance(m) = normal_variance(c, k);
    ++m;
  }
  out.truncate(m);
  return out;
}

SurfaceSamples with_given_normals(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals) {
  SurfaceSamples out;
  const Eigen::Index n = points.cols();
  if (n == 0) return out;
  const Cloud::Ptr cloud = to_pcl(points);
  pcl::search::KdTree<pcl::PointXYZ> flann;
  flann.setInputCloud(cloud);
  Eigen::VectorXd areas, spacing;
  spacing_areas(flann, *cloud, areas, spacing);
  // Angle of each normal to its neighbours' (orientation ignored), median over 10 neighbours.
  const int k = int(std::min<Eigen::Index>(11, n));
  std::vector<int> idx(static_cast<std::size_t>(k));
  std::vector<float> d2(static_cast<std::size_t>(k));
  std::vector<double> angle(static_cast<std::size_t>(n), 0.0), offset(static_cast<std::size_t>(n), 0.0);
  Eigen::Matrix3Xd unit(3, n);
  std::vector<bool> valid(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double len = normals.col(i).norm();
    valid[std::size_t(i)] = std::isfinite(len) && len > 1e-12;
    unit.col(i) = valid[std::size_t(i)] ? Eigen::Vector3d(normals.col(i) / len) : Eigen::Vector3d::Zero();
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!valid[std::size_t(i)]) continue;
    const int found = flann.nearestKSearch((*cloud)[std::size_t(i)], k, idx, d2);
    std::vector<double> a, off;
    for (int j = 1; j < found; ++j) {
      const Eigen::Index nb = idx[std::size_t(j)];
      off.push_back(std::abs(unit.col(i).dot(points.col(nb) - points.col(i))));
      if (valid[std::size_t(nb)]) a.push_back(std::acos(std::min(1.0, std::abs(unit.col(i).dot(unit.col(nb))))));
    }
    angle[std::size_t(i)] = median(a);
    offset[std::size_t(i)] = median(off);
  }
  std::vector<double> valid_angles;
  for (Eigen::Index i = 0; i < n; ++i)
    if (valid[std::size_t(i)]) valid_angles.push_back(angle[std::size_t(i)]);
  const double med_angle = median(valid_angles);
  const double cut = 6 * med_angle + 0.3;  // rad: creases of real parts stay in
  // Noise of the given normals: with independent errors of σ per tangent direction, the angle
  // between two neighbours' normals is Rayleigh with scale σ√2, median 1.665 σ. (Curvature adds
  // spacing / radius, so this errs on the high side for coarse clouds of curved parts.)
  const double sigma_n = med_angle / 1.665;
  // Noise of the positions: the offset of a neighbour from a point's tangent plane has the
  // spread of a difference of two noisy positions, median 0.954 σ.
  std::vector<double> valid_offsets;
  for (Eigen::Index i = 0; i < n; ++i)
    if (valid[std::size_t(i)]) valid_offsets.push_back(offset[std::size_t(i)]);
  out.position_noise = median(valid_offsets) / 0.954;
  out.points.resize(3, n);
  out.normals.resize(3, n);
  out.areas.resize(n);
  out.normal_variance = Eigen::VectorXd::Constant(n, sigma_n * sigma_n);
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!valid[std::size_t(i)]) continue;
    out.points.col(m) = points.col(i);
    out.normals.col(m) = unit.col(i);
    out.areas(m) = areas(i) * biweight(angle[std::size_t(i)] / cut);
    ++m;
  }
  out.truncate(m);
  return out;
}

void write_pcd(const std::string& path, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals,
               const std::string& encoding) {
  pcl::PCDWriter writer;
  int rc = 0;
  auto write = [&](const auto& cloud) {
    if (encoding == "ascii") rc = writer.writeASCII(path, cloud);
    else if (encoding == "binary") rc = writer.writeBinary(path, cloud);
    else if (encoding == "binary_compressed") rc = writer.writeBinaryCompressed(path, cloud);
    else throw std::invalid_argument("unknown PCD encoding '" + encoding + "'");
  };
  if (normals.cols() == points.cols() && points.cols() > 0) {
    pcl::PointCloud<pcl::PointNormal> c;
    c.resize(std::size_t(points.cols()));
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      auto& p = c[std::size_t(i)];
      p.x = float(points(0, i)), p.y = float(points(1, i)), p.z = float(points(2, i));
      p.normal_x = float(normals(0, i)), p.normal_y = float(normals(1, i)), p.normal_z = float(normals(2, i));
    }
    write(c);
  } else {
    write(*to_pcl(points));
  }
  if (rc != 0) throw std::runtime_error(path + ": PCL could not write the PCD");
}

SurfaceDistance sample_distance(const SurfaceSamples& samples) {
  auto cloud = to_pcl(samples.points);
  auto tree = std::make_shared<pcl::KdTreeFLANN<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  auto pts = std::make_shared<Eigen::Matrix3Xd>(samples.points);
  auto nrm = std::make_shared<Eigen::Matrix3Xd>(samples.normals);
  // Radius of each sample's share of the surface: sqrt(a / π).
  auto reach = std::make_shared<Eigen::VectorXd>((samples.areas / M_PI).cwiseSqrt());
  return [tree, pts, nrm, reach](const Eigen::Matrix3Xd& q) {
    Eigen::VectorXd d(q.cols());
    std::vector<int> idx(1);
    std::vector<float> d2(1);
    for (Eigen::Index i = 0; i < q.cols(); ++i) {
      const pcl::PointXYZ p(float(q(0, i)), float(q(1, i)), float(q(2, i)));
      // A query moved out of single precision (by a wild twist) is nowhere near the surface, and
      // FLANN asserts on non-finite queries.
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || tree->nearestKSearch(p, 1, idx, d2) < 1) {
        d(i) = std::numeric_limits<double>::infinity();
        continue;
      }
      const Eigen::Index j = idx[0];
      const Eigen::Vector3d r = q.col(i) - pts->col(j);
      const double normal = nrm->col(j).dot(r);
      const double tangent = (r - normal * nrm->col(j)).norm();
      const double beyond = std::max(0.0, tangent - 2 * (*reach)(j));
      d(i) = std::sqrt(normal * normal + beyond * beyond);
    }
    return d;
  };
}

}  // namespace reuleaux::io
