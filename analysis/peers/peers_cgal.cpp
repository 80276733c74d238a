#include "peers.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Shape_detection/Efficient_RANSAC.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing_on_point_set.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>

#include <chrono>

namespace reuleaux::peers {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Pwn = std::pair<Kernel::Point_3, Kernel::Vector_3>;
using Pwns = std::vector<Pwn>;
using Traits =
    CGAL::Shape_detection::Efficient_RANSAC_traits<Kernel, Pwns, CGAL::First_of_pair_property_map<Pwn>, CGAL::Second_of_pair_property_map<Pwn>>;
using Ransac = CGAL::Shape_detection::Efficient_RANSAC<Traits>;
Eigen::Vector3d E(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d E(const Kernel::Point_3& v) { return {v.x(), v.y(), v.z()}; }
Pwns to_pwns(const SurfaceSamples& s) {
  Pwns pts;
  pts.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto p = s.points.col(Eigen::Index(i));
    const auto n = s.normals.col(Eigen::Index(i));
    pts.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
  }
  return pts;
}

Primitive primitive_of(const Ransac::Shape* shape) {
  Primitive p;
  if (auto* pl = dynamic_cast<const CGAL::Shape_detection::Plane<Traits>*>(shape)) {
    p.type = "plane", p.axis = E(pl->plane_normal()).normalized();
    p.point = E(CGAL::ORIGIN + (-pl->d()) * pl->plane_normal() / pl->plane_normal().squared_length());
  } else if (auto* sp = dynamic_cast<const CGAL::Shape_detection::Sphere<Traits>*>(shape)) {
    p.type = "sphere", p.point = E(sp->center()), p.radius = sp->radius();
  } else if (auto* cy = dynamic_cast<const CGAL::Shape_detection::Cylinder<Traits>*>(shape)) {
    p.type = "cylinder", p.axis = E(cy->axis().to_vector()).normalized(), p.point = E(cy->axis().point(0)), p.radius = cy->radius();
  } else if (auto* co = dynamic_cast<const CGAL::Shape_detection::Cone<Traits>*>(shape)) {
    p.type = "cone", p.axis = E(co->axis()).normalized(), p.point = E(co->apex()), p.radius = co->angle();
  } else if (auto* to = dynamic_cast<const CGAL::Shape_detection::Torus<Traits>*>(shape)) {
    p.type = "torus", p.axis = E(to->axis()).normalized(), p.point = E(to->center()), p.radius = to->major_radius();
  }
  return p;
}

}  // namespace

SurfaceSamples cgal_pca_normals(const Eigen::Matrix3Xd& points, int k) {
  Pwns pts;
  pts.reserve(std::size_t(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    pts.emplace_back(Kernel::Point_3(points(0, i), points(1, i), points(2, i)), Kernel::Vector_3(0, 0, 0));
  CGAL::pca_estimate_normals<CGAL::Sequential_tag>(
      pts, unsigned(k), CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pwn>()).normal_map(CGAL::Second_of_pair_property_map<Pwn>()));
  SurfaceSamples out;
  out.points = points;
  out.normals.resize(3, points.cols());
  out.areas.setConstant(points.cols(), 1.0);
  for (Eigen::Index i = 0; i < points.cols(); ++i) out.normals.col(i) = E(pts[std::size_t(i)].second);
  return out;
}

std::vector<Primitive> cgal_ransac_segments(const SurfaceSamples& s, std::vector<int>& labels) {
  Pwns pts = to_pwns(s);
  labels.assign(s.size(), -1);
  std::vector<Primitive> out;
  if (pts.size() < 10) return out;
  Ransac ransac;
  ransac.set_input(pts);
  ransac.add_shape_factory<CGAL::Shape_detection::Plane<Traits>>();
  ransac.add_shape_factory<CGAL::Shape_detection::Sphere<Traits>>();
  ransac.add_shape_factory<CGAL::Shape_detection::Cylinder<Traits>>();
  ransac.add_shape_factory<CGAL::Shape_detection::Cone<Traits>>();
  ransac.add_shape_factory<CGAL::Shape_detection::Torus<Traits>>();
  ransac.detect();
  for (const auto& shape : ransac.shapes()) {
    Primitive p = primitive_of(shape.get());
    for (std::size_t i : shape->indices_of_assigned_points()) labels[i] = int(out.size());
    p.inlier_share = double(shape->indices_of_assigned_points().size()) / double(pts.size());
    out.push_back(p);
  }
  return out;
}

std::vector<Primitive> cgal_region_growing_segments(const SurfaceSamples& s, std::vector<int>& labels) {
  namespace SD = CGAL::Shape_detection::Point_set;
  using PointMap = CGAL::First_of_pair_property_map<Pwn>;
  using NormalMap = CGAL::Second_of_pair_property_map<Pwn>;
  labels.assign(s.size(), -1);
  std::vector<Primitive> out;
  const Eigen::Vector3d lo = s.points.rowwise().minCoeff(), hi = s.points.rowwise().maxCoeff();
  const double eps = 0.01 * (hi - lo).norm();
  // One type per run, on the points the previous runs left.
  auto run = [&](const std::string& type, auto make_region) {
    std::vector<std::size_t> left;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (labels[i] < 0) left.push_back(i);
    if (left.size() < 20) return;
    const Pwns pts = to_pwns(s.select(std::vector<Eigen::Index>(left.begin(), left.end())));
    SD::K_neighbor_query<Kernel, Pwns, PointMap> neighbours(pts, 12);
    auto region = make_region(pts);
    CGAL::Shape_detection::Region_growing<Pwns, decltype(neighbours), decltype(region)> rg(pts, neighbours, region);
    std::vector<std::vector<std::size_t>> regions;
    rg.detect(std::back_inserter(regions));
    for (const auto& r : regions) {
      Primitive p;
      p.type = type;
      p.inlier_share = double(r.size()) / double(s.size());
      for (std::size_t i : r) labels[left[i]] = int(out.size());
      out.push_back(p);
    }
  };
  const std::size_t min_size = std::max<std::size_t>(10, s.size() / 100);
  run("plane", [&](const Pwns& pts) { return SD::Least_squares_plane_fit_region<Kernel, Pwns, PointMap, NormalMap>(pts, eps, 25, min_size); });
  run("cylinder", [&](const Pwns& pts) { return SD::Least_squares_cylinder_fit_region<Kernel, Pwns, PointMap, NormalMap>(pts, eps, 25, min_size); });
  run("sphere", [&](const Pwns& pts) { return SD::Least_squares_sphere_fit_region<Kernel, Pwns, PointMap, NormalMap>(pts, eps, 25, min_size); });
  return out;
}

Primitive cgal_ransac(const SurfaceSamples& s) {
  const auto t0 = std::chrono::steady_clock::now();
  Pwns pts = to_pwns(s);
  Ransac ransac;
  ransac.set_input(pts);
  ransac.add_shape_factory<CGAL::Shape_detection::Plane<Traits>>();
  ransac.add_shape_factory<CGAL::Shape_detection::Sphere<Traits>>();
  ransac.add_shape_factory<CGAL::Shape_detection::Cylinder<Traits>>();
  ransac.add_shape_factory<CGAL::Shape_detection::Cone<Traits>>();
  ransac.add_shape_factory<CGAL::Shape_detection::Torus<Traits>>();
  ransac.detect();  // CGAL's defaults
  Primitive best;
  std::size_t best_count = 0;
  for (const auto& shape : ransac.shapes()) {
    const std::size_t count = shape->indices_of_assigned_points().size();
    if (count <= best_count) continue;
    best_count = count;
    Primitive p = primitive_of(shape.get());
    best = p;
  }
  best.inlier_share = double(best_count) / double(std::max<std::size_t>(1, s.size()));
  best.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace reuleaux::peers
