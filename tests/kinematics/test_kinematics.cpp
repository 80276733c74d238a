// Kinematic chains against an independent implementation (KDL, built from the same DH rows the
// URDFs were written from), finite differences and hand-derived closed forms.
#include <catch2/catch.hpp>

#include <reuleaux/kinematics/parsers/robot.hpp>
#include <reuleaux/kinematics/ik_ipopt.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include "support.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

using namespace reuleaux;
using namespace reuleaux::test;

namespace {

const std::string kData = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/";

struct Arm {
  std::string urdf;
  std::vector<std::array<double, 3>> dh;  // a, alpha, d
};

const Arm kUR5{"ur5.urdf",
               {{0, M_PI / 2, 0.089159}, {-0.425, 0, 0}, {-0.39225, 0, 0}, {0, M_PI / 2, 0.10915}, {0, -M_PI / 2, 0.09465}, {0, 0, 0.0823}}};
const Arm kIiwa{
    "iiwa14.urdf",
    {{0, -M_PI / 2, 0.36}, {0, M_PI / 2, 0}, {0, M_PI / 2, 0.42}, {0, -M_PI / 2, 0}, {0, -M_PI / 2, 0.4}, {0, M_PI / 2, 0}, {0, 0, 0.126}}};

KDL::Chain kdl_chain(const Arm& arm) {
  KDL::Chain c;
  for (const auto& r : arm.dh) c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(r[0], r[1], r[2], 0)));
  return c;
}

SE3<double> from_kdl(const KDL::Frame& f) {
  Mat3 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = f.M(i, j);
  return SE3<double>(R, Vec3(f.p.x(), f.p.y(), f.p.z()));
}

Eigen::VectorXd random_q(const Chain& c, Rng& rng) {
  Eigen::VectorXd q(Eigen::Index(c.dof()));
  for (std::size_t i = 0; i < c.dof(); ++i) q(Eigen::Index(i)) = rng.uniform(c.joints[i].lower, c.joints[i].upper);
  return q;
}

double pose_distance(const SE3<double>& a, const SE3<double>& b) { return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("FK and Jacobians of UR5 and iiwa14 from URDF agree with KDL built from the DH table", "[kinematics]") {
  Rng rng(51);
  for (const Arm* arm : {&kUR5, &kIiwa}) {
    const Chain chain = parsers::read_urdf(kData + arm->urdf);
    REQUIRE(chain.dof() == arm->dh.size());
    const KDL::Chain kc = kdl_chain(*arm);
    KDL::ChainFkSolverPos_recursive fk(kc);
    KDL::ChainJntToJacSolver jac(kc);
    double worst_pose = 0, worst_jac = 0;
    for (int t = 0; t < 1000; ++t) {
      const Eigen::VectorXd q = random_q(chain, rng);
      KDL::JntArray kq(unsigned(q.size()));
      kq.data = q;
      KDL::Frame f;
      fk.JntToCart(kq, f);
      Eigen::Matrix<double, 6, Eigen::Dynamic> J;
      const SE3<double> T = forward_kinematics(chain, q, J);
      worst_pose = std::max(worst_pose, pose_distance(T, from_kdl(f)));
      // KDL's Jacobian: (linear velocity of the tool point, angular velocity), base axes.
      KDL::Jacobian kj(unsigned(q.size()));
      jac.JntToJac(kq, kj);
      for (Eigen::Index i = 0; i < q.size(); ++i) {
        const Vec3 w = J.col(i).head<3>(), v_origin = J.col(i).tail<3>();
        const Vec3 v_tool = v_origin + w.cross(T.t);
        worst_jac =
            std::max({worst_jac, (w - kj.data.col(i).tail<3>()).cwiseAbs().maxCoeff(), (v_tool - kj.data.col(i).head<3>()).cwiseAbs().maxCoeff()});
      }
      CHECK(pose_distance(forward_kinematics_body(chain, q), T) < 1e-12);
    }
    INFO(arm->urdf);
    CHECK(worst_pose < 1e-12);
    CHECK(worst_jac < 1e-12);
  }
}

TEST_CASE("Jacobians and the pose-error derivative against central finite differences", "[kinematics]") {
  Rng rng(52);
  const Chain chain = parsers::read_urdf(kData + "iiwa14.urdf");
  for (int t = 0; t < 200; ++t) {
    const Eigen::VectorXd q = random_q(chain, rng);
    const SE3<double> T = forward_kinematics(chain, q);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> Js = jacobian_space(chain, q), Jb = jacobian_body(chain, q);
    const SE3<double> goal = exp(random_twist(rng, 0.5, 0.1)) * T;
    const Twist<double> e = pose_error(goal, T);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> de = -dexp_right_inverse(e) * Js;
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp(i) += h, qm(i) -= h;
      const SE3<double> Tp = forward_kinematics(chain, qp), Tm = forward_kinematics(chain, qm);
      const Eigen::Matrix4d dT = (Tp.matrix() - Tm.matrix()) / (2 * h);
      CHECK((vee(Eigen::Matrix4d(dT * T.inverse().matrix())).coeffs - Js.col(i)).cwiseAbs().maxCoeff() < 1e-8);
      CHECK((vee(Eigen::Matrix4d(T.inverse().matrix() * dT)).coeffs - Jb.col(i)).cwiseAbs().maxCoeff() < 1e-8);
      const Vector6<double> fd = (pose_error(goal, Tp).coeffs - pose_error(goal, Tm).coeffs) / (2 * h);
      CHECK((fd - de.col(i)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
}

TEST_CASE("IK reaches random reachable poses of UR5 and iiwa14 within the limits", "[kinematics][ik]") {
  Rng rng(53);
  for (const Arm* arm : {&kUR5, &kIiwa}) {
    const Chain chain = parsers::read_urdf(kData + arm->urdf);
    Eigen::VectorXd mid = Eigen::VectorXd::Zero(Eigen::Index(chain.dof()));
    for (std::size_t i = 0; i < chain.dof(); ++i) mid(Eigen::Index(i)) = 0.5 * (chain.joints[i].lower + chain.joints[i].upper);
    int solved_newton = 0, solved_path = 0;
    const int trials = 200;
    IkOptions opt;
    opt.timeout_ms = 0;  // deterministic in tests: no wall clock
    for (int t = 0; t < trials; ++t) {
      const SE3<double> goal = forward_kinematics(chain, random_q(chain, rng));
      const IkResult r = ik_newton(chain, goal, mid, opt);
      if (r.success) {
        ++solved_newton;
        CHECK(pose_distance(forward_kinematics(chain, r.q), goal) < 1e-5);
        for (std::size_t i = 0; i < chain.dof(); ++i) {
          CHECK(r.q(Eigen::Index(i)) >= chain.joints[i].lower - 1e-12);
          CHECK(r.q(Eigen::Index(i)) <= chain.joints[i].upper + 1e-12);
        }
      }
      if (ik_screw_path(chain, goal, mid, opt).success) ++solved_path;
    }
    INFO(arm->urdf << ": newton " << solved_newton << ", screw path " << solved_path << " of " << trials);
    CHECK(solved_newton >= trials * 99 / 100);
    CHECK(solved_path >= trials * 99 / 100);
  }
}

TEST_CASE("an IK seed table finds its nearest poses and seeds solutions that KDL's FK confirms", "[kinematics][ik]") {
  Rng rng(54);
  for (const Arm* arm : {&kUR5, &kIiwa}) {
    const Chain chain = parsers::read_urdf(kData + arm->urdf);
    const IkSeedTable table = make_seed_table(chain, 4096, 99);
    REQUIRE(table.size() == 4096);
    // The nearest entries, against a brute force over the same metric written from the rotation
    // angle between the poses: 1 − cos²(θ/2) = sin²(θ/2).
    for (int t = 0; t < 20; ++t) {
      const SE3<double> goal = forward_kinematics(chain, random_q(chain, rng));
      std::vector<std::pair<double, std::size_t>> brute;
      for (std::size_t j = 0; j < table.size(); ++j) {
        const SE3<double> T = forward_kinematics(chain, table.q[j]);
        const double half = 0.5 * log(SO3<double>(Matrix3<double>(goal.R.transpose() * T.R))).norm();
        brute.emplace_back((T.t - goal.t).squaredNorm() / (table.length_scale * table.length_scale) + std::sin(half) * std::sin(half), j);
      }
      std::sort(brute.begin(), brute.end());
      const std::vector<std::size_t> near = nearest_seeds(table, goal, 5);
      REQUIRE(near.size() == 5);
      for (std::size_t k = 0; k < 5; ++k) CHECK(near[k] == brute[k].second);
    }
    // A goal that is an entry's own pose finds that entry first.
    CHECK(nearest_seeds(table, forward_kinematics(chain, table.q[321]), 1).front() == 321);

    // IK with the table: every success is the goal by KDL's own FK, within the limits.
    KDL::Chain kc = kdl_chain(*arm);
    KDL::ChainFkSolverPos_recursive kdl_fk(kc);
    IkOptions opt;
    opt.timeout_ms = 0;
    opt.table = &table;
    opt.restarts = 0;  // the seed and the table's starts only
    int solved = 0;
    const int trials = 200;
    for (int t = 0; t < trials; ++t) {
      const SE3<double> goal = forward_kinematics(chain, random_q(chain, rng));
      const IkResult r = ik_newton(chain, goal, middle_of_limits(chain), opt);
      if (!r.success) continue;
      ++solved;
      KDL::JntArray kq(kc.getNrOfJoints());
      kq.data = r.q;
      KDL::Frame f;
      kdl_fk.JntToCart(kq, f);
      for (int i = 0; i < 3; ++i) {
        CHECK(std::abs(f.p(i) - goal.t(i)) < 1e-5);
        for (int j = 0; j < 3; ++j) CHECK(std::abs(f.M(i, j) - goal.R(i, j)) < 1e-5);
      }
      for (std::size_t i = 0; i < chain.dof(); ++i)
        CHECK((r.q(Eigen::Index(i)) >= chain.joints[i].lower && r.q(Eigen::Index(i)) <= chain.joints[i].upper));
    }
    INFO(arm->urdf << ": " << solved << " of " << trials << " from the seed and 8 table entries, no random restart");
    CHECK(solved >= trials * 97 / 100);
  }
}

TEST_CASE("a helical joint: the screw press of tests/data, derived by hand", "[kinematics]") {
  const Chain chain = parsers::read_chain_json(kData + "helical_press.json");
  REQUIRE(chain.dof() == 2);
  Rng rng(54);
  for (int t = 0; t < 100; ++t) {
    const double th = rng.uniform(-3, 3), ph = rng.uniform(-20, 20);
    Eigen::VectorXd q(2);
    q << th, ph;
    // The tool sits on the spindle axis (y = 0, z = 0.2): the spindle turns it by −φ about x and
    // advances it 0.005 per turn along −x; then the base turns everything by θ about z.
    const Mat3 Rz = Eigen::AngleAxisd(th, Vec3::UnitZ()).toRotationMatrix();
    const Mat3 Rx = Eigen::AngleAxisd(-ph, Vec3::UnitX()).toRotationMatrix();
    const Vec3 p = Rz * Vec3(0.5 - 0.005 * ph / (2 * M_PI), 0, 0.2);
    const SE3<double> T = forward_kinematics(chain, q);
    CHECK((T.t - p).norm() < 1e-14);
    CHECK((T.R - Rz * Rx).cwiseAbs().maxCoeff() < 1e-14);
  }
}

TEST_CASE("composite lower pairs as products of 1-dof screws", "[kinematics]") {
  Chain c;
  c.add_cylindrical("cyl", Vec3(0, 0, 1), Vec3(1, 0, 0));
  Eigen::VectorXd q(2);
  q << M_PI / 2, 0.3;
  // The origin turns a quarter about the z-line through (1, 0, 0) and slides 0.3 along z.
  CHECK((forward_kinematics(c, q).t - Vec3(1, -1, 0.3)).norm() < 1e-15);
  Chain s;
  s.add_spherical("ball", Vec3(1, 2, 3));
  Rng rng(55);
  for (int t = 0; t < 50; ++t) {
    const Eigen::Vector3d q3(rng.uniform(-3, 3), rng.uniform(-1.5, 1.5), rng.uniform(-3, 3));
    CHECK((forward_kinematics(s, q3) * Vec3(1, 2, 3) - Vec3(1, 2, 3)).norm() < 1e-14);  // the centre stays
  }
  Chain p;
  p.add_planar("slide", Vec3(0, 0, 1), Vec3::Zero());
  const Eigen::Vector3d q3(0.4, -0.2, 1.0);
  const SE3<double> T = forward_kinematics(p, q3);
  CHECK(std::abs(T.t.z()) < 1e-15);                             // stays in the plane
  CHECK((T.R * Vec3::UnitZ() - Vec3::UnitZ()).norm() < 1e-15);  // normal kept
  CHECK(dexterity(p, q3).min_singular_value > 0);
}

TEST_CASE("robot files: clear errors", "[kinematics]") {
  auto error = [](auto f) {
    try {
      f();
    } catch (const io::LoadError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error([] { parsers::read_urdf(kData + "missing.urdf"); }).find("no such file") != std::string::npos);
  CHECK(error([] { parsers::read_urdf(kData + "ur5.urdf", "base_link", "nolink"); }).find("no link named 'nolink'") != std::string::npos);
  CHECK(error([] { parsers::read_urdf(kData + "ur5.urdf", "link3", "link1"); }).find("not an ancestor") != std::string::npos);
  CHECK(error([] { parsers::read_robot(kData + "box.3mf"); }).find("unknown robot format") != std::string::npos);
}

TEST_CASE("IK through Ipopt with joint limits reaches random poses", "[kinematics][ik]") {
  Rng rng(56);
  const Chain chain = parsers::read_urdf(kData + "iiwa14.urdf");
  const Eigen::VectorXd mid = Eigen::VectorXd::Zero(7);
  IkOptions opt;
  opt.timeout_ms = 0;
  opt.restarts = 10;
  int solved = 0;
  const int trials = 40;
  for (int t = 0; t < trials; ++t) {
    const SE3<double> goal = forward_kinematics(chain, random_q(chain, rng));
    const IkResult r = ik_ipopt(chain, goal, mid, opt);
    if (!r.success) continue;
    ++solved;
    CHECK(r.method == "ipopt");
    CHECK(pose_distance(forward_kinematics(chain, r.q), goal) < 1e-5);
    for (std::size_t i = 0; i < chain.dof(); ++i) {
      CHECK(r.q(Eigen::Index(i)) >= chain.joints[i].lower);
      CHECK(r.q(Eigen::Index(i)) <= chain.joints[i].upper);
    }
  }
  CHECK(solved >= trials * 9 / 10);
}

TEST_CASE("a seed weight chooses among exact solutions: the residual stays under the tolerance, nearer the seed", "[kinematics][ik]") {
  // The iiwa14 is redundant (7 joints for 6 constraints): its solutions for a pose form a curve,
  // and the weight picks the one nearest the seed without leaving it (it used to trade accuracy:
  // residuals of 5e-4 to 1.5e-2 for any weight > 0).
  Rng rng(57);
  const Chain chain = parsers::read_urdf(kData + "iiwa14.urdf");
  IkOptions plain;
  plain.timeout_ms = 0;
  IkOptions weighted = plain;
  weighted.seed_weight = 1;
  int nearer = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q_goal = random_q(chain, rng), seed = random_q(chain, rng);
    const SE3<double> goal = forward_kinematics(chain, q_goal);
    const IkResult a = ik_ipopt(chain, goal, seed, plain), b = ik_ipopt(chain, goal, seed, weighted);
    REQUIRE(b.success);
    CHECK(pose_error(goal, forward_kinematics(chain, b.q)).coeffs.norm() < plain.max_residual);  // recomputed, not reported
    CHECK((b.q - seed).norm() <= (a.q - seed).norm() + 1e-9);
    if ((b.q - seed).norm() < (a.q - seed).norm() - 1e-3) ++nearer;
  }
  CHECK(nearer >= trials / 2);  // on a redundant arm the weight moves most solutions measurably
}

TEST_CASE("position-only IK: a planar two-link arm reaches a point, as the law of cosines says", "[kinematics][ik]") {
  // Links of 1 and 0.7 along x, both joints about z; the tool at the end of the second.
  Chain arm;
  arm.joints.push_back(Joint::revolute("shoulder", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()));
  arm.joints.push_back(Joint::revolute("elbow", Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, 0, 0)));
  arm.home = SE3<double>(Matrix3<double>::Identity(), Eigen::Vector3d(1.7, 0, 0));
  IkOptions opt;
  opt.position_only = true;
  opt.timeout_ms = 0;
  Rng rng(58);
  for (int t = 0; t < 50; ++t) {
    // A reachable point: radius in (0.3, 1.7), any direction.
    const double rho = 0.31 + 1.38 * rng.uniform(0, 1), phi = rng.uniform(-M_PI, M_PI);
    const Eigen::Vector3d p(rho * std::cos(phi), rho * std::sin(phi), 0);
    const SE3<double> goal(Matrix3<double>::Identity(), p);
    const IkResult r = ik_newton(arm, goal, Eigen::Vector2d(0.1, 0.2), opt);
    REQUIRE(r.success);
    CHECK((forward_kinematics(arm, r.q).t - p).norm() < 1e-5);
    // The elbow angle of the law of cosines, up to its sign (elbow up or down).
    const double c2 = (rho * rho - 1 - 0.49) / (2 * 0.7);
    CHECK(std::abs(std::cos(r.q(1)) - c2) < 1e-5);
  }
  // The full pose of that arm is over-constrained: an orientation it cannot take is not "solved".
  IkOptions pose;
  pose.timeout_ms = 0;
  const SE3<double> tilted(Matrix3<double>(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX())), Eigen::Vector3d(1, 0.5, 0));
  CHECK_FALSE(ik_newton(arm, tilted, Eigen::Vector2d(0.1, 0.2), pose).success);
}

TEST_CASE("weighted IK reports the weighted residual, and an exhausted budget says so", "[kinematics][ik]") {
  Rng rng(59);
  const Chain ur5 = parsers::read_urdf(kData + "ur5.urdf");
  IkOptions opt;
  opt.timeout_ms = 0;
  opt.weights << 2, 2, 2, 0.5, 0.5, 0.5;
  const SE3<double> goal = forward_kinematics(ur5, random_q(ur5, rng));
  const IkResult r = ik_newton(ur5, goal, Eigen::VectorXd::Zero(6), opt);
  REQUIRE(r.success);
  CHECK(r.residual == Approx(opt.weights.cwiseProduct(pose_error(goal, forward_kinematics(ur5, r.q)).coeffs).norm()).margin(1e-15));
  // A pose 100 m away within 0.01 ms: no solution, and timed out.
  IkOptions hurry;
  hurry.timeout_ms = 0.01;
  const SE3<double> far(Matrix3<double>::Identity(), Eigen::Vector3d(100, 0, 0));
  const IkResult f = ik_newton(ur5, far, Eigen::VectorXd::Zero(6), hurry);
  CHECK_FALSE(f.success);
  CHECK(f.timed_out);
  IkOptions patient;
  patient.timeout_ms = 0;
  patient.restarts = 2;
  const IkResult g = ik_newton(ur5, far, Eigen::VectorXd::Zero(6), patient);
  CHECK_FALSE(g.success);
  CHECK_FALSE(g.timed_out);  // it failed for want of a solution, not of time
}
