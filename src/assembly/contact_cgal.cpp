#include <reuleaux/assembly/contact.hpp>

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/symmetry/moment_matrix.hpp>

#include "triangle_tree_cgal.hpp"

#include <cmath>
#include <memory>
#include <vector>

namespace reuleaux::assembly {

using spatial::detail::K;

SurfaceSamples touching_samples(const TriangleMesh& mesh, const TriangleMesh& other, double distance, Eigen::VectorXd* gaps) {
  const auto index = spatial::detail::triangle_tree(other);
  if (!index) return {};
  std::vector<Eigen::Index> face_of;
  const SurfaceSamples s = quadrature_samples(mesh, &face_of);
  // Faces near the other part at all: their box grown by the distance meets one of its faces.
  std::vector<char> near(std::size_t(mesh.faces.cols()), 0);
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    Eigen::Vector3d lo = mesh.vertices.col(mesh.faces(0, f)), hi = lo;
    for (int c = 1; c < 3; ++c) lo = lo.cwiseMin(mesh.vertices.col(mesh.faces(c, f))), hi = hi.cwiseMax(mesh.vertices.col(mesh.faces(c, f)));
    if (!lo.allFinite() || !hi.allFinite()) continue;
    lo.array() -= distance, hi.array() += distance;
    near[std::size_t(f)] = index->tree.do_intersect(K::Iso_cuboid_3(K::Point_3(lo.x(), lo.y(), lo.z()), K::Point_3(hi.x(), hi.y(), hi.z())));
  }
  std::vector<char> touches(std::size_t(s.points.cols()), 0);
  Eigen::VectorXd gap = Eigen::VectorXd::Zero(s.points.cols());
  // The tree is read-only once built: queries run in parallel.
#pragma omp parallel for schedule(dynamic, 256)
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    if (!near[std::size_t(face_of[std::size_t(i)])] || !s.points.col(i).allFinite()) continue;
    const K::Point_3 q(s.points(0, i), s.points(1, i), s.points(2, i));
    const auto [closest, primitive] = index->tree.closest_point_and_primitive(q);
    const double d2 = CGAL::squared_distance(q, closest);
    if (d2 > distance * distance) continue;
    gap(i) = std::sqrt(d2);
    const auto face = std::size_t(primitive - index->triangles.cbegin());
    touches[std::size_t(i)] = s.normals.col(i).dot(index->normals[face]) < -0.5;
  }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i)
    if (touches[std::size_t(i)]) keep.push_back(i);
  if (gaps) {
    gaps->resize(Eigen::Index(keep.size()));
    for (std::size_t k = 0; k < keep.size(); ++k) (*gaps)(Eigen::Index(k)) = gap(keep[k]);
  }
  return s.select(keep);
}

std::function<Eigen::VectorXd(const Eigen::Matrix3Xd&)> penetration_depth(const TriangleMesh& closed) {
  if (!is_closed(closed)) return {};
  const auto index = spatial::detail::triangle_tree(closed);
  if (!index) return {};
  return [index](const Eigen::Matrix3Xd& q) {
    // Inside by the parity of ray crossings, voted over three rays in directions no part is
    // likely to align an edge or face with (a ray through an edge counts it twice).
    static const K::Vector_3 dirs[3] = {K::Vector_3(0.5773, 0.6179, 0.5336), K::Vector_3(-0.7071, 0.3162, 0.6325),
                                        K::Vector_3(0.2236, -0.8944, 0.3873)};
    Eigen::VectorXd d = Eigen::VectorXd::Zero(q.cols());
#pragma omp parallel for schedule(dynamic, 64)
    for (Eigen::Index i = 0; i < q.cols(); ++i) {
      if (!q.col(i).allFinite()) continue;
      const K::Point_3 p(q(0, i), q(1, i), q(2, i));
      auto odd = [&](int k) { return int(index->tree.number_of_intersected_primitives(K::Ray_3(p, dirs[k])) % 2); };
      const int first = odd(0) + odd(1);
      const bool inside = first == 2 || (first == 1 && odd(2) == 1);  // the third ray only breaks a tie
      if (inside) d(i) = std::sqrt(index->tree.squared_distance(p));
    }
    return d;
  };
}

}  // namespace reuleaux::assembly
