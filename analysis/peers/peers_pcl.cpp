#include "peers.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>

namespace reuleaux::peers {

Primitive pcl_sac(const SurfaceSamples& s, const std::vector<std::string>& models) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const auto t0 = std::chrono::steady_clock::now();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  cloud->resize(s.size());
  normals->resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto p = s.points.col(Eigen::Index(i));
    const auto n = s.normals.col(Eigen::Index(i));
    (*cloud)[i] = pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z()));
    (*normals)[i] = pcl::Normal(float(n.x()), float(n.y()), float(n.z()));
  }
  const double diag = (s.points.rowwise().maxCoeff() - s.points.rowwise().minCoeff()).norm();
  Primitive best;
  std::size_t best_count = 0;
  for (const auto& [model, name] : {std::pair{pcl::SACMODEL_NORMAL_PLANE, "plane"}, std::pair{pcl::SACMODEL_NORMAL_SPHERE, "sphere"},
                                    std::pair{pcl::SACMODEL_CYLINDER, "cylinder"}, std::pair{pcl::SACMODEL_CONE, "cone"}}) {
    if (std::find(models.begin(), models.end(), std::string(name)) == models.end()) continue;
    pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(model);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setNormalDistanceWeight(0.1);
    seg.setMaxIterations(1000);
    seg.setDistanceThreshold(0.01 * diag);
    seg.setRadiusLimits(0, diag);
    seg.setInputCloud(cloud);
    seg.setInputNormals(normals);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients c;
    try {
      seg.segment(inliers, c);
    } catch (const std::exception&) {
      continue;
    }
    if (inliers.indices.size() <= best_count || c.values.empty()) continue;
    best_count = inliers.indices.size();
    Primitive p;
    p.type = name;
    const auto& v = c.values;
    if (p.type == "plane" && v.size() >= 4) p.axis = Eigen::Vector3d(v[0], v[1], v[2]).normalized();
    if (p.type == "sphere" && v.size() >= 4) p.point = Eigen::Vector3d(v[0], v[1], v[2]), p.radius = v[3];
    if (p.type == "cylinder" && v.size() >= 7)
      p.point = Eigen::Vector3d(v[0], v[1], v[2]), p.axis = Eigen::Vector3d(v[3], v[4], v[5]).normalized(), p.radius = v[6];
    if (p.type == "cone" && v.size() >= 7)
      p.point = Eigen::Vector3d(v[0], v[1], v[2]), p.axis = Eigen::Vector3d(v[3], v[4], v[5]).normalized(), p.radius = v[6];
    best = p;
  }
  best.inlier_share = double(best_count) / double(std::max<std::size_t>(1, s.size()));
  best.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace reuleaux::peers
