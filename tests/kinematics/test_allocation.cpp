// Forward kinematics, Jacobians and inverse-kinematics iterations allocate nothing once their
// ChainData exists: counted by replacing the global operator new for this test program.
#include <catch2/catch.hpp>

#include <reuleaux/kinematics/parsers/robot.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// Every replaceable form but the aligned ones, so that no pair mixes ours with the library's (a
// mismatch AddressSanitizer reports).
void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (counting) ++allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace {
template <class F>
long allocations_in(F&& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations;
}
}  // namespace

using namespace reuleaux;

TEST_CASE("FK, the Jacobian and IK iterations allocate nothing with a ChainData", "[kinematics][allocation]") {
  const Chain ur5 = parsers::read_robot(std::string(REULEAUX_SOURCE_DIR) + "/tests/data/ur5.urdf");
  ChainData data(ur5);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -1, 1);
  SE3<double> T;
  CHECK(allocations_in([&] {
          for (int i = 0; i < 1000; ++i) T = forward_kinematics(ur5, q, data);
        }) == 0);
  CHECK(T.matrix().isApprox(forward_kinematics(ur5, q).matrix()));
  CHECK(data.jacobian.isApprox(jacobian_space(ur5, q)));
  // An IK run allocates for its result and its ChainData, not per iteration: 3 and 60 iterations
  // from a far seed cost the same.
  const SE3<double> goal = forward_kinematics(ur5, Eigen::VectorXd::Constant(6, 0.4));
  IkOptions few, many;
  few.max_iterations = 3, many.max_iterations = 60;
  few.restarts = many.restarts = 0;
  few.timeout_ms = many.timeout_ms = 0;
  const Eigen::VectorXd seed = Eigen::VectorXd::Constant(6, -0.8);
  IkResult a, b;
  const long n_few = allocations_in([&] { a = ik_newton(ur5, goal, seed, few); });
  const long n_many = allocations_in([&] { b = ik_newton(ur5, goal, seed, many); });
  CHECK(b.iterations > a.iterations);
  CHECK(n_many == n_few);
}
