#include "kinematics_commands.hpp"

#include "args.hpp"

#include <reuleaux/kinematics/ik_ipopt.hpp>
#include <reuleaux/kinematics/parsers/robot.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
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
    if (!m.allFinite()) throw std::invalid_argument("--pose: not finite");
    if ((R.transpose() * R - Matrix3<double>::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0)
      throw std::invalid_argument("--pose: the 3×3 block is not a rotation");
    // A rigid motion's last row is (0, 0, 0, 1); (0, 0, 0, 2) would be a scaling in homogeneous form.
    if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      throw std::invalid_argument("--pose: the last row of a rigid motion is 0,0,0,1 (got " + [&] {
        std::ostringstream t;
        t << m(3, 0) << "," << m(3, 1) << "," << m(3, 2) << "," << m(3, 3);
        return t.str();
      }() + ")");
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
  auto* pose = c->add_option("--pose", o.pose, "Goal: 16 numbers (row-major 4×4) or x,y,z,qw,qx,qy,qz");
  auto* position = c->add_option("--position", o.position, "Goal for the tool point alone, x,y,z: any orientation will do");
  pose->excludes(position);
  c->add_option("--weights", o.weights,
                "Six weights of the pose error's components, rotation (ω) first: wx,wy,wz,vx,vy,vz (0 frees a component; default all 1)")
      ->excludes(position);
  c->add_option("--seed", o.seed, "Start configuration (default: the middle of the limits)");
  c->add_option("--method", o.method,
                "newton (damped least squares, random restarts), ode (integrate J q' = s along the screw path) or "
                "ipopt (an exact solution, then Ipopt moves it along the solutions to the one nearest the seed, with --seed-weight > 0)")
      ->capture_default_str()
      ->check(CLI::IsMember({"newton", "ode", "ipopt"}));
  c->add_option("--seed-weight", o.seed_weight, "ipopt: weight of ½|q − seed|² among the exact solutions (it never costs accuracy)")
      ->capture_default_str();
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
    // A configuration outside the joint limits is computed, as asked, and said.
    json outside = json::array();
    for (std::size_t k = 0; k < chain.joints.size(); ++k) {
      const Joint& j = chain.joints[k];
      const double x = q(Eigen::Index(k));
      if (j.continuous || !(x < j.lower || x > j.upper)) continue;
      outside.push_back({{"joint", j.name}, {"value", x}, {"lower", j.lower}, {"upper", j.upper}});
      std::cerr << "reuleaux fk: warning: joint " << j.name << " at " << x << " is outside its limits [" << j.lower << ", " << j.upper << "]\n";
    }
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    const SE3<double> T = forward_kinematics(chain, q, J);
    const Dexterity d = dexterity(chain, q);
    if (o.json) {
      std::cout << json{{"pose", matrix_json(T.matrix())},
                        {"jacobian_space", matrix_json(J)},
                        {"manipulability", d.manipulability},
                        {"min_singular_value", d.min_singular_value},
                        {"outside_limits", outside}}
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
    if (o.pose.empty() == o.position.empty()) throw std::invalid_argument("give the goal as --pose or as --position");
    IkOptions opt;
    SE3<double> goal;
    if (!o.position.empty()) {
      const auto p = numbers(o.position, "--position");
      if (p.size() != 3 || !std::isfinite(p[0] + p[1] + p[2])) throw std::invalid_argument("--position: give x,y,z");
      goal = SE3<double>(Matrix3<double>::Identity(), Eigen::Vector3d(p[0], p[1], p[2]));
      opt.position_only = true;
    } else {
      goal = parse_pose(o.pose);
    }
    if (!o.weights.empty()) {
      const auto w = numbers(o.weights, "--weights");
      if (w.size() != 6 || std::any_of(w.begin(), w.end(), [](double x) { return !(x >= 0) || !std::isfinite(x); }) ||
          std::all_of(w.begin(), w.end(), [](double x) { return x == 0; }))
        throw std::invalid_argument("--weights: give six weights ≥ 0, not all 0 (wx,wy,wz,vx,vy,vz)");
      opt.weights = Eigen::Map<const Vector6<double>>(w.data());
    }
    Eigen::VectorXd seed = middle_of_limits(chain);
    if (!o.seed.empty()) seed = joint_vector(o.seed, chain, "--seed");
    opt.max_residual = o.max_residual;
    opt.timeout_ms = o.timeout_ms;
    opt.seed_weight = o.seed_weight;
    opt.table_on_failure = true;
    const IkResult r = o.method == "ode"     ? ik_screw_path(chain, goal, seed, opt)
                       : o.method == "ipopt" ? ik_ipopt(chain, goal, seed, opt)
                                             : ik_newton(chain, goal, seed, opt);
    if (o.json) {
      std::cout << json{{"success", r.success},   {"q", std::vector<double>(r.q.data(), r.q.data() + r.q.size())},
                        {"residual", r.residual}, {"iterations", r.iterations},
                        {"method", r.method},     {"timed_out", r.timed_out}}
                       .dump()
                << "\n";
    } else {
      std::cout << (r.success ? "solved" : "no solution found") << " (" << r.method << ", " << r.iterations << " iterations, residual " << r.residual
                << ")\nq = " << r.q.transpose() << "\n";
    }
    if (r.timed_out)
      std::cerr << "reuleaux ik: the time budget of " << o.timeout_ms << " ms ran out before a solution was found (--timeout; 0: none)\n";
    return r.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "reuleaux ik: " << with_flags(e.what()) << "\n";
    return 2;
  }
}

}  // namespace reuleaux::cli
