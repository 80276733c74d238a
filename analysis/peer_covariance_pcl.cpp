// PCL's CovarianceSampling (Gelfand, Ikemoto, Rusinkiewicz & Levoy 2003, "Geometrically stable
// sampling for the ICP algorithm") as the independent registration test of the visibility tests and
// evaluation. Its heavy headers stay in this file.
#include "peer_covariance.hpp"

#include <pcl/filters/covariance_sampling.h>
#include <pcl/point_types.h>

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

}  // namespace reuleaux::peers
