// The visible surface of a mesh by ray casting against CGAL's AABB tree of its faces.
#include <reuleaux/visibility/visibility.hpp>

#include <reuleaux/geometry/mesh.hpp>

#include "triangle_tree_cgal.hpp"

#include <algorithm>
#include <cmath>

namespace reuleaux::visibility {

using pipeline::Part;
using pipeline::PartKind;

using spatial::detail::K;

struct ViewSampler::Impl {
  SurfaceSamples samples;
  std::vector<Eigen::Vector3d> face_normals;  // geometric, by winding: which side of a face the eye is on
  std::vector<Eigen::Index> face_of_sample;
  std::shared_ptr<spatial::detail::TriangleTree> tree;
  double area = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double offset = 0;  // how far a ray starts off its surface point, so that it does not hit its own face
  bool closed = false;
};

ViewSampler::ViewSampler(const TriangleMesh& mesh, bool closed, std::size_t target_samples) {
  auto impl = std::make_shared<Impl>();
  impl->closed = closed;
  impl->tree = spatial::detail::triangle_tree(mesh, /*distance_queries=*/false);
  const Eigen::Index F = mesh.faces.cols();
  std::vector<double> face_area(std::size_t(F), 0);
  std::vector<double> longest(std::size_t(F), 0);
  impl->face_normals.resize(std::size_t(F), Eigen::Vector3d::Zero());
  for (Eigen::Index f = 0; f < F; ++f) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)), c = mesh.vertices.col(mesh.faces(2, f));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!n.allFinite() || n.norm() == 0) continue;
    face_area[std::size_t(f)] = n.norm() / 2;
    impl->face_normals[std::size_t(f)] = n.normalized();
    longest[std::size_t(f)] = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    impl->area += face_area[std::size_t(f)];
  }
  if (!impl->tree || impl->area <= 0) {
    impl_ = impl;
    return;
  }
  // A face gets k² sub-triangles: its share of the target by area, and enough that no sub-triangle is
  // longer than twice the spacing h of the target (a sliver face would otherwise be one long sample).
  const double T = double(std::max<std::size_t>(target_samples, 1));
  const double h = 4 * std::sqrt(impl->area / T);
  std::vector<int> k(std::size_t(F), 0);
  Eigen::Index total = 0;
  for (Eigen::Index f = 0; f < F; ++f) {
    if (face_area[std::size_t(f)] == 0) continue;
    const double by_area = std::ceil(std::sqrt(T * face_area[std::size_t(f)] / impl->area));
    const double by_length = std::ceil(longest[std::size_t(f)] / h);
    k[std::size_t(f)] = int(std::clamp(std::max(by_area, by_length), 1.0, 64.0));
    total += Eigen::Index(k[std::size_t(f)]) * k[std::size_t(f)];
  }
  SurfaceSamples& s = impl->samples;
  s.points.resize(3, total), s.normals.resize(3, total), s.areas.resize(total);
  impl->face_of_sample.resize(std::size_t(total));
  Eigen::Index at = 0;
  auto put = [&](Eigen::Index f, double u, double v, double a) {
    const SurfacePoint sp{f, u, v};
    s.points.col(at) = point_at(mesh, sp);
    s.normals.col(at) = normal_at(mesh, sp);
    s.areas(at) = a;
    impl->face_of_sample[std::size_t(at)] = f;
    ++at;
  };
  for (Eigen::Index f = 0; f < F; ++f) {
    const int kf = k[std::size_t(f)];
    if (kf == 0) continue;
    const double a = face_area[std::size_t(f)] / double(kf * kf), third = 1.0 / (3.0 * kf);
    // The barycentric grid of step 1/k: "upright" cells (i, j), (i+1, j), (i, j+1) for i + j ≤ k − 1,
    // and the inverted ones between them for i + j ≤ k − 2; samples at the cells' centroids.
    for (int i = 0; i < kf; ++i)
      for (int j = 0; i + j < kf; ++j) {
        put(f, (3 * i + 1) * third, (3 * j + 1) * third, a);
        if (i + j < kf - 1) put(f, (3 * i + 2) * third, (3 * j + 2) * third, a);
      }
  }
  impl->centroid = s.points * s.areas / s.areas.sum();
  const Eigen::Vector3d lo = mesh.vertices.rowwise().minCoeff(), hi = mesh.vertices.rowwise().maxCoeff();
  impl->offset = 1e-7 * (hi - lo).norm();
  impl_ = impl;
}

const SurfaceSamples& ViewSampler::samples() const { return impl_->samples; }
double ViewSampler::area() const { return impl_->area; }
Eigen::Vector3d ViewSampler::centroid() const { return impl_->centroid; }

std::vector<char> ViewSampler::visible(const Camera& camera) const {
  const Impl& m = *impl_;
  const SurfaceSamples& s = m.samples;
  std::vector<char> seen(s.size(), 0);
  if (!m.tree || !camera.eye.allFinite()) return seen;
  const Eigen::Vector3d axis = camera.optical_axis(m.centroid);
  // No field of view given: a camera's, the half-space in front of it (a cone of 180°).
  const double fov = camera.fov_deg > 0 ? camera.fov_deg : 180;
  const bool limited = fov < 360;
  const double cos_half = std::cos(fov * M_PI / 360);
  const K::Point_3 eye(camera.eye.x(), camera.eye.y(), camera.eye.z());
#pragma omp parallel for schedule(dynamic, 512)
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const Eigen::Vector3d p = s.points.col(i);
    const Eigen::Vector3d to_eye = camera.eye - p;
    const double range = to_eye.norm();
    if (!(range > 0)) continue;
    const Eigen::Vector3d& g = m.face_normals[std::size_t(m.face_of_sample[std::size_t(i)])];
    const double facing = g.dot(to_eye) / range;
    // A face seen edge-on shows nothing; a closed part shows only the outer side of its faces.
    if (m.closed ? facing <= 1e-9 : std::abs(facing) <= 1e-9) continue;
    if (limited && -to_eye.dot(axis) < cos_half * range) continue;
    // Start the segment just off the surface on the eye's side, so that it misses its own face.
    const Eigen::Vector3d start = p + m.offset * (to_eye / range + (facing > 0 ? g : Eigen::Vector3d(-g)));
    const K::Segment_3 ray(K::Point_3(start.x(), start.y(), start.z()), eye);
    seen[std::size_t(i)] = !m.tree->tree.do_intersect(ray);
  }
  return seen;
}

bool ViewSampler::inside(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  if (!m.tree || !m.closed || !p.allFinite()) return false;
  // Directions with no simple ratio between their components, so that a ray from a point of a
  // grid-aligned part does not run along an edge or through a vertex; three rays vote.
  const Eigen::Vector3d dirs[3] = {Eigen::Vector3d(0.5773, 0.6512, 0.4925), Eigen::Vector3d(-0.3183, 0.1427, -0.9373),
                                   Eigen::Vector3d(0.7071, -0.6803, 0.1927)};
  int odd = 0;
  const K::Point_3 from(p.x(), p.y(), p.z());
  for (const Eigen::Vector3d& d : dirs) {
    const K::Ray_3 ray(from, K::Vector_3(d.x(), d.y(), d.z()));
    odd += int(m.tree->tree.number_of_intersected_primitives(ray) % 2);
  }
  return odd >= 2;
}

}  // namespace reuleaux::visibility
