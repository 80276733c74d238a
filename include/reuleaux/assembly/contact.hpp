// Contact between two triangle meshes through CGAL's AABB tree and inside test (only
// src/assembly/contact_cgal.cpp includes CGAL): which samples of one part touch the other, and whether
// moved points penetrate a closed part.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <functional>
#include <vector>

namespace reuleaux::assembly {

/// The quadrature samples of `mesh` (outward normals) that lie within `distance` of `other`'s
/// surface and face it: the outward normal of the nearest face of `other` points back at them
/// (n · n_other < −cos 60°). Those are where the parts touch. Faces whose box, grown by
/// `distance`, meets no face of `other` are passed over whole.
/// `gaps`, when given, receives each kept sample's distance to `other` (input units).
SurfaceSamples touching_samples(const TriangleMesh& mesh, const TriangleMesh& other, double distance, Eigen::VectorXd* gaps = nullptr);

/// For a closed mesh: how deep each query lies inside it (0 outside or on it; input units).
/// Empty when the mesh is not closed (no inside to speak of).
std::function<Eigen::VectorXd(const Eigen::Matrix3Xd&)> penetration_depth(const TriangleMesh& closed);

}  // namespace reuleaux::assembly
