// Motion visibility from viewpoints: the closed forms of which motions a view cannot see, occlusion,
// independence from the sampling, plans, and PCL's covariance-sampling condition number as an
// independent implementation of the same registration test (Gelfand et al. 2003).
#include <catch2/catch.hpp>

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/io/formats.hpp>
#include <reuleaux/visibility/visibility.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "mosd.hpp"
#include "support.hpp"

#include "peer_covariance.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace reuleaux;
namespace fs = std::filesystem;

namespace {

/// A shape as the loader leaves a mesh: repaired and wound outward, crease-aware normals.
pipeline::Part part_of(const TriangleMesh& m) { return pipeline::mesh_part(m); }

pipeline::Part part_of(const std::string& shape) { return part_of(shapes::make(shape).mesh); }

visibility::Camera eye_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target = Eigen::Vector3d::Zero()) {
  visibility::Camera c;
  c.eye = eye;
  c.target = target;
  return c;
}

visibility::ViewAnalysis one_view(const pipeline::Part& part, const visibility::Camera& camera, std::size_t samples = 60000) {
  visibility::VisibilityRequest r;
  r.views = {camera};
  r.options.samples = samples;
  return visibility::analyze_views(part, r).views.front();
}

/// Angle between a twist's rotation axis (or translation) and a direction, ignoring sign, degrees.
double angle_to(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / M_PI;
}

}  // namespace

TEST_CASE("a box seen face-on hides its two slides in the face and the spin about its normal, from a corner nothing", "[visibility]") {
  const pipeline::Part box = part_of("box");  // 2 × 1.4 × 1, centred
  const visibility::ViewAnalysis face = one_view(box, eye_at({0, 0, 6}));
  CHECK(face.analysis.symmetry().pair == LowerPair::planar);
  CHECK(face.analysis.symmetry().dof() == 3);
  CHECK(angle_to(face.analysis.symmetry().normal, Eigen::Vector3d::UnitZ()) < 1e-6);
  // The top face is 2 × 1.4 of a surface of 2 (2·1.4 + 2·1 + 1.4·1) = 12.4.
  CHECK(face.visible_area_fraction == Approx(2.8 / 12.4).epsilon(1e-9));
  CHECK(face.degenerate.size() == 3);
  CHECK(face.degenerate_registration());
  // The check must keep a true symmetry of the seen face, though the slid face leaves the seen region.
  REQUIRE(face.analysis.checked);
  for (const MotionCheck& c : face.analysis.checks) CHECK(c.passed);

  const visibility::ViewAnalysis corner = one_view(box, eye_at({4, 3, 5}));
  CHECK(corner.analysis.symmetry().pair == LowerPair::none);
  CHECK(corner.analysis.symmetry().dof() == 0);
  CHECK(corner.visible_area_fraction == Approx(0.5).epsilon(1e-9));
  CHECK_FALSE(corner.degenerate_registration());
}

TEST_CASE("a capped cylinder: from the side its spin and slide, from above the cap's plane, from 45 degrees the spin", "[visibility]") {
  const pipeline::Part cyl = part_of("capped_cylinder");  // radius 1, z in [-1, 1]
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const visibility::ViewAnalysis side = one_view(cyl, eye_at({6, 1, 0.2}));
  CHECK(side.analysis.symmetry().pair == LowerPair::cylindrical);
  CHECK(angle_to(side.analysis.symmetry().axis_direction, z) < 0.1);
  CHECK(side.analysis.symmetry().radius == Approx(1).epsilon(0.01));
  for (const MotionCheck& c : side.analysis.checks) CHECK(c.passed);
  // Half the side from afar (a perspective eye at distance 6 sees a little less than half), no cap.
  CHECK(side.visible_area_fraction < 0.5 * 4 * M_PI / (6 * M_PI));

  const visibility::ViewAnalysis above = one_view(cyl, eye_at({0.1, -0.2, 6}));
  CHECK(above.analysis.symmetry().pair == LowerPair::planar);
  CHECK(angle_to(above.analysis.symmetry().normal, z) < 1e-3);

  const visibility::ViewAnalysis oblique = one_view(cyl, eye_at({0, 4, 4}));
  CHECK(oblique.analysis.symmetry().pair == LowerPair::revolute);
  CHECK(angle_to(oblique.analysis.symmetry().axis_direction, z) < 0.1);
  CHECK(oblique.analysis.symmetry().axis_point.head<2>().norm() < 0.01);
}

TEST_CASE("a sphere from anywhere hides its three rotations about the centre", "[visibility]") {
  const pipeline::Part sphere = part_of("sphere");
  test::Rng rng(7);
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector3d dir = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    const visibility::ViewAnalysis v = one_view(sphere, eye_at(rng.uniform(2.5, 8) * dir), 20000);
    INFO("eye " << (v.cameras.front().eye).transpose());
    CHECK(v.analysis.symmetry().pair == LowerPair::spherical);
    CHECK(v.analysis.symmetry().center.norm() < 0.01);
    for (const MotionCheck& c : v.analysis.checks) CHECK(c.passed);
    // The cap seen from distance d on a unit sphere: area 2π (1 − 1/d) of 4π.
    const double d = v.cameras.front().eye.norm();
    CHECK(v.visible_area_fraction == Approx((1 - 1 / d) / 2).epsilon(0.02));
  }
}

TEST_CASE("a part hidden behind another is not seen, and a cone of view crops what is", "[visibility]") {
  // Two unit boxes on the z axis; the eye above the first sees nothing of the second.
  TriangleMesh front = shapes::make("box").mesh, back = front;
  back.vertices.row(2).array() -= 5;
  TriangleMesh both;
  both.vertices.resize(3, front.vertices.cols() + back.vertices.cols());
  both.vertices << front.vertices, back.vertices;
  both.faces.resize(3, front.faces.cols() + back.faces.cols());
  both.faces << front.faces, (back.faces.array() + int(front.vertices.cols())).matrix();
  const pipeline::Part two = part_of(both);
  const visibility::ViewSampler sampler(two.mesh, two.closed, 30000);
  const std::vector<char> seen = sampler.visible(eye_at({0, 0, 10}));
  std::size_t behind = 0, in_front = 0;
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (seen[i]) (sampler.samples().points(2, Eigen::Index(i)) < -2 ? behind : in_front)++;
  CHECK(behind == 0);
  CHECK(in_front > 0);
  // Moved aside, the eye sees the second box past the first.
  const std::vector<char> aside = sampler.visible(eye_at({8, 0, 3}, {0, 0, -2}));
  std::size_t back_seen = 0;
  for (std::size_t i = 0; i < aside.size(); ++i) back_seen += aside[i] && sampler.samples().points(2, Eigen::Index(i)) < -2;
  CHECK(back_seen > 0);
  // A narrow cone of view at the front box's top centre keeps only the samples within its angle.
  visibility::Camera narrow = eye_at({0, 0, 10});
  narrow.fov_deg = 2 * std::atan(0.3 / 9.5) * 180 / M_PI;
  const std::vector<char> cropped = sampler.visible(narrow);
  for (std::size_t i = 0; i < cropped.size(); ++i)
    if (cropped[i]) CHECK(sampler.samples().points.col(Eigen::Index(i)).head<2>().norm() < 0.3 + 1e-9);
  // A camera posed by a quaternion: the same cone looking down −z (camera +z onto world −z).
  visibility::Camera posed = narrow;
  posed.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  CHECK(sampler.visible(posed) == cropped);
}

TEST_CASE("a view's spectrum does not depend on how finely the surface is sampled", "[visibility]") {
  for (const char* shape : {"box", "capped_cylinder", "ellipsoid"}) {
    const pipeline::Part p = part_of(shape);
    const visibility::ViewAnalysis coarse = one_view(p, eye_at({3, 2, 4}), 8000), fine = one_view(p, eye_at({3, 2, 4}), 120000);
    INFO(shape);
    CHECK(coarse.visible_area_fraction == Approx(fine.visible_area_fraction).margin(0.01));
    CHECK((coarse.analysis.classification.spectrum.rms_angle() - fine.analysis.classification.spectrum.rms_angle()).cwiseAbs().maxCoeff() < 0.01);
  }
}

TEST_CASE("a plan of views: the box is fully revealed by two, the capped cylinder never shows its spin", "[visibility]") {
  visibility::VisibilityRequest r;
  r.plan = 2;
  r.candidates = 40;
  r.options.samples = 15000;
  const visibility::VisibilityReport box = visibility::analyze_views(part_of("box"), r);
  REQUIRE(box.plan);
  CHECK(box.plan->cameras.size() == 2);
  CHECK(box.plan->unrevealable.dof() == 0);
  CHECK(box.planned->analysis.symmetry().dof() == 0);
  // Two opposite corners see every face: the plan reaches what all candidates reach, the whole surface.
  CHECK(box.plan->smallest == Approx(box.plan->all_candidates).epsilon(0.02));
  CHECK(box.plan->all_candidates == Approx(box.plan->whole_surface).epsilon(0.02));
  // Measured against the whole surface, a corner alone sees half of it and reveals less: one view is not enough.
  visibility::VisibilityRequest one = r;
  one.plan = 1;
  const visibility::VisibilityReport single = visibility::analyze_views(part_of("box"), one);
  CHECK(single.plan->smallest < box.plan->smallest - 0.05);
  CHECK(single.plan->smallest > 0);

  const visibility::VisibilityReport cyl = visibility::analyze_views(part_of("capped_cylinder"), r);
  REQUIRE(cyl.plan);
  CHECK(cyl.plan->unrevealable.pair == LowerPair::revolute);
  CHECK(angle_to(cyl.plan->unrevealable.axis_direction, Eigen::Vector3d::UnitZ()) < 0.1);
  CHECK(cyl.planned->analysis.symmetry().pair == LowerPair::revolute);
  CHECK(cyl.plan->smallest > 0.2);
}

TEST_CASE("the registration verdict agrees with PCL's covariance-sampling condition number", "[visibility][pcl]") {
  // PCL (Gelfand et al.'s covariance, unweighted, points scaled by their mean distance) names no motion,
  // only how ill-conditioned the view is; where we find a motion the view cannot see, its condition
  // number must be huge, and where every motion is seen well, moderate; and the two must rank the views alike.
  std::vector<double> ours, theirs;
  int invisible = 0, clear = 0;
  for (const char* shape : {"box", "capped_cylinder", "sphere", "ellipsoid", "cone", "torus"}) {
    const pipeline::Part p = part_of(shape);
    const visibility::ViewSampler sampler(p.mesh, p.closed, 6000);
    for (const visibility::Camera& c : visibility::sphere_of_eyes(Eigen::Vector3d(0.05, -0.03, 0.02), 6, 12)) {
      const std::vector<char> seen = sampler.visible(c);
      std::vector<Eigen::Index> idx;
      for (std::size_t i = 0; i < seen.size(); ++i)
        if (seen[i]) idx.push_back(Eigen::Index(i));
      // Equal-area samples, so that PCL's unweighted sums weigh the surface as ours do.
      SurfaceSamples v = sampler.samples().select(idx);
      if (v.size() < 100) continue;
      const double cond = peers::pcl_condition_number(v);
      AnalysisOptions unchecked;
      unchecked.check.enabled = false;
      const visibility::ViewAnalysis a =
          visibility::analyze_visible(sampler.samples(), seen, sampler.area(), unchecked, visibility::VisibilityOptions{});
      const Vector6<double> r = a.analysis.classification.spectrum.rms_angle();
      INFO(shape << " eye " << c.eye.transpose() << ": ours " << r.transpose() << ", PCL condition " << cond);
      if (a.analysis.symmetry().dof() > 0) {
        ++invisible;
        CHECK((!std::isfinite(cond) || cond > 1e4));
      } else if (a.degenerate.empty()) {
        ++clear;
        CHECK(cond < 1e3);
      }
      ours.push_back(-std::log(std::max(r(0), 1e-9)));
      theirs.push_back(std::isfinite(cond) ? std::log(cond) : 1e9);
    }
  }
  CHECK(invisible > 10);
  CHECK(clear > 5);
  // Spearman's rank correlation of our −log sqrt(λ_min) with PCL's log condition number.
  const double rho = peers::rank_correlation(ours, theirs);
  INFO("Spearman rho " << rho << " over " << ours.size() << " views");
  CHECK(rho > 0.8);
}

TEST_CASE("real Kinect scenes (mOSD): a can on the table, seen from one side, hides its spin about its upright axis",
          "[visibility][third_party][cloud]") {
  // A scan is one view. The upright cans of learn34 (object 31) and learn40 (object 20), each with its
  // lid in view: the spin about the can's axis is the one motion a scan-to-model registration cannot
  // fix. The truth is independent of the engine: the can's axis must be the table's normal (a PCA
  // plane fit of the table's points, labels 1–9). Kinect normals scatter by about 0.1 rad (the
  // patches test), hence the tolerance.
  for (const auto& [scene, object] : {std::pair{"learn34.pcd", 31}, std::pair{"learn40.pcd", 20}}) {
    const test::MosdScene view = test::mosd_scene(scene);
    const Eigen::Matrix3Xd points = view.points_of(object);
    REQUIRE(points.cols() > 5000);
    const Eigen::Vector3d table = view.table_normal;
    const pipeline::Part scan = pipeline::cloud_part(points);
    visibility::VisibilityRequest r;
    AnalysisOptions wide;
    wide.classify.tolerance = 0.12;
    const visibility::ViewAnalysis v = visibility::analyze_views(scan, r, wide).views.front();
    INFO(scene << " object " << object << ": " << to_string(v.analysis.symmetry().pair));
    CHECK(v.analysis.symmetry().pair == LowerPair::revolute);
    CHECK(angle_to(v.analysis.symmetry().axis_direction, table) < 5);
    REQUIRE(v.degenerate_registration());
    CHECK(angle_to(v.degenerate.front().twist.omega(), table) < 5);
    CHECK(v.visible_area_fraction == 1);
  }
}

TEST_CASE("a camera sees only what is in front of it, and an eye inside the part is refused", "[visibility]") {
  // The unit box's top face, from 5 units above: a camera looking down sees that face (1/6 of the
  // area), one at the same eye looking up sees nothing, whatever the faces' orientation allows.
  const shapes::Shape box = shapes::make("box");
  const pipeline::Part part = part_of(box.mesh);
  const Eigen::Vector3d c = part.mesh.vertices.rowwise().mean();
  const Eigen::Vector3d top = c + Eigen::Vector3d(0, 0, 5 * (part.mesh.vertices.row(2).maxCoeff() - c.z()) + 1);
  visibility::Camera down, up;
  down.eye = up.eye = top;
  down.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));  // camera +z → world −z
  up.orientation = Eigen::Quaterniond::Identity();                                           // camera +z → world +z
  const double total = part.mesh.faces.cols() > 0 ? visibility::ViewSampler(part.mesh, true).area() : 0;
  const visibility::ViewAnalysis seen = one_view(part, down), away = one_view(part, up);
  // The top face's share of the box's area, from its vertices.
  const double zmax = part.mesh.vertices.row(2).maxCoeff();
  double top_area = 0;
  for (Eigen::Index f = 0; f < part.mesh.faces.cols(); ++f) {
    const Eigen::Vector3d a = part.mesh.vertices.col(part.mesh.faces(0, f)), b = part.mesh.vertices.col(part.mesh.faces(1, f)),
                          d = part.mesh.vertices.col(part.mesh.faces(2, f));
    if (std::abs(a.z() - zmax) + std::abs(b.z() - zmax) + std::abs(d.z() - zmax) < 1e-9) top_area += (b - a).cross(d - a).norm() / 2;
  }
  CHECK(seen.visible_area_fraction == Approx(top_area / total).epsilon(1e-6));
  CHECK(away.visible_area_fraction == 0);
  // A fov of 360 is an omnidirectional scanner: it sees the top face looking either way.
  up.fov_deg = 360;
  CHECK(one_view(part, up).visible_area_fraction == Approx(top_area / total).epsilon(1e-6));
  // An eye inside the closed box sees none of it: an error that names the eye, not 0 %.
  visibility::VisibilityRequest r;
  r.views = {eye_at(c, c + Eigen::Vector3d::UnitX())};
  CHECK_THROWS_WITH(visibility::analyze_views(part, r), Catch::Contains("inside the part"));
  CHECK(visibility::ViewSampler(part.mesh, true).inside(c));
  CHECK_FALSE(visibility::ViewSampler(part.mesh, true).inside(top));
}
