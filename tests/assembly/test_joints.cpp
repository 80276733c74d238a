// Joints from mating surfaces, against generated assemblies whose joints are known, and round
// trips: moving the child along the joint keeps the contact, and the written chain's forward
// kinematics is that motion.
#include <catch2/catch.hpp>

#include <reuleaux/assembly/joints.hpp>
#include <reuleaux/spatial/mesh_distance.hpp>
#include <reuleaux/kinematics/parsers/robot.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

#include <fstream>

using namespace reuleaux;
namespace fs = std::filesystem;

namespace {

std::vector<pipeline::Part> load_assembly(const shapes::Assembly& a, const fs::path& dir) {
  std::vector<pipeline::Part> parts;
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const std::string file = (dir / (a.name + "_" + std::to_string(i) + ".obj")).string();
    io::write_obj(file, a.parts[i]);
    parts.push_back(pipeline::load_part(file));
  }
  return parts;
}

/// A joint variable's range as a motion along or about +z: a joint whose axis or slide points
/// along −z has its variable's sign reversed.
assembly::Range along_z(const assembly::Range& r, const Eigen::Vector3d& axis) { return axis.z() > 0 ? r : assembly::Range{-r.max, -r.min}; }

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * 180 / M_PI; }

}  // namespace

TEST_CASE("generated assemblies: every joint's class, axis and pitch, coincident and with clearance", "[joints]") {
  const fs::path dir = test::temp_dir("joints");
  for (double clearance : {0.0, 0.002, 0.005, 0.01, 0.02}) {
    for (const std::string& name : shapes::assembly_names()) {
      const shapes::Assembly a = shapes::make_assembly(name, clearance);
      const auto parts = load_assembly(a, dir);
      const auto joints = assembly::find_joints(parts);
      INFO(name << " with clearance " << clearance);
      REQUIRE(joints.size() == a.joints.size());  // no spurious joints, none missed
      for (std::size_t k = 0; k < joints.size(); ++k) {
        const assembly::JointFound& j = joints[k];
        const shapes::Truth& t = a.joints[k].truth;
        INFO("found " << j.joint_class() << " between " << j.parent << " and " << j.child);
        CHECK(j.parent == a.joints[k].parent);
        CHECK(j.child == a.joints[k].child);
        REQUIRE(j.symmetry.pair == t.pair);
        CHECK(j.contact_area > 0);
        CHECK(!j.interference);
        // The gap measured over the contact: a sleeve's and a ball's whole contact is at the
        // clearance they were built with.
        if ((name == "sleeve" || name == "ball_in_cup") && clearance > 0) CHECK(j.clearance.mean == Approx(clearance).epsilon(0.1));
        if (clearance == 0) CHECK(j.clearance.max <= j.contact_distance);
        const Symmetry& s = j.symmetry;
        switch (t.pair) {
          case LowerPair::revolute:
          case LowerPair::cylindrical:
          case LowerPair::helical:
            CHECK(angle_deg(s.axis_direction, t.axis_direction) <= 0.1);
            {
              const Eigen::Vector3d off = s.axis_point - t.axis_point;
              CHECK((off - off.dot(t.axis_direction) * t.axis_direction).norm() <= 1e-3 * t.size);
            }
            if (t.pair == LowerPair::helical) CHECK(std::abs(s.pitch - t.pitch) <= 0.01 * std::abs(t.pitch));
            break;
          case LowerPair::prismatic: CHECK(angle_deg(s.direction, t.direction) <= 0.1); break;
          case LowerPair::spherical: CHECK((s.center - t.center).norm() <= 1e-3 * t.size); break;
          case LowerPair::planar: CHECK(angle_deg(s.normal, t.normal) <= 0.1); break;
          default: break;
        }
      }
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("moving the child along its joint keeps the contact, and the range stops where it would sink in", "[joints]") {
  const fs::path dir = test::temp_dir("joints_motion");
  for (const char* name : {"hinge", "cone_in_seat", "screw_and_nut", "peg_in_hole"}) {
    const shapes::Assembly a = shapes::make_assembly(name);
    const auto parts = load_assembly(a, dir);
    const auto joints = assembly::find_joints(parts);
    REQUIRE(joints.size() == 1);
    const assembly::JointFound& j = joints[0];
    REQUIRE(j.symmetry.dof() == 1);
    const Twist<double>& s = j.symmetry.twists[0];
    // The child's contact samples moved by exp(θ s) stay on the parent's surface.
    const auto distance = spatial::mesh_distance(parts[0].mesh);
    const SurfaceSamples child = quadrature_samples(parts[1].mesh);
    std::vector<Eigen::Index> keep;
    const Eigen::VectorXd touching = distance(child.points);
    for (Eigen::Index i = 0; i < touching.size(); ++i)
      if (touching(i) < 1e-6) keep.push_back(i);
    const Eigen::Matrix3Xd on_parent = child.select(keep).points;
    REQUIRE(on_parent.cols() > 10);
    for (double theta : {0.05, 0.3, 1.0}) {
      const double q = s.omega().norm() > 0 ? theta : 0.05 * theta;
      const SE3<double> g = exp(s * q);
      Eigen::VectorXd d = distance((g.R * on_parent).colwise() + g.t);
      INFO(name << " moved by " << q);
      // Within the tessellation's sagitta (96 segments per turn on radius ≤ 1: under 6e-4), except
      // where the child's contact has moved past the end of the parent's surface (the last turns
      // of a thread, the end of a hole): 90 % of the samples stay.
      std::sort(d.data(), d.data() + d.size());
      CHECK(d(Eigen::Index(0.9 * double(d.size() - 1))) < 2e-3);
    }
    // A hinge turns freely; a cone in its seat too; a peg slides until it would leave nothing to
    // stop it: unbounded both ways. (The thread's parts are open: no range.)
    if (std::string(name) == "screw_and_nut") {
      CHECK(j.ranges.empty());
    } else {
      REQUIRE(j.ranges.size() == 1);
      CHECK(std::isinf(j.ranges[0].min));
      CHECK(std::isinf(j.ranges[0].max));
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("a peg whose hole has a floor slides only up to the floor and out of the top", "[joints]") {
  // The pocket assembly with a gap above the floor: the peg (as a prismatic joint, its side walls
  // only touching) may move down by the gap, up without limit.
  const fs::path dir = test::temp_dir("joints_range");
  shapes::Assembly a = shapes::make_assembly("cube_in_pocket");
  a.parts[1].vertices.row(2).array() += 0.1;  // lift the cube off the floor: its walls alone touch
  const auto parts = load_assembly(a, dir);
  const auto joints = assembly::find_joints(parts);
  REQUIRE(joints.size() == 1);
  REQUIRE(joints[0].symmetry.pair == LowerPair::prismatic);
  REQUIRE(joints[0].ranges.size() == 1);
  const assembly::Range& r = joints[0].ranges[0];
  const assembly::Range z = along_z(r, joints[0].symmetry.direction);
  const double down = z.min, up = z.max;
  CHECK(std::abs(down + 0.1) < 0.01);  // to the floor, within twice the contact distance
  CHECK(std::isinf(up));
  fs::remove_all(dir);
}

TEST_CASE("the written chain's forward kinematics is the joint's motion of the child", "[joints][kinematics]") {
  const fs::path dir = test::temp_dir("joints_chain");
  for (const char* name : {"hinge", "screw_and_nut", "sleeve", "ball_in_cup"}) {
    const shapes::Assembly a = shapes::make_assembly(name);
    const auto parts = load_assembly(a, dir);
    const auto joints = assembly::find_joints(parts);
    REQUIRE(joints.size() == 1);
    const Chain chain = assembly::chain_from_joints(parts, joints);
    REQUIRE(int(chain.dof()) == joints[0].symmetry.dof());
    const fs::path file = dir / (std::string(name) + ".json");
    std::ofstream(file) << parsers::chain_json(chain, "a test chain");
    const Chain back = parsers::read_chain_json(file.string());
    REQUIRE(back.dof() == chain.dof());
    // The URDF reads back through urdfdom with the same joints (helical as revolute, said so).
    const fs::path urdf = dir / (std::string(name) + ".urdf");
    std::ofstream(urdf) << assembly::joints_urdf(parts, joints);
    const Chain from_urdf = parsers::read_urdf(urdf.string(), "part0", "part1");
    REQUIRE(from_urdf.dof() == chain.dof());
    for (std::size_t k = 0; k < chain.dof(); ++k) {
      const Twist<double> u = from_urdf.joints[k].screw, c = chain.joints[k].screw;
      if (chain.joints[k].type == JointType::helical) {
        CHECK(from_urdf.joints[k].type == JointType::revolute);
        CHECK((u.omega() - c.omega()).norm() < 1e-9);
      } else {
        INFO(name << " joint " << k << ": URDF " << u.coeffs.transpose() << ", chain " << c.coeffs.transpose());
        CHECK((u.coeffs - c.coeffs).norm() < 1e-9);
      }
    }
    test::Rng rng(4);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd q(Eigen::Index(chain.dof()));
      for (Eigen::Index i = 0; i < q.size(); ++i) q(i) = rng.uniform(-0.5, 0.5);
      const SE3<double> written = forward_kinematics(back, q), built = forward_kinematics(chain, q);
      CHECK((written.matrix() - built.matrix()).cwiseAbs().maxCoeff() < 1e-9);
      if (chain.dof() == 1) {
        // One joint: the pose is exp(q s) applied to the home pose.
        const SE3<double> expected = exp(chain.joints[0].screw * q(0)) * chain.home;
        CHECK((written.matrix() - expected.matrix()).cwiseAbs().maxCoeff() < 1e-9);
        const Twist<double>& s = joints[0].symmetry.twists[0];
        // The chain's screw is the joint's twist (up to its sign).
        const double align = std::abs(s.coeffs.normalized().dot(chain.joints[0].screw.coeffs.normalized()));
        CHECK(align > 1 - 1e-9);
      }
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("a base, a pin and an arm make a chain of two joints: cylindrical, then revolute", "[joints][kinematics]") {
  const fs::path dir = test::temp_dir("joints_three");
  const shapes::Assembly a = shapes::make_assembly("base_pin_arm");
  const auto parts = load_assembly(a, dir);
  const auto joints = assembly::find_joints(parts);
  REQUIRE(joints.size() == 2);  // the arm clears the base
  CHECK(joints[0].symmetry.pair == LowerPair::cylindrical);
  CHECK(joints[1].symmetry.pair == LowerPair::revolute);
  const Chain chain = assembly::chain_from_joints(parts, joints);
  REQUIRE(chain.dof() == 3);  // the cylindrical pair's rotation and slide, then the arm's rotation
  CHECK(chain.joints[0].type == JointType::revolute);
  CHECK(chain.joints[1].type == JointType::prismatic);
  CHECK(chain.joints[2].type == JointType::revolute);
  // The arm's joint is the pin–arm twist; all three share the pin's axis (z).
  const double align = std::abs(joints[1].symmetry.twists[0].coeffs.normalized().dot(chain.joints[2].screw.coeffs.normalized()));
  CHECK(align > 1 - 1e-9);
  for (const Joint& j : chain.joints)
    CHECK(std::abs(std::abs((j.type == JointType::prismatic ? j.screw.v() : j.screw.omega()).normalized().z()) - 1) < 1e-6);
  fs::remove_all(dir);
}

TEST_CASE("overlapping solids interfere, never a joint: a tilted cylinder through a box (volume against the closed form), a press-fit pin",
          "[joints]") {
  const fs::path dir = test::temp_dir("interference");
  // A box 2 × 2 × 0.5 and a cylinder of radius 0.3, length 4, tilted by 0.3 rad about x through
  // the box's centre: it passes through the top and bottom faces, so the overlap is the slab of the
  // cylinder between them, π r² · 0.5 / cos 0.3.
  const TriangleMesh box = shapes::moved(shapes::box(2, 2, 0.5), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  TriangleMesh rod = shapes::make("capped_cylinder").mesh;  // radius 1, z in [−1, 1]
  rod.vertices.row(0) *= 0.3, rod.vertices.row(1) *= 0.3, rod.vertices.row(2) *= 2;
  rod = shapes::moved(rod, Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix(), Eigen::Vector3d::Zero());
  shapes::Assembly a{"tilted_rod", {box, rod}, {}};
  const auto parts = load_assembly(a, dir);
  const auto joints = assembly::find_joints(parts);
  REQUIRE(joints.size() == 1);
  REQUIRE(joints[0].interference);
  CHECK(std::string(joints[0].joint_class()) == "interference");
  CHECK(!joints[0].interference->press_fit);
  CHECK(joints[0].interference->volume == Approx(M_PI * 0.09 * 0.5 / std::cos(0.3)).epsilon(0.2));
  CHECK(joints[0].symmetry.pair == LowerPair::none);
  CHECK(joints[0].ranges.empty());
  // A sleeve whose shaft is 1 % too thick: interference over the whole bore, a press fit.
  const auto press = load_assembly(shapes::make_assembly("sleeve", -0.003), dir);
  const auto pj = assembly::find_joints(press);
  REQUIRE(pj.size() == 1);
  REQUIRE(pj[0].interference);
  CHECK(pj[0].interference->press_fit);
  CHECK(pj[0].interference->depth == Approx(0.003).epsilon(0.3));
  CHECK(std::string(pj[0].joint_class()) == "press fit");
  fs::remove_all(dir);
}

TEST_CASE("parts from one file: an OBJ's objects and groups, an STL's bodies with split_bodies, each joint as from separate files", "[joints]") {
  const fs::path dir = test::temp_dir("one_file");
  const shapes::Assembly a = shapes::make_assembly("hinge", 0.004);
  // One OBJ, an object per part (vertex numbers run on through the file).
  {
    std::ofstream obj(dir / "hinge.obj");
    Eigen::Index base = 0;
    const char* names[] = {"bushing", "pin"};
    for (std::size_t k = 0; k < a.parts.size(); ++k) {
      obj << "o " << names[k] << "\n";
      for (Eigen::Index v = 0; v < a.parts[k].vertices.cols(); ++v)
        obj << "v " << a.parts[k].vertices(0, v) << " " << a.parts[k].vertices(1, v) << " " << a.parts[k].vertices(2, v) << "\n";
      for (Eigen::Index f = 0; f < a.parts[k].faces.cols(); ++f)
        obj << "f " << base + a.parts[k].faces(0, f) + 1 << " " << base + a.parts[k].faces(1, f) + 1 << " " << base + a.parts[k].faces(2, f) + 1
            << "\n";
      base += a.parts[k].vertices.cols();
    }
  }
  const auto from_obj = assembly::load_assembly({(dir / "hinge.obj").string()});
  REQUIRE(from_obj.size() == 2);
  CHECK(from_obj[0].node == "bushing");
  CHECK(from_obj[1].node == "pin");
  // One STL of both bodies: one part, unless split.
  io::write_stl_binary((dir / "hinge.stl").string(), shapes::merged(a.parts));
  CHECK_THROWS_AS(assembly::load_assembly({(dir / "hinge.stl").string()}), std::invalid_argument);
  const auto from_stl = assembly::load_assembly({(dir / "hinge.stl").string()}, {}, true);
  REQUIRE(from_stl.size() == 2);
  CHECK(from_stl[0].node == "body 1");
  const auto separate = load_assembly(a, dir);
  const auto expected = assembly::find_joints(separate);
  REQUIRE(expected.size() == 1);
  for (const auto* parts : {&from_obj, &from_stl}) {
    const auto joints = assembly::find_joints(*parts);
    REQUIRE(joints.size() == 1);
    CHECK(joints[0].symmetry.pair == LowerPair::revolute);
    CHECK(angle_deg(joints[0].symmetry.axis_direction, expected[0].symmetry.axis_direction) < 1e-6);
    CHECK(joints[0].clearance.max == Approx(0.004).epsilon(0.01));  // the clearance built in (files round to floats)
  }
  fs::remove_all(dir);
}

namespace {

/// Whether two convex polygons overlap (separating axis test over both polygons' edge normals):
/// the truth of a hinge's stops, independent of the joint finder's inside tests.
bool overlap(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  for (const auto* poly : {&a, &b})
    for (std::size_t k = 0; k < poly->size(); ++k) {
      const Eigen::Vector2d e = (*poly)[(k + 1) % poly->size()] - (*poly)[k], n(-e.y(), e.x());
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : a) amin = std::min(amin, n.dot(p)), amax = std::max(amax, n.dot(p));
      for (const auto& p : b) bmin = std::min(bmin, n.dot(p)), bmax = std::max(bmax, n.dot(p));
      if (amax <= bmin || bmax <= amin) return false;
    }
  return true;
}

std::vector<Eigen::Vector2d> rectangle(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

}  // namespace

TEST_CASE("a hinge with a stop turns until its arm meets the stop, both ways round, where the plain hinge turns freely", "[joints]") {
  // The hinge's bushing with a stop block on its top at 0°, the pin with an arm over the top at
  // 90°: turning the pin one way the arm meets the stop's near side, the other way round (past
  // 180° and 270°) its far side. The truth: the first angles where the arm's and the stop's
  // rectangles overlap in plan (they share the height 1 to 1.2).
  const fs::path dir = test::temp_dir("joints_stop");
  shapes::Assembly a = shapes::make_assembly("hinge");
  a.parts[0] = shapes::merged({a.parts[0], shapes::moved(shapes::box(0.2, 0.2, 0.4), Eigen::Matrix3d::Identity(), {0.8, 0, 1.2})});
  a.parts[1] = shapes::merged({a.parts[1], shapes::moved(shapes::box(0.2, 0.5, 0.2), Eigen::Matrix3d::Identity(), {0, 0.75, 1.1})});
  const auto parts = load_assembly(a, dir);
  const auto joints = assembly::find_joints(parts);
  REQUIRE(joints.size() == 1);
  REQUIRE(joints[0].symmetry.pair == LowerPair::revolute);
  REQUIRE(joints[0].ranges.size() == 1);
  const std::vector<Eigen::Vector2d> stop = rectangle(0.7, -0.1, 0.9, 0.1), arm = rectangle(-0.1, 0.5, 0.1, 1.0);
  auto first_hit = [&](double sign) {
    for (double t = 0;; t += sign * 1e-4) {
      const Eigen::Rotation2Dd R(t);
      std::vector<Eigen::Vector2d> turned;
      for (const auto& p : arm) turned.push_back(R * p);
      if (overlap(turned, stop)) return t;
    }
  };
  // The joint's angle is about its own axis direction: about −z the angles change sign.
  const assembly::Range z = along_z(joints[0].ranges[0], joints[0].symmetry.axis_direction);
  const double lo = z.min, hi = z.max;
  INFO("range " << lo << " to " << hi << ", truth " << first_hit(-1) << " to " << first_hit(+1));
  // Never before the first touch (a stop found early would forbid a motion the parts allow), and
  // within 2° past it: the range lets the arm sink twice the contact distance into the stop, and
  // its samples lie inside the arm's faces, not on its leading edge.
  INFO("contact distance " << joints[0].contact_distance);
  CHECK(lo <= first_hit(-1));
  CHECK(lo > first_hit(-1) - 2 * M_PI / 180);
  CHECK(hi >= first_hit(+1));
  CHECK(hi < first_hit(+1) + 2 * M_PI / 180);
  CHECK(hi > M_PI);  // past half a turn: followed the whole way round
  // The chain and the URDF carry the limits.
  const Chain chain = assembly::chain_from_joints(parts, joints);
  REQUIRE(chain.dof() == 1);
  CHECK(!chain.joints[0].continuous);
  CHECK(chain.joints[0].upper - chain.joints[0].lower == Approx(hi - lo));
  fs::remove_all(dir);
}

TEST_CASE("each factor of a multi-dof joint has its range: the pin of base, pin and arm turns freely and slides down to its head", "[joints]") {
  const fs::path dir = test::temp_dir("joints_factors");
  const shapes::Assembly a = shapes::make_assembly("base_pin_arm");
  const auto parts = load_assembly(a, dir);
  const auto joints = assembly::find_joints(parts);
  REQUIRE(joints.size() == 2);
  const assembly::JointFound& j = joints[0];
  REQUIRE(j.symmetry.pair == LowerPair::cylindrical);
  const std::vector<Joint> factors = assembly::joint_factors(j.symmetry, "pin");
  REQUIRE(factors.size() == 2);
  REQUIRE(j.ranges.size() == 2);
  CHECK(factors[0].type == JointType::revolute);
  CHECK(std::isinf(j.ranges[0].min));
  CHECK(std::isinf(j.ranges[0].max));
  // The head's underside (z = 1.6) comes down on the base's top (z = 1): 0.6 down, free upwards.
  CHECK(factors[1].type == JointType::prismatic);
  const assembly::Range z = along_z(j.ranges[1], factors[1].screw.v());
  const double down = z.min, up = z.max;
  CHECK(down == Approx(-0.6).margin(2 * j.contact_distance + 1e-3));
  CHECK(std::isinf(up));
  // The chain's slide carries it.
  const Chain chain = assembly::chain_from_joints(parts, joints);
  REQUIRE(chain.dof() == 3);
  CHECK(chain.joints[0].continuous);
  CHECK(chain.joints[1].limited());
  fs::remove_all(dir);
}

TEST_CASE("a tree and a loop: the chain to either tip, every tree joint in the URDF, the loop named with its closing joint", "[joints][kinematics]") {
  const fs::path dir = test::temp_dir("joints_graph");
  {
    const shapes::Assembly a = shapes::make_assembly("two_pins");
    const auto parts = load_assembly(a, dir);
    const auto joints = assembly::find_joints(parts);
    REQUIRE(joints.size() == 2);
    const assembly::JointGraph g = assembly::joint_graph(parts.size(), joints);
    CHECK(g.tree.size() == 2);
    CHECK(g.loops.empty());
    CHECK(g.unreached.empty());
    for (int tip : {1, 2}) {
      std::vector<std::size_t> left_out;
      const Chain chain = assembly::chain_from_joints(parts, joints, &left_out, {0, tip});
      REQUIRE(chain.dof() == 1);
      CHECK(std::abs(chain.joints[0].screw.v().norm() - 1.5) < 1e-3);  // the pin's axis, 1.5 from the origin
      CHECK(left_out == std::vector<std::size_t>{std::size_t(tip == 1 ? 1 : 0)});
      // The tool sits at the tip pin's centroid.
      CHECK(chain.home.t.x() == Approx(tip == 1 ? -1.5 : 1.5).margin(1e-3));
    }
    // The URDF holds both joints: read back from the base to each pin.
    const fs::path urdf = dir / "two_pins.urdf";
    std::ofstream(urdf) << assembly::joints_urdf(parts, joints, assembly::urdf_meshes(parts, urdf.string()));
    for (int tip : {1, 2}) {
      const Chain back = parsers::read_urdf(urdf.string(), "part0", "part" + std::to_string(tip));
      REQUIRE(back.dof() == 1);
      const Twist<double>& s = joints[std::size_t(tip - 1)].symmetry.twists[0];
      CHECK(std::abs(s.coeffs.normalized().dot(back.joints[0].screw.coeffs.normalized())) > 1 - 1e-9);
    }
    CHECK_THROWS_AS(assembly::chain_from_joints(parts, joints, nullptr, {0, 5}), std::invalid_argument);
  }
  {
    const shapes::Assembly a = shapes::make_assembly("four_bar");
    const auto parts = load_assembly(a, dir);
    const auto joints = assembly::find_joints(parts);
    REQUIRE(joints.size() == 4);
    const assembly::JointGraph g = assembly::joint_graph(parts.size(), joints);
    REQUIRE(g.loops.size() == 1);
    // The walk goes base, crank, coupler, rocker; the base–rocker joint closes the loop.
    CHECK(joints[g.loops[0].closing].parent == 0);
    CHECK(joints[g.loops[0].closing].child == 3);
    CHECK(g.loops[0].parts == std::vector<int>{0, 1, 2, 3});
    std::vector<std::size_t> left_out;
    const Chain chain = assembly::chain_from_joints(parts, joints, &left_out);
    CHECK(chain.dof() == 3);
    CHECK(left_out == std::vector<std::size_t>{g.loops[0].closing});
    // Around the loop the three tree joints and the closing one compose to the identity when the
    // angles are a parallelogram's (θ, −θ, θ with the crank's and rocker's equal): the chain to
    // the rocker at (θ, −θ, θ) puts the rocker where the closing joint alone turns it by θ.
    for (double theta : {0.2, -0.4}) {
      Eigen::VectorXd q(3);
      const double s1 = chain.joints[0].screw.omega().z(), s2 = chain.joints[1].screw.omega().z(), s3 = chain.joints[2].screw.omega().z();
      q << theta * s1, -theta * s2, theta * s3;
      const SE3<double> rocker = forward_kinematics(chain, q) * chain.home.inverse();
      const Joint closing = Joint::revolute("closing", Eigen::Vector3d::UnitZ(), {3, 0, 0});
      const SE3<double> expected = exp(closing.screw * theta);
      CHECK((rocker.matrix() - expected.matrix()).cwiseAbs().maxCoeff() < 1e-3);
    }
    const std::string urdf = assembly::joints_urdf(parts, joints);
    CHECK(urdf.find("left out joint_0_3, which closes the loop part0 part1 part2 part3") != std::string::npos);
  }
  fs::remove_all(dir);
}
