// Inverse kinematics of a UR5 read from its URDF: damped Newton on the twist error, with restarts.
//   ur5_ik URDF
#include <reuleaux/kinematics/chain.hpp>
#include <reuleaux/kinematics/parsers/urdf.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: ur5_ik URDF\n");
    return 2;
  }
  using namespace reuleaux;
  const Chain ur5 = parsers::read_urdf(argv[1]);
  // A pose that the arm reaches: its own forward kinematics at a known configuration.
  Eigen::VectorXd q_true(6);
  q_true << 0.3, -1.2, 1.4, -0.6, 1.1, 0.2;
  const SE3<double> goal = forward_kinematics(ur5, q_true);
  IkOptions options;
  options.timeout_ms = 200;
  const IkResult r = ik_newton(ur5, goal, Eigen::VectorXd::Zero(6), options);
  const double error = pose_error(goal, forward_kinematics(ur5, r.q)).coeffs.norm();
  std::printf("success %d after %d iterations, |log(T_goal T(q)^-1)| = %.2g\n", int(r.success), r.iterations, error);
  return r.success && error < 1e-5 ? 0 : 1;
}
