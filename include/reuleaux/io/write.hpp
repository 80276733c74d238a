// Writers for the formats Reuleaux reads, used by the sample-part generator and the tests.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <string>

namespace reuleaux::io {

void write_stl_binary(const std::string& path, const TriangleMesh& mesh);
void write_stl_ascii(const std::string& path, const TriangleMesh& mesh);
void write_obj(const std::string& path, const TriangleMesh& mesh);
void write_off(const std::string& path, const TriangleMesh& mesh);
void write_ply_mesh(const std::string& path, const TriangleMesh& mesh, bool binary);
/// Point clouds; normals are written when `with_normals`.
void write_ply_cloud(const std::string& path, const SurfaceSamples& s, bool with_normals, bool binary);
void write_xyz(const std::string& path, const SurfaceSamples& s, bool with_normals);
/// Writes a PCD with PCL's writer (write_pcd_pcl.cpp): "ascii", "binary" or "binary_compressed";
/// normals when given.
void write_pcd(const std::string& path, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals, const std::string& encoding);
void write_pcd_ascii(const std::string& path, const SurfaceSamples& s, bool with_normals);

}  // namespace reuleaux::io
