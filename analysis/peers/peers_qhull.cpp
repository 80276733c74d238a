// qhull as GraspIt! uses it for the ε quality (reentrant C API; only this file includes qhull).
#include "peers.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cmath>
#include <limits>
#include <vector>

namespace reuleaux::peers {

double qhull_epsilon(const double* wrenches, int count) {
  qhT context;
  qhT* qh = &context;
  qh_zero(qh, nullptr);
  std::vector<coordT> points(wrenches, wrenches + 6 * count);
  char options[] = "qhull Qt";  // triangulated output, as GraspIt! asks for
  const int failed = qh_new_qhull(qh, 6, count, points.data(), False, options, nullptr, nullptr);
  double eps = failed ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
  if (!failed)
    for (facetT* f = qh->facet_list; f && f->next; f = f->next) eps = std::min(eps, -f->offset);  // normal·x + offset = 0, normal outward
  qh_freeqhull(qh, !qh_ALL);
  int long_left = 0, long_total = 0;
  qh_memfreeshort(qh, &long_left, &long_total);
  return eps;
}

}  // namespace reuleaux::peers
