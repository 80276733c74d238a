// The walk of a contact over the surface and the derivatives of its wrench: the parts of the
// refinement that do not need Ipopt.
#include <reuleaux/grasp/refine.hpp>

#include <Eigen/Cholesky>

#include <algorithm>

namespace reuleaux {

MovingContact moving_contact(const TriangleMesh& mesh, const SurfacePoint& s, double inward, double L, const Eigen::Vector3d& origin) {
  MovingContact mc;
  mc.contact = contact_at(mesh, s, inward);
  const auto f = s.face;
  const Eigen::Vector3d v0 = mesh.vertices.col(mesh.faces(0, f));
  mc.dpoint << mesh.vertices.col(mesh.faces(1, f)) - v0, mesh.vertices.col(mesh.faces(2, f)) - v0;
  Eigen::Matrix<double, 3, 2> dn = Eigen::Matrix<double, 3, 2>::Zero();
  if (mesh.smooth()) {
    const Eigen::Vector3d m = blended_corner_normal(mesh, s);
    const double len = m.norm();
    if (len > 1e-12) {
      const Eigen::Vector3d& n = mc.contact.normal;  // = σ m / |m|
      Eigen::Matrix<double, 3, 2> dm;
      dm << mesh.corner_normals.col(3 * f + 1) - mesh.corner_normals.col(3 * f), mesh.corner_normals.col(3 * f + 2) - mesh.corner_normals.col(3 * f);
      const double sigma = n.dot(m) >= 0 ? 1 : -1;
      dn = sigma * (Eigen::Matrix3d::Identity() - n * n.transpose()) * dm / len;
    }
  }
  const Eigen::Vector3d r = mc.contact.point - origin;
  mc.wrench << r.cross(mc.contact.normal) / L, mc.contact.normal;
  for (int j = 0; j < 2; ++j) mc.dwrench.col(j) << (mc.dpoint.col(j).cross(mc.contact.normal) + r.cross(dn.col(j))) / L, dn.col(j);
  return mc;
}

SurfacePoint locate(const TriangleMesh& mesh, Eigen::Index f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v0 = mesh.vertices.col(mesh.faces(0, f));
  Eigen::Matrix<double, 3, 2> E;
  E << mesh.vertices.col(mesh.faces(1, f)) - v0, mesh.vertices.col(mesh.faces(2, f)) - v0;
  const Eigen::Vector2d b = (E.transpose() * E).ldlt().solve(E.transpose() * (p - v0));
  return {f, b(0), b(1)};
}

bool continues_smoothly(const TriangleMesh& mesh, Eigen::Index f, Eigen::Index g, int slot) {
  for (int e = 0; e < 2; ++e) {
    const Eigen::Vector3d v = mesh.vertices.col(mesh.faces((slot + e) % 3, f));
    if ((normal_at(mesh, locate(mesh, f, v)) - normal_at(mesh, locate(mesh, g, v))).norm() > 1e-6) return false;
  }
  return true;
}

bool cross_smooth_edge(const TriangleMesh& mesh, const Eigen::Matrix3Xi& neighbours, const std::vector<bool>& excluded, SurfacePoint& s) {
  const double b0 = 1 - s.b1 - s.b2;
  const int slot = s.b2 < 1e-7 ? 0 : b0 < 1e-7 ? 1 : s.b1 < 1e-7 ? 2 : -1;  // edge from corner slot to slot + 1
  if (slot < 0) return false;
  const int g = neighbours(slot, s.face);
  if (g < 0 || (!excluded.empty() && excluded[std::size_t(g)]) || !continues_smoothly(mesh, s.face, g, slot)) return false;
  s = locate(mesh, g, point_at(mesh, s));
  // Start just inside the new face, so that the interior-point method does not begin on a bound.
  const double c1 = std::clamp(s.b1, 1e-6, 1.0), c2 = std::clamp(s.b2, 1e-6, 1.0);
  s.b1 = c1 + c2 > 1 - 1e-6 ? c1 * (1 - 1e-6) / (c1 + c2) : c1;
  s.b2 = c1 + c2 > 1 - 1e-6 ? c2 * (1 - 1e-6) / (c1 + c2) : c2;
  return true;
}

}  // namespace reuleaux
