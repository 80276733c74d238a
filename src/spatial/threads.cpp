#include <reuleaux/spatial/threads.hpp>

#include <algorithm>
#include <atomic>
#include <thread>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace reuleaux::spatial {
namespace {
std::atomic<int> requested{0};
}  // namespace

void set_threads(int n) {
  requested = std::max(0, n);
#ifdef _OPENMP
  omp_set_num_threads(threads());  // the loops without their own num_threads clause
#endif
}

int threads() {
  const int n = requested;
  return n > 0 ? n : int(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace reuleaux::spatial
