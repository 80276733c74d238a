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
            CHECK((s.axis_point - s.axis_point.dot(t.axis_direction) * t.axis_direction).norm() <= 1e-3 * t.size);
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
      CHECK(!j.range);
    } else {
      REQUIRE(j.range);
      CHECK(std::isinf(j.range->min));
      CHECK(std::isinf(j.range->max));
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
  REQUIRE(joints[0].range);
  const double sign = joints[0].symmetry.direction.z() > 0 ? 1 : -1;
  const double down = sign > 0 ? joints[0].range->min : -joints[0].range->max;
  const double up = sign > 0 ? joints[0].range->max : -joints[0].range->min;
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
  CHECK(!joints[0].range);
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
