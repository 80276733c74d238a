#include <reuleaux/io/contact.hpp>

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/symmetry/moment_matrix.hpp>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <memory>
#include <vector>

namespace reuleaux::io {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

struct Index {
  std::vector<Triangle> triangles;  // must outlive the tree, which refers to it
  std::vector<Eigen::Vector3d> normals;
  Tree tree;
};

std::shared_ptr<Index> index_of(const TriangleMesh& mesh) {
  auto index = std::make_shared<Index>();
  auto P = [&](int v) { return K::Point_3(mesh.vertices(0, v), mesh.vertices(1, v), mesh.vertices(2, v)); };
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Triangle t(P(mesh.faces(0, f)), P(mesh.faces(1, f)), P(mesh.faces(2, f)));
    if (t.is_degenerate()) continue;
    index->triangles.push_back(t);
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)), c = mesh.vertices.col(mesh.faces(2, f));
    index->normals.push_back((b - a).cross(c - a).normalized());
  }
  if (index->triangles.empty()) return nullptr;
  index->tree.insert(index->triangles.cbegin(), index->triangles.cend());
  index->tree.build();
  index->tree.accelerate_distance_queries();
  return index;
}

}  // namespace

SurfaceSamples touching_samples(const TriangleMesh& mesh, const TriangleMesh& other, double distance) {
  SurfaceSamples out;
  const auto index = index_of(other);
  if (!index) return out;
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
  // The tree is read-only once built: queries run in parallel.
#pragma omp parallel for schedule(dynamic, 256)
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    if (!near[std::size_t(face_of[std::size_t(i)])] || !s.points.col(i).allFinite()) continue;
    const K::Point_3 q(s.points(0, i), s.points(1, i), s.points(2, i));
    const auto [closest, primitive] = index->tree.closest_point_and_primitive(q);
    if (CGAL::squared_distance(q, closest) > distance * distance) continue;
    const auto face = std::size_t(primitive - index->triangles.cbegin());
    touches[std::size_t(i)] = s.normals.col(i).dot(index->normals[face]) < -0.5;
  }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i)
    if (touches[std::size_t(i)]) keep.push_back(i);
  out.points.resize(3, Eigen::Index(keep.size()));
  out.normals.resize(3, Eigen::Index(keep.size()));
  out.areas.resize(Eigen::Index(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    out.points.col(Eigen::Index(k)) = s.points.col(keep[k]);
    out.normals.col(Eigen::Index(k)) = s.normals.col(keep[k]);
    out.areas(Eigen::Index(k)) = s.areas(keep[k]);
  }
  return out;
}

std::function<Eigen::VectorXd(const Eigen::Matrix3Xd&)> penetration_depth(const TriangleMesh& closed) {
  if (!is_closed(closed)) return {};
  const auto index = index_of(closed);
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

}  // namespace reuleaux::io
