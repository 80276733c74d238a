// Tessellation of parametric patches, shared by the single shapes and the composite parts.
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <functional>

namespace reuleaux::shapes::detail {

using Vec3 = Eigen::Vector3d;
using Param = std::function<Vec3(double, double)>;

/// A grid-tessellated parametric patch over [u0,u1]×[v0,v1]. `periodic_v` shares the seam
/// vertices. Normals are the exact cross product of the partial derivatives (central differences
/// of the parametrisation, error ~1e-10 of the size), oriented by `flip`.
void add_patch(TriangleMesh& m, const Param& f, double u0, double u1, int nu, double v0, double v1, int nv, bool periodic_v, bool flip = false);

/// Winds every face away from the origin (for a mesh star-shaped about it).
void wind_away_from_origin(TriangleMesh& m);

/// (r cos φ, r sin φ, z).
Vec3 cyl(double r, double phi, double z);

/// A closed non-circular profile (a rounded triangle-ish curve) at parameter t ∈ [0, 2π), z = 0.
Vec3 profile(double t);

}  // namespace reuleaux::shapes::detail
