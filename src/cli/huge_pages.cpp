#include "huge_pages.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace reuleaux::cli {

bool worth_huge_pages(char** argv) {
  unsigned long long bytes = 0;
  for (char** a = argv + 1; *a; ++a) {
    struct stat st {};
    if (::stat(*a, &st) != 0) continue;
    if (S_ISDIR(st.st_mode)) return true;
    if (S_ISREG(st.st_mode)) bytes += static_cast<unsigned long long>(st.st_size);
  }
  return bytes >= kHugePagesMinBytes;
}

void reexec_with_huge_pages(char** argv) {
#ifdef __linux__
  if (std::getenv("GLIBC_TUNABLES") != nullptr) return;  // the user's own (or ours, after the exec)
  if (!worth_huge_pages(argv)) return;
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
