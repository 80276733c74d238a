// Benchmark of the SE(3) core: ns per operation over 10⁶ random elements, side by side with
// KDL (and DART when built with it), in one run, with the accuracy of each near θ = 0 and π.
//   build/bin/reuleaux_bench_lie [count]
#include <reuleaux/lie/dexp.hpp>
#include <reuleaux/lie/screw.hpp>

#include <kdl/frames.hpp>
#ifdef REULEAUX_HAVE_DART
#include <dart/math/Geometry.hpp>
#endif

#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace reuleaux;
using Clock = std::chrono::steady_clock;

namespace {

template <class F>
double ns_per(std::size_t n, F&& f) {
  f(std::size_t(0));  // warm
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < n; ++i) f(i);
  return std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / double(n);
}

volatile double sink = 0;

void row(const char* lib, const char* op, double ns) { std::printf("| %-10s | %-22s | %8.1f |\n", lib, op, ns); }

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::stoul(argv[1]) : 1000000;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, M_PI);
  std::vector<Twist<double>> twists(n);
  std::vector<SE3<double>> motions(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d w = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized() * U(rng);
    twists[i] = Twist<double>(w, Eigen::Vector3d(N(rng), N(rng), N(rng)));
    motions[i] = exp(twists[i]);
  }
  std::printf("SE(3) operations, %zu random elements (angles uniform in [0, π)), one thread\n\n", n);
  std::printf("| library    | operation              | ns / op  |\n|---|---|---|\n");
  // Every exp and log row consumes its whole result (all 12 entries, all 6 coefficients): with
  // one entry only, an inlined implementation would have the rest dropped by the compiler.
  row("reuleaux", "SE3 exp", ns_per(n, [&](std::size_t i) {
        const SE3<double> g = exp(twists[i]);
        sink = sink + g.R.sum() + g.t.sum();
      }));
  row("reuleaux", "SE3 log", ns_per(n, [&](std::size_t i) { sink = sink + log(motions[i]).coeffs.sum(); }));
  row("reuleaux", "SE3 compose", ns_per(n, [&](std::size_t i) { sink = sink + (motions[i] * motions[n - 1 - i]).t.x(); }));
  row("reuleaux", "Ad (6x6 matrix)", ns_per(n, [&](std::size_t i) { sink = sink + Ad(motions[i])(5, 0); }));
  row("reuleaux", "Ad s (no matrix)", ns_per(n, [&](std::size_t i) { sink = sink + transform(motions[i], twists[n - 1 - i]).coeffs(4); }));
  row("reuleaux", "dexp", ns_per(n, [&](std::size_t i) { sink = sink + dexp(twists[i])(4, 1); }));
  row("reuleaux", "dexp inverse", ns_per(n, [&](std::size_t i) { sink = sink + dexp_inverse(twists[i])(4, 1); }));

  // KDL: frames as rotation + vector. Its nearest analogues: Rot(axis·angle) for the rotation
  // exponential, GetRot() for the rotation log, Frame * Frame, Frame * Twist (the adjoint action).
  std::vector<KDL::Frame> kf(n);
  std::vector<KDL::Twist> kt(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& g = motions[i];
    kf[i] = KDL::Frame(KDL::Rotation(g.R(0, 0), g.R(0, 1), g.R(0, 2), g.R(1, 0), g.R(1, 1), g.R(1, 2), g.R(2, 0), g.R(2, 1), g.R(2, 2)),
                       KDL::Vector(g.t.x(), g.t.y(), g.t.z()));
    kt[i] = KDL::Twist(KDL::Vector(twists[i].v().x(), twists[i].v().y(), twists[i].v().z()),
                       KDL::Vector(twists[i].omega().x(), twists[i].omega().y(), twists[i].omega().z()));
  }
  row("KDL 1.5", "SO3 exp (Rot)", ns_per(n, [&](std::size_t i) {
        sink = sink + [&] {
          const KDL::Rotation r = KDL::Rotation::Rot(kt[i].rot, kt[i].rot.Norm());
          double s = 0;
          for (double x : r.data) s += x;
          return s;
        }();
      }));
  row("reuleaux", "SO3 exp", ns_per(n, [&](std::size_t i) { sink = sink + exp(Eigen::Vector3d(twists[i].omega())).R.sum(); }));
  row("KDL 1.5", "SO3 log (GetRot)", ns_per(n, [&](std::size_t i) {
        sink = sink + [&] {
          const KDL::Vector v = kf[i].M.GetRot();
          return v.x() + v.y() + v.z();
        }();
      }));
  // From an array of rotations, as KDL's from its frames' rotations: a copy out of the SE3 made
  // just before the call costs more than the log (its stores cannot be forwarded to the loads).
  std::vector<SO3<double>> rotations(n);
  for (std::size_t i = 0; i < n; ++i) rotations[i] = motions[i].rotation();
  row("reuleaux", "SO3 log", ns_per(n, [&](std::size_t i) { sink = sink + log(rotations[i]).sum(); }));
  row("KDL 1.5", "SE3 compose", ns_per(n, [&](std::size_t i) { sink = sink + (kf[i] * kf[n - 1 - i]).p.x(); }));
  row("KDL 1.5", "Ad s (Frame * Twist)", ns_per(n, [&](std::size_t i) { sink = sink + (kf[i] * kt[n - 1 - i]).vel.x(); }));

#ifdef REULEAUX_HAVE_DART
  std::vector<Eigen::Vector6d> dt(n);
  std::vector<Eigen::Isometry3d> dg(n);
  for (std::size_t i = 0; i < n; ++i) {
    dt[i] = twists[i].coeffs;  // DART orders (ω, v) too
    dg[i].matrix() = motions[i].matrix();
  }
  row("DART 6", "SE3 exp (expMap)", ns_per(n, [&](std::size_t i) { sink = sink + dart::math::expMap(dt[i]).matrix().topRows<3>().sum(); }));
  row("DART 6", "SE3 log (logMap)", ns_per(n, [&](std::size_t i) { sink = sink + dart::math::logMap(dg[i]).sum(); }));
  row("DART 6", "SE3 compose", ns_per(n, [&](std::size_t i) { sink = sink + (dg[i] * dg[n - 1 - i]).translation().x(); }));
  row("DART 6", "Ad s (AdT)", ns_per(n, [&](std::size_t i) { sink = sink + dart::math::AdT(dg[i], dt[n - 1 - i])(4); }));
#endif

  // Accuracy near 0 and near π: max |log(exp(s)) − s| and max |exp(log(T)) − T| over 10⁴ each.
  std::printf("\nAccuracy (max abs error over 10^4 elements per set)\n\n| library | set | log(exp(s)) − s | exp(log(T)) − T |\n|---|---|---|---|\n");
  struct Set {
    const char* name;
    double lo, hi;
  };
  for (const Set set : {Set{"θ ∈ [1e-12, 1e-4]", 1e-12, 1e-4}, Set{"θ ∈ [π−1e-4, π−1e-9]", M_PI - 1e-4, M_PI - 1e-9}}) {
    double e_alg = 0, e_grp = 0, k_alg = 0;
    [[maybe_unused]] double d_alg = 0, d_grp = 0;
    std::uniform_real_distribution<double> A(std::log(set.lo), std::log(set.hi)), B(set.lo, set.hi);
    for (int i = 0; i < 10000; ++i) {
      const double th = set.lo < 1 ? std::exp(A(rng)) : B(rng);
      const Eigen::Vector3d w = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized() * th;
      const Twist<double> s(w, Eigen::Vector3d(N(rng), N(rng), N(rng)));
      const SE3<double> g = exp(s);
      e_alg = std::max(e_alg, (log(g).coeffs - s.coeffs).cwiseAbs().maxCoeff());
      e_grp = std::max(e_grp, (exp(log(g)).matrix() - g.matrix()).cwiseAbs().maxCoeff());
      const KDL::Rotation R(g.R(0, 0), g.R(0, 1), g.R(0, 2), g.R(1, 0), g.R(1, 1), g.R(1, 2), g.R(2, 0), g.R(2, 1), g.R(2, 2));
      const KDL::Vector kw = R.GetRot();
      k_alg = std::max({k_alg, std::abs(kw.x() - w.x()), std::abs(kw.y() - w.y()), std::abs(kw.z() - w.z())});
#ifdef REULEAUX_HAVE_DART
      Eigen::Isometry3d T;
      T.matrix() = g.matrix();
      const Eigen::Vector6d l = dart::math::logMap(T);
      d_alg = std::max(d_alg, (l - s.coeffs).cwiseAbs().maxCoeff());
      d_grp = std::max(d_grp, (dart::math::expMap(l).matrix() - g.matrix()).cwiseAbs().maxCoeff());
#endif
    }
    std::printf("| reuleaux | %s | %.2e | %.2e |\n", set.name, e_alg, e_grp);
    std::printf("| KDL (rotation only) | %s | %.2e | – |\n", set.name, k_alg);
#ifdef REULEAUX_HAVE_DART
    std::printf("| DART | %s | %.2e | %.2e |\n", set.name, d_alg, d_grp);
#endif
  }
  std::printf("\n(sink %g)\n", double(sink));
  return 0;
}
