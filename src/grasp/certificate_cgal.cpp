#include <reuleaux/grasp/certificate.hpp>

#include <CGAL/Epick_d.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <CGAL/Triangulation.h>

#include <limits>

namespace reuleaux {
namespace {

using Program = CGAL::Quadratic_program<double>;
using Solution = CGAL::Quadratic_program_solution<CGAL::Gmpzf>;  // exact on double input

}  // namespace

ClosureCertificate certify_form_closure(const std::vector<Contact>& contacts, double L, const Eigen::Vector3d& origin) {
  ClosureCertificate c;
  const WrenchMatrix W = contact_wrenches(contacts, L, origin);
  const int k = int(W.cols());
  c.rank = wrench_rank(W);
  if (c.rank < 6) {
    if (k > 0) c.escape = null_twist(W, L, origin);
    return c;
  }
  {
    // min Σ kᵢ subject to W k = 0, k ≥ 1: feasible exactly when the wrenches positively span.
    Program lp(CGAL::EQUAL, true, 1.0, false, 0.0);
    for (int i = 0; i < k; ++i) {
      for (int r = 0; r < 6; ++r) lp.set_a(i, r, W(r, i));
      lp.set_c(i, 1.0);
    }
    for (int r = 0; r < 6; ++r) lp.set_b(r, 0.0);
    const Solution s = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
    if (s.is_optimal()) {
      c.form_closure = true;
      c.multipliers.resize(k);
      int i = 0;
      for (auto v = s.variable_values_begin(); v != s.variable_values_end(); ++v, ++i) c.multipliers(i) = CGAL::to_double(*v);
      return c;
    }
  }
  // max Σ wᵢ·s subject to wᵢ·s ≥ 0, −1 ≤ s ≤ 1. Its optimum is positive exactly when closure fails
  // (by Farkas' lemma, given rank 6), and the maximiser is an escape twist.
  Program lp(CGAL::LARGER, true, -1.0, true, 1.0);
  const Vector6<double> sum = W.rowwise().sum();
  for (int i = 0; i < k; ++i) {
    for (int r = 0; r < 6; ++r) lp.set_a(r, i, W(r, i));
    lp.set_b(i, 0.0);
  }
  for (int r = 0; r < 6; ++r) lp.set_c(r, -sum(r));
  const Solution s = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  Vector6<double> t = Vector6<double>::Zero();
  int r = 0;
  for (auto v = s.variable_values_begin(); v != s.variable_values_end() && r < 6; ++v, ++r) t(r) = CGAL::to_double(*v);
  if (t.norm() > 0) c.escape = unscaled_twist(t, L, origin);
  return c;
}

double hull_epsilon(const WrenchMatrix& W) {
  using Kernel = CGAL::Epick_d<CGAL::Dimension_tag<6>>;
  using Triangulation = CGAL::Triangulation<Kernel>;
  std::vector<Kernel::Point_d> points;
  for (Eigen::Index i = 0; i < W.cols(); ++i) points.emplace_back(W.col(i).data(), W.col(i).data() + 6);
  Triangulation t(6);
  t.insert(points.begin(), points.end());
  if (t.current_dimension() < 6) return 0;
  const Vector6<double> inside = W.rowwise().mean();  // strictly inside a full-dimensional hull
  std::vector<Triangulation::Full_cell_handle> cells;
  t.incident_full_cells(t.infinite_vertex(), std::back_inserter(cells));
  double eps = std::numeric_limits<double>::infinity();
  for (const auto& cell : cells) {
    // The facet's hyperplane u·x = h through its six finite vertices, oriented away from `inside`.
    Eigen::Matrix<double, 6, 6> A;
    int row = 0;
    for (int v = 0; v <= 6; ++v) {
      const auto vertex = cell->vertex(v);
      if (t.is_infinite(vertex)) continue;
      const auto& p = vertex->point();
      for (int j = 0; j < 6; ++j) A(row, j) = p[j];
      ++row;
    }
    // CGAL decides exactly on the given doubles, so wrenches that are coplanar in exact arithmetic
    // (contacts on one flat face) but not quite in floating point give sliver cells whose
    // hyperplane is undetermined in double precision; the neighbouring cells span that part of
    // the boundary, so slivers are skipped.
    Vector6<double> u;
    double h;
    if (!hyperplane_through(A, u, h)) continue;
    if (u.dot(inside) > h) h = -h;
    eps = std::min(eps, h);
  }
  return eps;
}

}  // namespace reuleaux
