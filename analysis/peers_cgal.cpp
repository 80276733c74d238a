#include "peers.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Shape_detection/Efficient_RANSAC.h>
#include <CGAL/property_map.h>

#include <chrono>

namespace reuleaux::peers {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Pwn = std::pair<Kernel::Point_3, Kernel::Vector_3>;
using Pwns = std::vector<Pwn>;
using Traits = CGAL::Shape_detection::Efficient_RANSAC_traits<Kernel, Pwns, CGAL::First_of_pair_property_map<Pwn>,
                                                              CGAL::Second_of_pair_property_map<Pwn>>;
using Ransac = CGAL::Shape_detection::Efficient_RANSAC<Traits>;
Eigen::Vector3d E(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d E(const Kernel::Point_3& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

Primitive cgal_ransac(const SurfaceSamples& s) {
  const auto t0 = std::chrono::steady_clock::now();
  Pwns pts;
  pts.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto p = s.points.col(Eigen::Index(i));
    const auto n = s.normals.col(Eigen::Index(i));
    pts.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
  }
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
    Primitive p;
    if (auto* pl = dynamic_cast<CGAL::Shape_detection::Plane<Traits>*>(shape.get())) {
      p.type = "plane", p.axis = E(pl->plane_normal()).normalized();
    } else if (auto* sp = dynamic_cast<CGAL::Shape_detection::Sphere<Traits>*>(shape.get())) {
      p.type = "sphere", p.point = E(sp->center()), p.radius = sp->radius();
    } else if (auto* cy = dynamic_cast<CGAL::Shape_detection::Cylinder<Traits>*>(shape.get())) {
      p.type = "cylinder", p.axis = E(cy->axis().to_vector()).normalized(), p.point = E(cy->axis().point(0)), p.radius = cy->radius();
    } else if (auto* co = dynamic_cast<CGAL::Shape_detection::Cone<Traits>*>(shape.get())) {
      p.type = "cone", p.axis = E(co->axis()).normalized(), p.point = E(co->apex()), p.radius = co->angle();
    } else if (auto* to = dynamic_cast<CGAL::Shape_detection::Torus<Traits>*>(shape.get())) {
      p.type = "torus", p.axis = E(to->axis()).normalized(), p.point = E(to->center()), p.radius = to->major_radius();
    }
    best = p;
  }
  best.inlier_share = double(best_count) / double(std::max<std::size_t>(1, s.size()));
  best.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace reuleaux::peers
