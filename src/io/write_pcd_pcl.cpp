// The PCL adapter: the PCD writer.
#include <reuleaux/io/write.hpp>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

namespace reuleaux::io {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr to_pcl(const Eigen::Matrix3Xd& pts) {
  Cloud::Ptr c(new Cloud);
  c->resize(std::size_t(pts.cols()));
  for (Eigen::Index i = 0; i < pts.cols(); ++i) (*c)[std::size_t(i)] = pcl::PointXYZ(float(pts(0, i)), float(pts(1, i)), float(pts(2, i)));
  return c;
}

}  // namespace

void write_pcd(const std::string& path, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals, const std::string& encoding) {
  pcl::PCDWriter writer;
  int rc = 0;
  auto write = [&](const auto& cloud) {
    if (encoding == "ascii")
      rc = writer.writeASCII(path, cloud);
    else if (encoding == "binary")
      rc = writer.writeBinary(path, cloud);
    else if (encoding == "binary_compressed")
      rc = writer.writeBinaryCompressed(path, cloud);
    else
      throw std::invalid_argument("unknown PCD encoding '" + encoding + "'");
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
