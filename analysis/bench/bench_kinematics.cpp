// Kinematics benchmark, TRAC-IK's protocol: random configurations within the limits, their poses
// as goals, solved from the mid-limit seed with tolerance 1e-5 and a 5 ms budget; FK and
// FK + Jacobian times; side by side with KDL (ChainFkSolverPos_recursive, ChainJntToJacSolver,
// ChainIkSolverPos_NR_JL) on the same chains in the same run.
//   build/bin/reuleaux_bench_kinematics [samples]
#include <reuleaux/kinematics/ik_ipopt.hpp>
#include <reuleaux/kinematics/parsers/robot.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <tuple>

using namespace reuleaux;
using Clock = std::chrono::steady_clock;

namespace {
volatile double sink = 0;
double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

/// KDL's chain from ours (joint i rotates about its screw's axis; segments carry the home offsets).
KDL::Chain to_kdl(const Chain& c) {
  KDL::Chain k;
  SE3<double> prev;  // frame of the previous segment's tip at zero
  for (const Joint& j : c.joints) {
    // A joint frame at the point of the axis nearest the origin, z along the axis.
    const Screw<double> sc = screw_of_twist(j.screw);
    const Eigen::Vector3d z = sc.direction;  // the axis, or the direction of a translation
    const Eigen::Vector3d x = -perpendicular_basis(z).first;
    Matrix3<double> R;
    R << x, z.cross(x), z;
    const SE3<double> frame(R, sc.translation ? prev.t : sc.point);
    const SE3<double> rel = prev.inverse() * frame;
    auto kf = [](const SE3<double>& g) {
      return KDL::Frame(KDL::Rotation(g.R(0, 0), g.R(0, 1), g.R(0, 2), g.R(1, 0), g.R(1, 1), g.R(1, 2), g.R(2, 0), g.R(2, 1), g.R(2, 2)),
                        KDL::Vector(g.t.x(), g.t.y(), g.t.z()));
    };
    // Segment: fixed offset to the joint frame, then the joint; its tip is the joint frame.
    k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), kf(rel)));
    k.addSegment(KDL::Segment(KDL::Joint(j.type == JointType::prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ)));
    prev = frame;
  }
  const SE3<double> tool = prev.inverse() * c.home;
  k.addSegment(
      KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Rotation(tool.R(0, 0), tool.R(0, 1), tool.R(0, 2), tool.R(1, 0), tool.R(1, 1),
                                                                          tool.R(1, 2), tool.R(2, 0), tool.R(2, 1), tool.R(2, 2)),
                                                            KDL::Vector(tool.t.x(), tool.t.y(), tool.t.z()))));
  return k;
}

struct Summary {
  int solved = 0, n = 0;
  std::vector<double> t;
};
void print(const char* arm, const char* solver, Summary s) {
  std::sort(s.t.begin(), s.t.end());
  double mean = 0;
  for (double x : s.t) mean += x;
  mean /= double(s.t.size());
  std::printf("| %s | %s | %.2f %% | %.3f | %.3f | %.3f |\n", arm, solver, 100.0 * s.solved / s.n, mean / 1000, s.t[s.t.size() / 2] / 1000,
              s.t[std::size_t(0.95 * double(s.t.size() - 1))] / 1000);
}

}  // namespace

int main(int argc, char** argv) {
  const int samples = argc > 1 ? std::atoi(argv[1]) : 10000;
  std::printf("| arm | operation | reuleaux (µs) | KDL (µs) | ratio KDL / reuleaux |\n|---|---|---|---|---|\n");
  std::vector<std::pair<std::string, std::string>> arms = {{"UR5", "tests/data/ur5.urdf"}, {"iiwa14", "tests/data/iiwa14.urdf"}};
  std::vector<std::tuple<std::string, Summary, Summary, Summary>> ik_rows;
  std::vector<double> table_ms;
  std::vector<std::pair<std::string, Summary>> ipopt_rows;
  for (const auto& [name, file] : arms) {
    const Chain chain = parsers::read_robot(file);
    const KDL::Chain kc = to_kdl(chain);
    const unsigned n = unsigned(chain.dof());
    KDL::ChainFkSolverPos_recursive fk(kc);
    KDL::ChainJntToJacSolver jac(kc);
    std::mt19937 rng(7);
    std::vector<Eigen::VectorXd> qs(static_cast<std::size_t>(samples));
    Eigen::VectorXd lo(n), hi(n);
    for (unsigned i = 0; i < n; ++i) lo(i) = chain.joints[i].lower, hi(i) = chain.joints[i].upper;
    for (auto& q : qs) {
      q.resize(n);
      for (unsigned i = 0; i < n; ++i) q(i) = std::uniform_real_distribution<double>(lo(i), hi(i))(rng);
    }
    // Sanity: the two chains agree.
    {
      KDL::JntArray kq(n);
      kq.data = qs[0];
      KDL::Frame f;
      fk.JntToCart(kq, f);
      const SE3<double> T = forward_kinematics(chain, qs[0]);
      if (std::abs(f.p.x() - T.t.x()) + std::abs(f.p.y() - T.t.y()) + std::abs(f.p.z() - T.t.z()) > 1e-9) std::abort();
    }
    const int reps = 20;
    auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r)
      for (const auto& q : qs) sink = sink + forward_kinematics(chain, q).t.x();
    const double ours_fk = us(t0, Clock::now()) / (reps * samples);
    KDL::JntArray kq(n);
    KDL::Frame f;
    t0 = Clock::now();
    for (int r = 0; r < reps; ++r)
      for (const auto& q : qs) {
        kq.data = q;
        fk.JntToCart(kq, f);
        sink = sink + f.p.x();
      }
    const double kdl_fk = us(t0, Clock::now()) / (reps * samples);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
    t0 = Clock::now();
    for (int r = 0; r < reps; ++r)
      for (const auto& q : qs) sink = sink + forward_kinematics(chain, q, J).t.x() + J(3, 1);
    const double ours_fkj = us(t0, Clock::now()) / (reps * samples);
    KDL::Jacobian kj(n);
    t0 = Clock::now();
    for (int r = 0; r < reps; ++r)
      for (const auto& q : qs) {
        kq.data = q;
        fk.JntToCart(kq, f);
        jac.JntToJac(kq, kj);
        sink = sink + f.p.x() + kj(3, 1);
      }
    const double kdl_fkj = us(t0, Clock::now()) / (reps * samples);
    std::printf("| %s | FK | %.3f | %.3f | %.1f× |\n", name.c_str(), ours_fk, kdl_fk, kdl_fk / ours_fk);
    std::printf("| %s | FK + Jacobian | %.3f | %.3f | %.1f× |\n", name.c_str(), ours_fkj, kdl_fkj, kdl_fkj / ours_fkj);

    // IK, TRAC-IK's protocol.
    const Eigen::VectorXd mid = 0.5 * (lo + hi);
    Summary ours, tabled, kdl;
    // The seed table is built from a random stream of its own, not the goals' (seed 7): no
    // goal's configuration is in it. Its cost is paid once per chain and reported.
    const auto tb = Clock::now();
    const IkSeedTable table = make_seed_table(chain, 4096, 20261217);
    table_ms.push_back(us(tb, Clock::now()) / 1000);
    IkOptions opt;
    opt.max_residual = 1e-5;
    opt.timeout_ms = 5;
    KDL::ChainIkSolverVel_pinv vel(kc);
    KDL::JntArray kmin(n), kmax(n), kseed(n), kout(n);
    kmin.data = lo, kmax.data = hi, kseed.data = mid;
    KDL::ChainIkSolverPos_NR_JL nrjl(kc, kmin, kmax, fk, vel, 100, 1e-5);
    for (const auto& q : qs) {
      const SE3<double> goal = forward_kinematics(chain, q);
      auto a = Clock::now();
      const IkResult r = ik_newton(chain, goal, mid, opt);
      auto b = Clock::now();
      ours.t.push_back(us(a, b));
      ++ours.n;
      if (r.success) ++ours.solved;
      IkOptions with_table = opt;
      with_table.table = &table;
      a = Clock::now();
      const IkResult rt = ik_newton(chain, goal, mid, with_table);
      b = Clock::now();
      tabled.t.push_back(us(a, b));
      ++tabled.n;
      if (rt.success) ++tabled.solved;
      kq.data = q;
      fk.JntToCart(kq, f);
      a = Clock::now();
      const int rc = nrjl.CartToJnt(kseed, f, kout);
      b = Clock::now();
      kdl.t.push_back(us(a, b));
      ++kdl.n;
      if (rc >= 0) ++kdl.solved;
    }
    ik_rows.emplace_back(name, ours, tabled, kdl);
    // Ipopt on the first 200 goals (it is an NLP solver, not meant for 5 ms budgets).
    Summary nlp;
    for (int i = 0; i < std::min(samples, 200); ++i) {
      const SE3<double> goal = forward_kinematics(chain, qs[std::size_t(i)]);
      const auto a = Clock::now();
      const IkResult r = ik_ipopt(chain, goal, mid, opt);
      nlp.t.push_back(us(a, Clock::now()));
      ++nlp.n;
      if (r.success) ++nlp.solved;
    }
    ipopt_rows.emplace_back(name, nlp);
  }
  std::printf(
      "\nIK, %d random reachable poses per arm, mid-limit seed, tolerance 1e-5, 5 ms budget (ours)\n\n"
      "| arm | solver | success | mean (ms) | median (ms) | p95 (ms) |\n|---|---|---|---|---|---|\n",
      samples);
  for (std::size_t a = 0; a < ik_rows.size(); ++a) {
    const auto& [arm, ours, tabled, kdl] = ik_rows[a];
    print(arm.c_str(), "reuleaux ik_newton (DLS, exact dexp⁻¹ error Jacobian, restarts)", ours);
    char label[160];
    std::snprintf(label, sizeof label, "reuleaux ik_newton, then the 8 nearest of a 4096-pose seed table (built once: %.1f ms)", table_ms[a]);
    print(arm.c_str(), label, tabled);
    print(arm.c_str(), "KDL ChainIkSolverPos_NR_JL (100 iterations, no restarts)", kdl);
  }
  for (const auto& [arm, nlp] : ipopt_rows) print(arm.c_str(), "reuleaux ik_ipopt (first 200 goals)", nlp);
  std::printf("\n(sink %g)\n", double(sink));
}
