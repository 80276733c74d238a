// PCL's CovarianceSampling (Gelfand, Ikemoto, Rusinkiewicz & Levoy 2003, "Geometrically stable
// sampling for the ICP algorithm") as the independent registration test of the visibility tests and
// evaluation. Its heavy headers stay in this file.
#include "peer_covariance.hpp"

#include <pcl/filters/covariance_sampling.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <limits>

namespace reuleaux::peers {

double pcl_condition_number(const SurfaceSamples& s) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    cloud->push_back(pcl::PointXYZ(float(s.points(0, i)), float(s.points(1, i)), float(s.points(2, i))));
    normals->push_back(pcl::Normal(float(s.normals(0, i)), float(s.normals(1, i)), float(s.normals(2, i))));
  }
  pcl::CovarianceSampling<pcl::PointXYZ, pcl::Normal> cs;
  cs.setInputCloud(cloud);
  cs.setNormals(normals);
  // PCL divides by the smallest eigenvalue as computed: a singular covariance comes out as ±1e15…1e30.
  const double c = cs.computeConditionNumber();
  return c > 0 ? c : std::numeric_limits<double>::infinity();
}

double rank_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> order(v.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) r[order[k]] = double(k);
    return r;
  };
  const std::vector<double> a = ranks(x), b = ranks(y);
  const double n = double(a.size());
  double d2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d2 += (a[i] - b[i]) * (a[i] - b[i]);
  return 1 - 6 * d2 / (n * (n * n - 1));
}

}  // namespace reuleaux::peers
