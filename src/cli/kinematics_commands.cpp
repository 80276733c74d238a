#include "kinematics_commands.hpp"

#include "args.hpp"

#include <reuleaux/kinematics/ik_ipopt.hpp>
#include <reuleaux/kinematics/parsers/robot.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <sstream>

namespace reuleaux::cli {
namespace {

using nlohmann::json;

Eigen::VectorXd joint_vector(const std::string& s, const Chain& c, const std::string& what) {
  const auto v = numbers(s, what);
  if (v.size() != c.dof())
    throw std::invalid_argument(what + ": " + std::to_string(v.size()) + " values for a chain of " + std::to_string(c.dof()) + " joints");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
}

SE3<double> parse_pose(const std::string& s) {
  const auto v = numbers(s, "--pose");
  if (v.size() == 16) {
    Matrix4<double> m;
    for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = v[std::size_t(i)];
    const Matrix3<double> R = m.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Matrix3<double>::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0)
      throw std::invalid_argument("--pose: the 3×3 block is not a rotation");
    return SE3<double>(m);
  }
  if (v.size() == 7) {
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (!(q.norm() > 0)) throw std::invalid_argument("--pose: zero quaternion");
    return SE3<double>(Matrix3<double>(q.normalized().toRotationMatrix()), Eigen::Vector3d(v[0], v[1], v[2]));
  }
  throw std::invalid_argument("--pose takes 16 numbers (row-major 4×4) or 7 (x,y,z,qw,qx,qy,qz), got " + std::to_string(v.size()));
}

json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}

void add_robot(CLI::App* c, RobotOptions& o) {
  c->add_option("ROBOT", o.robot, "URDF (.urdf) or JSON chain (.json, can hold helical joints)")->required();
  c->add_option("--base", o.base, "URDF link the chain starts at (default: the root)");
  c->add_option("--tip", o.tip, "URDF link the chain ends at (default: the only leaf)");
  c->add_flag("--json", o.json, "Print JSON");
}

}  // namespace

void add_fk(CLI::App& app, RobotOptions& o) {
  auto* c = app.add_subcommand("fk", "Forward kinematics: the tool pose and the spatial Jacobian at joint values");
  add_robot(c, o);
  c->add_option("--q", o.q, "Joint values, comma-separated (rad for revolute and helical, length units for prismatic)")->required();
  c->footer(
      "Example:\n  reuleaux fk tests/data/ur5.urdf --q 0,-1.57,1.57,0,0,0 --json\n"
      "Output: pose (4×4, row-major rows) and jacobian_space (6 rows, ω first, reference point the base origin).");
}

void add_ik(CLI::App& app, RobotOptions& o) {
  auto* c = app.add_subcommand("ik", "Inverse kinematics: joint values that put the tool at a pose, within the joint limits");
  add_robot(c, o);
  c->add_option("--pose", o.pose, "Goal: 16 numbers (row-major 4×4) or x,y,z,qw,qx,qy,qz")->required();
  c->add_option("--seed", o.seed, "Start configuration (default: the middle of the limits)");
  c->add_option("--method", o.method,
                "newton (damped least squares, random restarts), ode (integrate J q' = s along the screw path) or "
                "ipopt (bound-constrained NLP; --seed-weight prefers solutions near the seed)")
      ->capture_default_str()
      ->check(CLI::IsMember({"newton", "ode", "ipopt"}));
  c->add_option("--seed-weight", o.seed_weight, "ipopt: weight of ½|q − seed|² in the objective")->capture_default_str();
  c->add_option("--max-residual", o.max_residual,
                "Success when the twist error |log(T_goal T(q)^-1)| is below this (radians and robot length units, mixed as TRAC-IK does)")
      ->capture_default_str();
  c->add_option("--timeout", o.timeout_ms, "Time budget in milliseconds (0: none)")->capture_default_str();
  c->footer(
      "Example:\n  reuleaux ik tests/data/ur5.urdf --pose 0.4,0.1,0.3,0,1,0,0 --json\n"
      "Exit status: 0 when a solution was found, 1 when not, 2 for usage errors.");
}

int run_fk(const RobotOptions& o) {
  try {
    const Chain chain = parsers::read_robot(o.robot, o.base, o.tip);
    const Eigen::VectorXd q = joint_vector(o.q, chain, "--q");
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    const SE3<double> T = forward_kinematics(chain, q, J);
    const Dexterity d = dexterity(chain, q);
    if (o.json) {
      std::cout << json{{"pose", matrix_json(T.matrix())},
                        {"jacobian_space", matrix_json(J)},
                        {"manipulability", d.manipulability},
                        {"min_singular_value", d.min_singular_value}}
                       .dump()
                << "\n";
    } else {
      std::cout << "pose:\n"
                << T.matrix() << "\njacobian_space (rows ω, v):\n"
                << J << "\nmanipulability " << d.manipulability << ", smallest singular value " << d.min_singular_value << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "reuleaux fk: " << with_flags(e.what()) << "\n";
    return 2;
  }
}

int run_ik(const RobotOptions& o) {
  try {
    const Chain chain = parsers::read_robot(o.robot, o.base, o.tip);
    const SE3<double> goal = parse_pose(o.pose);
    Eigen::VectorXd seed = middle_of_limits(chain);
    if (!o.seed.empty()) seed = joint_vector(o.seed, chain, "--seed");
    IkOptions opt;
    opt.max_residual = o.max_residual;
    opt.timeout_ms = o.timeout_ms;
    opt.seed_weight = o.seed_weight;
    opt.table_on_failure = true;
    const IkResult r = o.method == "ode"     ? ik_screw_path(chain, goal, seed, opt)
                       : o.method == "ipopt" ? ik_ipopt(chain, goal, seed, opt)
                                             : ik_newton(chain, goal, seed, opt);
    if (o.json) {
      std::cout << json{{"success", r.success},
                        {"q", std::vector<double>(r.q.data(), r.q.data() + r.q.size())},
                        {"residual", r.residual},
                        {"iterations", r.iterations},
                        {"method", r.method}}
                       .dump()
                << "\n";
    } else {
      std::cout << (r.success ? "solved" : "no solution found") << " (" << r.method << ", " << r.iterations << " iterations, residual " << r.residual
                << ")\nq = " << r.q.transpose() << "\n";
    }
    return r.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "reuleaux ik: " << with_flags(e.what()) << "\n";
    return 2;
  }
}

}  // namespace reuleaux::cli
