// The PCL adapter: NormalEstimationOMP, k-d tree queries, the PCD writer.
#include <reuleaux/io/point_cloud.hpp>

#include <reuleaux/geometry/cloud_statistics.hpp>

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

/// Area per point from the distance to the 8th neighbour, and that distance (threads share the
/// read-only tree).
void spacing_areas(const pcl::search::KdTree<pcl::PointXYZ>& tree, const Cloud& cloud, Eigen::VectorXd& areas,
                   Eigen::VectorXd& spacing, Eigen::Matrix3Xd* neighbour_mean = nullptr) {
  const int k = std::min<int>(9, int(cloud.size()));
  const auto n = std::int64_t(cloud.size());
  Eigen::VectorXd r2(n);
  if (neighbour_mean) neighbour_mean->resize(3, n);
#pragma omp parallel
  {
    std::vector<int> idx(static_cast<std::size_t>(k));
    std::vector<float> d2(static_cast<std::size_t>(k));
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      const int found = tree.nearestKSearch(cloud[std::size_t(i)], k, idx, d2);
      // Scaled so that r2 / (k − 1) is the squared distance per neighbour found.
      r2(i) = found > 1 ? double(d2[std::size_t(found - 1)]) * (k - 1) / (found - 1) : 0.0;
      if (neighbour_mean) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (int j = 1; j < found; ++j) c += cloud[std::size_t(idx[std::size_t(j)])].getVector3fMap().cast<double>();
        neighbour_mean->col(i) = found > 1 ? Eigen::Vector3d(c / (found - 1)) : cloud[std::size_t(i)].getVector3fMap().cast<double>();
      }
    }
  }
  areas_from_spacing(r2, k - 1, areas, spacing);
}

}  // namespace

SurfaceSamples estimate_normals(const Eigen::Matrix3Xd& points, const NormalOptions& opt) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (points.cols() < 3) return {};
  const Cloud::Ptr cloud = to_pcl(points);
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  const unsigned threads = opt.threads > 0 ? unsigned(opt.threads) : std::max(1u, std::thread::hardware_concurrency());
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(threads);
  ne.setInputCloud(cloud);
  ne.setSearchMethod(tree);
  pcl::PointCloud<pcl::Normal> fits;

  Eigen::VectorXd areas, spacing;
  Eigen::Matrix3Xd neighbour_mean;
  spacing_areas(*tree, *cloud, areas, spacing, &neighbour_mean);  // the same tree serves the normals

  const int n = int(points.cols());
  auto variation = [&] {
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) c(i) = fits[std::size_t(i)].curvature;
    return c;
  };
  int k = std::min(opt.neighbours > 0 ? opt.neighbours : 24, n - 1);
  ne.setKSearch(k);
  ne.compute(fits);
  if (opt.neighbours <= 0) {
    // A first fit of 24 neighbours measures the noise; a second one sized to it follows when it
    // differs by more than a third.
    const Eigen::Vector3d mean = points.rowwise().mean();
    const double rms = std::sqrt((points.colwise() - mean).colwise().squaredNorm().mean());
    const double area_per_point = median(std::vector<double>(areas.data(), areas.data() + areas.size()));
    const int k2 = std::min(neighbours_for_noise(position_noise_from_fits(variation(), k, areas), area_per_point, rms, 0.03), n - 1);
    if (k2 > k + k / 3) {
      k = k2;
      ne.setKSearch(k);
      ne.compute(fits);
    }
  }
  Eigen::Matrix3Xd normals(3, n);
  for (int i = 0; i < n; ++i) normals.col(i) << fits[std::size_t(i)].normal_x, fits[std::size_t(i)].normal_y, fits[std::size_t(i)].normal_z;
  return weigh_estimated_normals(points, normals, variation(), k, areas, spacing, neighbour_mean);
}

SurfaceSamples with_given_normals(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals) {
  const Eigen::Index n = points.cols();
  if (n == 0) return {};
  const Cloud::Ptr cloud = to_pcl(points);
  pcl::search::KdTree<pcl::PointXYZ> flann;
  flann.setInputCloud(cloud);
  Eigen::VectorXd areas, spacing;
  spacing_areas(flann, *cloud, areas, spacing);
  // Angle of each normal to its neighbours' (orientation ignored), median over 10 neighbours,
  // and the neighbours' median offset from its tangent plane.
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
  return weigh_given_normals(points, unit, valid, angle, offset, areas);
}

Eigen::MatrixXi nearest_neighbours(const Eigen::Matrix3Xd& points, int k) {
  const auto n = std::int64_t(points.cols());
  Eigen::MatrixXi out = Eigen::MatrixXi::Constant(k, Eigen::Index(n), -1);
  if (n < 2 || k < 1) return out;
  const Cloud::Ptr cloud = to_pcl(points);
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
#pragma omp parallel
  {
    std::vector<int> idx(static_cast<std::size_t>(k + 1));
    std::vector<float> d2(static_cast<std::size_t>(k + 1));
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      const int found = tree.nearestKSearch((*cloud)[std::size_t(i)], k + 1, idx, d2);
      int c = 0;
      for (int j = 0; j < found && c < k; ++j)
        if (idx[std::size_t(j)] != int(i)) out(c++, Eigen::Index(i)) = idx[std::size_t(j)];
    }
  }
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

}  // namespace reuleaux::io
