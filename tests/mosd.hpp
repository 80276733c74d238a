// The real Kinect scenes of mOSD (tests/data/third_party/pcl-data/mOSD) for the tests: the labelled
// points (table 1–9, objects 10 k … 10 k + 9), and the table's normal from a PCA plane fit of its
// points, a truth independent of the engine.
#pragma once

#include <reuleaux/io/formats.hpp>

#include "support.hpp"

#include <Eigen/Eigenvalues>

#include <filesystem>
#include <string>
#include <vector>

namespace reuleaux::test {

struct MosdScene {
  Eigen::Matrix3Xd points;  ///< every finite labelled point
  std::vector<int> labels;  ///< one per point
  Eigen::Vector3d table_normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  ///< the PCD's VIEWPOINT (the camera)

  /// The points labelled `label`.
  Eigen::Matrix3Xd points_of(int label) const {
    std::vector<Eigen::Index> keep;
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i] == label) keep.push_back(Eigen::Index(i));
    Eigen::Matrix3Xd out(3, Eigen::Index(keep.size()));
    for (std::size_t k = 0; k < keep.size(); ++k) out.col(Eigen::Index(k)) = points.col(keep[k]);
    return out;
  }
};

inline MosdScene mosd_scene(const std::string& scene) {
  const std::filesystem::path file = std::filesystem::path(REULEAUX_SOURCE_DIR) / "tests/data/third_party/pcl-data/mOSD" / scene;
  const io::RawGeometry raw = io::read_pcd(slurp(file));
  MosdScene out;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < raw.vertices.cols() && raw.labels.size() == raw.vertices.cols(); ++i)
    if (raw.vertices.col(i).allFinite() && raw.labels(i) > 0) keep.push_back(i);
  out.points.resize(3, Eigen::Index(keep.size()));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double n = 0;
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const Eigen::Vector3d p = raw.vertices.col(keep[k]);
    out.points.col(Eigen::Index(k)) = p;
    out.labels.push_back(int(raw.labels(keep[k])));
    if (out.labels.back() < 10) mean += p, scatter += p * p.transpose(), ++n;
  }
  if (n > 0) {
    mean /= n;
    out.table_normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter / n - mean * mean.transpose()).eigenvectors().col(0);
  }
  out.viewpoint = raw.viewpoint.value_or(Eigen::Vector3d::Zero());
  return out;
}

}  // namespace reuleaux::test
