// A small Nelder–Mead minimiser for the few (≤ 5) parameters of a lower-pair model; the
// objective (a 6×6 generalised Rayleigh quotient) is smooth and cheap, and the start is close.
// `Vec` is the parameter vector's type: a fixed-capacity Eigen vector keeps the thousands of
// trial points of a segmentation's fits off the heap.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace reuleaux::detail {

template <class Vec, class F>
Vec nelder_mead(F&& f, Vec x0, double step, int max_evals = 4000, double ftol = 1e-15) {
  const Eigen::Index n = x0.size();
  if (n == 0) return x0;
  for (int restart = 0; restart < 2; ++restart) {
    std::vector<Vec> x(std::size_t(n + 1), x0);
    std::vector<double> fx(n + 1);
    for (Eigen::Index i = 0; i < n; ++i) x[i + 1](i) += step;
    for (Eigen::Index i = 0; i <= n; ++i) fx[i] = f(x[i]);
    int evals = int(n) + 1;
    std::vector<Eigen::Index> order(n + 1);
    while (evals < max_evals) {
      for (Eigen::Index i = 0; i <= n; ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](auto a, auto b) { return fx[a] < fx[b]; });
      const auto best = order.front(), worst = order.back(), second = order[n - 1];
      if (fx[worst] - fx[best] <= ftol * (1 + std::abs(fx[best]))) break;
      Vec centroid = Vec::Zero(n);
      for (Eigen::Index i = 0; i <= n; ++i)
        if (i != worst) centroid += x[i];
      centroid /= double(n);
      const Vec xr = centroid + (centroid - x[worst]);
      const double fr = f(xr);
      ++evals;
      if (fr < fx[best]) {
        const Vec xe = centroid + 2 * (centroid - x[worst]);
        const double fe = f(xe);
        ++evals;
        if (fe < fr)
          x[worst] = xe, fx[worst] = fe;
        else
          x[worst] = xr, fx[worst] = fr;
      } else if (fr < fx[second]) {
        x[worst] = xr, fx[worst] = fr;
      } else {
        const Vec xc = fr < fx[worst] ? Vec(centroid + 0.5 * (xr - centroid)) : Vec(centroid + 0.5 * (x[worst] - centroid));
        const double fc = f(xc);
        ++evals;
        if (fc < std::min(fr, fx[worst])) {
          x[worst] = xc, fx[worst] = fc;
        } else {
          for (Eigen::Index i = 0; i <= n; ++i)
            if (i != best) x[i] = x[best] + 0.5 * (x[i] - x[best]), fx[i] = f(x[i]), ++evals;
        }
      }
    }
    const auto best = std::min_element(fx.begin(), fx.end()) - fx.begin();
    x0 = x[best];
    step *= 0.1;  // restart with a small simplex around the best point: guards against collapse
  }
  return x0;
}

}  // namespace reuleaux::detail
