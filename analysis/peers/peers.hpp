// The peers a user would otherwise pick, behind a header in Eigen types (their heavy headers
// stay in peers_pcl.cpp and peers_cgal.cpp): which primitive each finds in a cloud with normals.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <string>
#include <vector>

namespace reuleaux::peers {

struct Primitive {
  std::string type = "none";                        ///< plane, sphere, cylinder, cone, torus, none
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();   ///< cylinder, cone, torus axis; plane normal
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< a point of the axis, the sphere's or torus's centre, the cone's apex
  double radius = 0;
  double inlier_share = 0;  ///< share of the points the primitive explains
  double ms = 0;
};

/// PCL SACSegmentationFromNormals, one run per model of `models` (of plane, sphere, cylinder,
/// cone: PCL's normal plane, normal sphere, cylinder and cone), RANSAC with 1000 iterations,
/// distance threshold 1 % of the bounding-box diagonal (CGAL's default) and normal weight 0.1; the
/// model with the most inliers is the answer.
Primitive pcl_sac(const SurfaceSamples& s, const std::vector<std::string>& models = {"plane", "sphere", "cylinder", "cone"});

/// CGAL Efficient RANSAC (Schnabel et al.) with plane, sphere, cylinder, cone and torus
/// factories and CGAL's documented defaults (ε = 1 % of the diagonal, normal threshold 0.9,
/// min points 1 %); the shape with the most assigned points is the answer.
Primitive cgal_ransac(const SurfaceSamples& s);

/// CGAL's own normals for its RANSAC: pca_estimate_normals of the k nearest points (sequential,
/// unoriented, as Efficient RANSAC accepts them), every area 1.
SurfaceSamples cgal_pca_normals(const Eigen::Matrix3Xd& points, int k = 24);

/// CGAL Efficient RANSAC as a segmentation: every shape it detects, with `labels` the shape of
/// each sample (−1 unassigned). Same factories and defaults as cgal_ransac.
std::vector<Primitive> cgal_ransac_segments(const SurfaceSamples& s, std::vector<int>& labels);

/// CGAL region growing (Shape_detection::Region_growing on a point set, k = 12 neighbours,
/// distance 1 % of the diagonal, angle 25°, CGAL's documented defaults), one type per run as
/// CGAL offers it: planes first, then cylinders and then spheres on the points left. Parameters
/// are not exposed by CGAL 5.5's region types, so only `type` is set.
std::vector<Primitive> cgal_region_growing_segments(const SurfaceSamples& s, std::vector<int>& labels);

/// OpenCASCADE's STEP reader alone, as a CAD tool or script would use it: STEPControl_Reader's
/// ReadFile and TransferRoots, and optionally BRepMesh_IncrementalMesh at `deflection` (> 0).
/// Returns the milliseconds taken; NaN when the file cannot be read.
double occt_read_step_ms(const std::string& path, double deflection = 0);

/// GraspIt!'s grasp quality "epsilon": the convex hull of the wrenches (columns of a 6 × k
/// matrix, column-major) by qhull, ε = the least distance from the origin to a facet, negative
/// when the origin is outside. Returns NaN when qhull fails (e.g. a flat hull).
double qhull_epsilon(const double* wrenches, int count);

}  // namespace reuleaux::peers
