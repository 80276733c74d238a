#include "huge_pages.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace reuleaux::cli {

void reexec_with_huge_pages(char** argv) {
#ifdef __linux__
  if (std::getenv("GLIBC_TUNABLES") != nullptr) return;  // the user's own (or ours, after the exec)
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  const std::string mode{std::istreambuf_iterator<char>(thp), {}};
  if (mode.find("[madvise]") == std::string::npos) return;
  if (::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  ::unsetenv("GLIBC_TUNABLES");  // the exec failed: go on as we are
#else
  (void)argv;
#endif
}

}  // namespace reuleaux::cli
