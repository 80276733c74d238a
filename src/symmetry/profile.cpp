#include <reuleaux/symmetry/profile.hpp>
#include <reuleaux/geometry/cloud_statistics.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <vector>

namespace reuleaux {

namespace {

/// One sample carried to the profile: coordinates (s, r), the profile's unit normal there, and the
/// sample's angle about the axis.
struct ProfilePoint {
  double s, r, ns, nr, phi, z;
};

/// Reference points binned on a square grid of cell `h` in (s, r), for the strip queries.
class ProfileGrid {
 public:
  ProfileGrid(std::vector<ProfilePoint> points, double h) : points_(std::move(points)), h_(h) {
    std::vector<std::pair<std::int64_t, std::size_t>> keyed;
    keyed.reserve(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) keyed.emplace_back(key(cell(points_[i].s), cell(points_[i].r)), i);
    std::sort(keyed.begin(), keyed.end());
    keys_.reserve(keyed.size()), order_.reserve(keyed.size());
    for (const auto& [k, i] : keyed) keys_.push_back(k), order_.push_back(i);
  }

  /// Calls f(point) for every reference point in the 3 × 3 cells about (s, r).
  template <class F>
  void around(double s, double r, F&& f) const {
    const std::int64_t cs = cell(s), cr = cell(r);
    for (std::int64_t a = cs - 1; a <= cs + 1; ++a)
      for (std::int64_t b = cr - 1; b <= cr + 1; ++b) {
        const auto range = std::equal_range(keys_.begin(), keys_.end(), key(a, b));
        for (auto it = range.first; it != range.second; ++it) f(points_[order_[std::size_t(it - keys_.begin())]]);
      }
  }

 private:
  std::int64_t cell(double x) const { return std::int64_t(std::floor(x / h_)); }
  static std::int64_t key(std::int64_t a, std::int64_t b) { return a * 4000037 + b; }

  std::vector<ProfilePoint> points_;
  double h_;
  std::vector<std::int64_t> keys_;
  std::vector<std::size_t> order_;
};

/// The samples (thinned to `most`) carried to the profile: about `reference_count` of the even ones
/// the reference, about `query_count` of the odd ones the queries, and the reference's grid; empty queries when not
/// measurable (profile_thickness's preconditions).
struct CarriedProfile {
  std::vector<ProfilePoint> queries;
  std::optional<ProfileGrid> grid;
};
CarriedProfile carried(const SurfaceSamples& all, const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double pitch, double across,
                       double along, std::size_t query_count, std::size_t most, std::size_t reference_count) {
  CarriedProfile out;
  const double period = std::abs(pitch);
  if (!(across > 0) || !(along > 0) || (pitch != 0 && !(period > across))) return out;
  const SurfaceSamples s = all.thinned(most);
  const Eigen::Vector3d d = direction.normalized();
  const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
  const double h = pitch / (2 * M_PI);
  // 1 000 queries measure the mean square to about 1 %, 250 to 2 %; the reference keeps every
  // even sample, so that strips stay short.
  const Eigen::Index stride = std::max<Eigen::Index>(1, s.points.cols() / Eigen::Index(2 * std::max<std::size_t>(query_count, 1)));
  const Eigen::Index reference_stride = std::max<Eigen::Index>(1, s.points.cols() / Eigen::Index(2 * std::max<std::size_t>(reference_count, 1)));
  std::vector<ProfilePoint> reference, queries;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    if (!s.usable(i)) continue;
    const Eigen::Vector3d q = s.points.col(i) - point, n = s.normals.col(i);
    const double z = d.dot(q);
    const Eigen::Vector3d radial = q - z * d;
    const double r = radial.norm();
    if (!(r > 0)) continue;
    // The profile's normal: the sample's normal without its component along the orbit, whose
    // velocity r φ̂ + h d is tangent to a surface the motion keeps; below 0.3 of the normal's
    // length (17° from the orbit) the sample hardly constrains the profile.
    double ns = n.dot(d), nr = n.dot(radial) / r;
    const double len = std::hypot(ns, nr);
    if (len < 0.3) continue;
    // Estimated normals have no side: the profile's is taken away from the axis, or along it where
    // it is nearer the axis's direction, so that offsets along it have one sign on either side of
    // the part (profile_coherence compares them by angle).
    if ((std::abs(nr) >= std::abs(ns) ? nr : ns) < 0) ns = -ns, nr = -nr;
    const double phi = std::atan2(radial.dot(e2), radial.dot(e1));
    double sc = z - h * phi;
    if (period > 0) sc -= period * std::floor(sc / period);
    if (i % 2 == 0) {
      if ((i / 2) % reference_stride == 0) reference.push_back({sc, r, ns / len, nr / len, phi, z});
    } else if ((i / 2) % stride == 0)
      queries.push_back({sc, r, ns / len, nr / len, phi, z});
  }
  if (queries.empty()) return out;
  // A screw's profile is periodic in s: the reference near either end is repeated beyond the other.
  const double reach = std::sqrt(2.0) * across;
  if (period > 0) {
    const std::size_t n = reference.size();
    for (std::size_t i = 0; i < n; ++i) {
      ProfilePoint p = reference[i];
      if (p.s < reach) p.s += period, reference.push_back(p);
      p = reference[i];
      if (p.s > period - reach) p.s -= period, reference.push_back(p);
    }
  }
  // The grid's cells are integers: a profile over 10⁹ strips wide (a strip far under the rounding
  // of the coordinates) is not measurable.
  double extent = 0;
  for (const ProfilePoint& p : reference) extent = std::max({extent, std::abs(p.s), std::abs(p.r)});
  for (const ProfilePoint& p : queries) extent = std::max({extent, std::abs(p.s), std::abs(p.r)});
  if (!(extent / reach < 1e9)) return out;
  out.grid.emplace(std::move(reference), reach);
  out.queries = std::move(queries);
  return out;
}

/// A reference strip about one query: the median offset of the surface from the query along the
/// profile's normal, and the strip's thickness (1.4826 × MAD); nullopt where fewer than 16
/// reference samples lie within `across` (profile_thickness documents the strip).
struct Strip {
  double median = 0, thickness = 0;
};
constexpr std::size_t kStripSamples = 16;
std::optional<Strip> strip_about(const ProfileGrid& grid, const ProfilePoint& q, double across, double along,
                                 std::vector<std::pair<double, double>>& strip, std::vector<double>& deviations) {
  strip.clear();
  grid.around(q.s, q.r, [&](const ProfilePoint& p) {
    const double ds = p.s - q.s, dr = p.r - q.r;
    const double o = q.ns * ds + q.nr * dr, t = std::abs(q.nr * ds - q.ns * dr);
    if (t < across && std::abs(o) < across) strip.emplace_back(t, o);
  });
  if (strip.size() < kStripSamples) return std::nullopt;
  // The reference samples within `along` of the query, or its 16 nearest along the tangent when
  // fewer are (out to `across`): sparse stretches of the profile (a cap near the axis, where the
  // area per unit of r is small) are measured over a longer stretch.
  auto near_end = std::partition(strip.begin(), strip.end(), [&](const auto& x) { return x.first < along; });
  if (std::size_t(near_end - strip.begin()) < kStripSamples) {
    std::nth_element(strip.begin(), strip.begin() + std::ptrdiff_t(kStripSamples - 1), strip.end());
    near_end = strip.begin() + std::ptrdiff_t(kStripSamples);
  }
  deviations.clear();
  for (auto it = strip.begin(); it != near_end; ++it) deviations.push_back(it->second);
  Strip out;
  out.median = median(deviations);
  for (double& x : deviations) x = std::abs(x - out.median);
  out.thickness = 1.4826 * median(std::move(deviations));
  return out;
}

/// Where the surface is about query q, for profile_coherence: the line o = a + b t fitted to the
/// reference samples within `across` of it along the profile and kStripDepth × `across` across it
/// (query frame: o along its profile normal, t along the tangent (n_r, −n_s); then again in the
/// first line's frame), by least squares trimmed once at 2.5 robust deviations; the
/// query's signed distance from that line along the line's normal, and the foot of it on the
/// profile. The line's normal has the side of the query's own; the caller chooses one that does not
/// depend on the query's noise (turned_to). nullopt with fewer than 16 samples.
struct SurfaceOffset {
  double offset, s, r;
  double ns, nr;  ///< the line's unit normal the offset is along
};

/// Which side of the profile an offset is taken from, so that it has one sign in a cell of the
/// profile all round the axis whatever the side of the query's own, noisy normal. Each rule fails
/// somewhere: away from the profile's centroid is no side where the profile is a line through it
/// (a tube's, a thread's band: the sign then flips halfway along, which splits a thread's
/// helix in two); away from the axis, or along it where the line is nearer the axis's direction,
/// flips round a closed profile at 45° (a spring's coil, blurred into a small loop).
enum class Side { from_centroid, from_axis };
SurfaceOffset turned_to(SurfaceOffset on, Side side, double s_centre, double r_centre) {
  const bool away = side == Side::from_centroid ? on.ns * (on.s - s_centre) + on.nr * (on.r - r_centre) >= 0
                                                : (std::abs(on.nr) >= std::abs(on.ns) ? on.nr : on.ns) >= 0;
  if (!away) on.offset = -on.offset, on.ns = -on.ns, on.nr = -on.nr;
  return on;
}

/// How far across the profile (in units of `across`) surface_offset's strip reaches. A strip as deep
/// as it is long clips the noise's tails on the query's far side, which pulls the line towards the
/// query and shrinks its offset by an amount that turns with the strip's tilt: a hexagon's sixth
/// harmonic at 2 % noise and 10 000 points scored 6–9 in a strip across × across, 20–27 in one
/// twice as deep, and an open tube with its exact axis at 3 % scored 13–22, then under 3.5.
constexpr double kStripDepth = 2;

std::optional<SurfaceOffset> surface_offset(const ProfileGrid& grid, const ProfilePoint& q, double across,
                                            std::vector<std::pair<double, double>>& strip, std::vector<double>& deviations) {
  // The strip is taken across the query's own normal first, then again across the line fitted
  // there: an estimated normal's error is shared by its neighbours (their fits overlap) and so
  // varies smoothly with the angle about the axis, and a strip turned with it would turn every
  // offset with the angle too (an open tube at 3 % scored 30 with its exact axis, 0 with exact normals).
  double ns = q.ns, nr = q.nr;
  double a = 0, b = 0;
  for (int frame = 0; frame < 2; ++frame) {
    strip.clear();
    grid.around(q.s, q.r, [&](const ProfilePoint& p) {
      const double ds = p.s - q.s, dr = p.r - q.r;
      const double o = ns * ds + nr * dr, t = nr * ds - ns * dr;
      if (std::abs(t) < across && std::abs(o) < kStripDepth * across) strip.emplace_back(t, o);
    });
    a = 0, b = 0;
    double cut = std::numeric_limits<double>::infinity();
    const int passes = frame == 0 ? 1 : 2;  // the first frame only orients the second
    for (int pass = 0; pass < passes; ++pass) {
      double n = 0, st = 0, so = 0, stt = 0, sto = 0;
      for (const auto& [t, o] : strip)
        if (std::abs(o - a - b * t) < cut) ++n, st += t, so += o, stt += t * t, sto += t * o;
      if (n < double(kStripSamples)) return std::nullopt;
      const double det = n * stt - st * st;
      if (!(det > 0)) return std::nullopt;
      b = (n * sto - st * so) / det, a = (so - b * st) / n;
      if (pass + 1 == passes) break;
      deviations.clear();
      for (const auto& [t, o] : strip) deviations.push_back(std::abs(o - a - b * t));
      cut = 2.5 * 1.4826 * median(deviations);
    }
    if (frame == 0) {
      // The line's unit normal in (s, r): (n − b t̂) / |…|, with t̂ = (n_r, −n_s).
      const double norm = std::sqrt(1 + b * b);
      const double us = (ns - b * nr) / norm, ur = (nr + b * ns) / norm;
      ns = us, nr = ur;
    }
  }
  const double norm = std::sqrt(1 + b * b);
  // The foot of the perpendicular from the query: t* = −a b / (1 + b²), o* = a / (1 + b²).
  const double tf = -a * b / (norm * norm), of = a / (norm * norm);
  return SurfaceOffset{-a / norm, q.s + tf * nr + of * ns, q.r - tf * ns + of * nr, (ns - b * nr) / norm, (nr + b * ns) / norm};
}

/// A query of profile_coherence: its cell of the profile, its offset from the surface its strip
/// says it lies on, its angle about the axis, and the offset's first-order change J with the axis's
/// shift and tilt.
struct CoherenceQuery {
  std::pair<std::int64_t, std::int64_t> cell;
  double y, phi, s;
  Eigen::Vector4d J;
  std::size_t cell_id = 0;  ///< the cell's index among the measured cells (fit_harmonics's centring)
};

/// The harmonics' fit over groups of queries: in each group the offsets (less J ξ) and the
/// regressors cos kφ, sin kφ (k = 1 … harmonics), centred per cell, then regressed with one
/// coefficient pair per harmonic for the group (`shared`; the group spans cells) or for the cell
/// (the group is one cell). The explained sum of squares in all, and each harmonic's given the
/// others (β_kᵀ V_kk⁻¹ β_k, V = (XᵀX)⁻¹ and V_kk its 2 × 2 block: the extra sum of squares of
/// adding that pair last), with their degrees of freedom; the residual with its own, when not
/// shared.
struct HarmonicFit {
  double explained = 0, dof = 0, residual = 0, dof_residual = 0;
  std::vector<double> by_harmonic, dof_by_harmonic;
};
HarmonicFit fit_harmonics(const std::vector<CoherenceQuery>& measured, const Eigen::Vector4d& xi, const std::vector<std::vector<std::size_t>>& groups,
                          int harmonics, bool shared) {
  HarmonicFit out;
  out.by_harmonic.assign(std::size_t(harmonics), 0.0), out.dof_by_harmonic.assign(std::size_t(harmonics), 0.0);
  const int m = 2 * harmonics;
  std::size_t cells = 0;
  for (const CoherenceQuery& q : measured) cells = std::max(cells, q.cell_id + 1);
  // Per cell: the means that centre it (regressors, offset, count).
  const Eigen::Index n_cells = Eigen::Index(cells);
  Eigen::MatrixXd x_mean(m, n_cells);
  Eigen::VectorXd y_mean(n_cells), count(n_cells);
  Eigen::VectorXd x(m);
  auto regressors = [&](const CoherenceQuery& q) {
    for (int k = 1; k <= harmonics; ++k) x(2 * k - 2) = std::cos(k * q.phi), x(2 * k - 1) = std::sin(k * q.phi);
    return x;
  };
  Eigen::MatrixXd XtX(m, m);
  Eigen::VectorXd Xty(m), xc(m);
  for (const std::vector<std::size_t>& members : groups) {
    for (const std::size_t i : members) {
      const Eigen::Index c = Eigen::Index(measured[i].cell_id);
      x_mean.col(c).setZero(), y_mean(c) = 0, count(c) = 0;
    }
    for (const std::size_t i : members) {
      const Eigen::Index c = Eigen::Index(measured[i].cell_id);
      x_mean.col(c) += regressors(measured[i]), y_mean(c) += measured[i].y - measured[i].J.dot(xi), count(c) += 1;
    }
    XtX.setZero(), Xty.setZero();
    double yty = 0;
    for (const std::size_t i : members) {
      const Eigen::Index c = Eigen::Index(measured[i].cell_id);
      xc = regressors(measured[i]) - x_mean.col(c) / count(c);
      const double y = measured[i].y - measured[i].J.dot(xi) - y_mean(c) / count(c);
      XtX.selfadjointView<Eigen::Lower>().rankUpdate(xc);
      Xty += y * xc, yty += y * y;
    }
    const Eigen::MatrixXd A = XtX.selfadjointView<Eigen::Lower>();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-8)) continue;  // the angles too few to tell the harmonics apart
    const Eigen::VectorXd beta = ldlt.solve(Xty);
    const double explained = std::clamp(Xty.dot(beta), 0.0, yty);
    out.explained += explained, out.dof += m;
    if (!shared) out.residual += yty - explained, out.dof_residual += double(members.size()) - (m + 1);
    const Eigen::MatrixXd V = ldlt.solve(Eigen::MatrixXd::Identity(m, m));
    for (int k = 1; k <= harmonics; ++k) {
      const Eigen::Vector2d b = beta.segment<2>(2 * k - 2);
      out.by_harmonic[std::size_t(k - 1)] += b.dot(V.block<2, 2>(2 * k - 2, 2 * k - 2).ldlt().solve(b));
      out.dof_by_harmonic[std::size_t(k - 1)] += 2;
    }
  }
  return out;
}

/// The helix's fit (ProfileCoherence::helix_pitch) at the frequencies f_k = f0 + k step, k <
/// count: per column of cells one coefficient pair on cos ψ, sin ψ, ψ = φ − 2π f s, the offsets
/// (less J ξ) and the regressors centred per cell; the explained sum of squares and its degrees of
/// freedom at each. From sums (XᵀX = Σ x xᵀ − Σ_cells n x̄ x̄ᵀ, alike for Xᵀy), with each query's
/// phasor exp(−2πi f s) turned by exp(−2πi step s) from one frequency to the next: a scan of a
/// few hundred frequencies costs a few passes of fit_harmonics.
std::vector<std::pair<double, double>> helix_power(const std::vector<CoherenceQuery>& measured, const Eigen::Vector4d& xi,
                                                   const std::vector<std::vector<std::size_t>>& columns, double f0, double step, int count) {
  struct Query {
    double c, s, y;    // cos φ, sin φ, the offset less J ξ
    double pr, pi;     // exp(−2πi f s) at the current frequency
    double dr, di;     // exp(−2πi step s)
    std::size_t cell;  // among its column's cells
  };
  struct Column {
    std::vector<Query> queries;
    std::vector<double> n, y;  // per cell: count and the offsets' sum
  };
  std::vector<Column> cols;
  for (const std::vector<std::size_t>& members : columns) {
    Column col;
    std::map<std::size_t, std::size_t> local;
    for (const std::size_t i : members) {
      const CoherenceQuery& q = measured[i];
      const auto [it, fresh] = local.try_emplace(q.cell_id, local.size());
      if (fresh) col.n.push_back(0), col.y.push_back(0);
      const double y = q.y - q.J.dot(xi), a = -2 * M_PI * f0 * q.s, b = -2 * M_PI * step * q.s;
      col.queries.push_back({std::cos(q.phi), std::sin(q.phi), y, std::cos(a), std::sin(a), std::cos(b), std::sin(b), it->second});
      col.n[it->second] += 1, col.y[it->second] += y;
    }
    cols.push_back(std::move(col));
  }
  std::vector<std::pair<double, double>> out(std::size_t(std::max(count, 0)), {0.0, 0.0});
  std::vector<double> sc, ss;
  for (int k = 0; k < count; ++k)
    for (Column& col : cols) {
      sc.assign(col.n.size(), 0.0), ss.assign(col.n.size(), 0.0);
      double cc = 0, cs = 0, s2 = 0, cy = 0, sy = 0;
      for (Query& q : col.queries) {
        const double c = q.c * q.pr - q.s * q.pi, s = q.s * q.pr + q.c * q.pi;  // cos ψ, sin ψ
        cc += c * c, cs += c * s, s2 += s * s, cy += c * q.y, sy += s * q.y;
        sc[q.cell] += c, ss[q.cell] += s;
        const double pr = q.pr * q.dr - q.pi * q.di;
        q.pi = q.pr * q.di + q.pi * q.dr, q.pr = pr;
      }
      for (std::size_t j = 0; j < col.n.size(); ++j) {
        cc -= sc[j] * sc[j] / col.n[j], cs -= sc[j] * ss[j] / col.n[j], s2 -= ss[j] * ss[j] / col.n[j];
        cy -= sc[j] * col.y[j] / col.n[j], sy -= ss[j] * col.y[j] / col.n[j];
      }
      const double det = cc * s2 - cs * cs;
      if (!(det > 1e-8 * (cc + s2) * (cc + s2))) continue;  // the angles too few to tell cos ψ from sin ψ
      out[std::size_t(k)].first += std::max(0.0, (s2 * cy * cy - 2 * cs * cy * sy + cc * sy * sy) / det);
      out[std::size_t(k)].second += 2;
    }
  return out;
}

}  // namespace

ProfileThickness profile_thickness(const SurfaceSamples& all, const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double pitch,
                                   double across, double along, std::size_t query_count) {
  ProfileThickness out{std::numeric_limits<double>::quiet_NaN(), 0};
  const CarriedProfile c = carried(all, direction, point, pitch, across, along, query_count, 8000, 4000);
  if (c.queries.empty()) return out;
  // A query with too few reference samples about it: the profile is spread there (or the samples
  // too sparse), counted as a uniform spread across the strip would measure.
  const double spread = 1.4826 * across / 2;
  double sum = 0;
  std::size_t measured = 0;
  std::vector<std::pair<double, double>> strip;  // (|t|, o)
  std::vector<double> deviations;
  for (const ProfilePoint& q : c.queries) {
    const std::optional<Strip> st = strip_about(*c.grid, q, across, along, strip, deviations);
    sum += st ? st->thickness * st->thickness : spread * spread;
    measured += st.has_value();
  }
  out.measured = double(measured) / double(c.queries.size());
  out.mean_square = sum / double(c.queries.size());
  return out;
}

namespace {

/// profile_coherence's statistics of one set of oriented offsets (documented there): the shared
/// and single-harmonic scores when `scores`, the helix and the axis refit with it when `helix`
/// (the per-cell score, whose residual measures the noise for both, always).
ProfileCoherence coherence_of(std::vector<CoherenceQuery> measured, bool scores, bool helix, double across, double along, double position_noise,
                              int harmonics) {
  ProfileCoherence out;
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < measured.size(); ++i) cells[measured[i].cell].push_back(i);
  std::size_t id = 0;
  for (const auto& [key, members] : cells) {
    for (const std::size_t i : members) measured[i].cell_id = id;
    ++id;
  }
  const int m = 1 + 2 * harmonics;
  // The axis's error: least squares of the offsets, centred per cell, on J, centred alike.
  Eigen::Matrix4d JtJ = Eigen::Matrix4d::Zero();
  Eigen::Vector4d Jty = Eigen::Vector4d::Zero();
  for (const auto& [key, members] : cells) {
    if (members.size() < std::size_t(3 * m)) continue;
    double ym = 0;
    Eigen::Vector4d Jm = Eigen::Vector4d::Zero();
    for (std::size_t i : members) ym += measured[i].y, Jm += measured[i].J;
    ym /= double(members.size()), Jm /= double(members.size());
    for (std::size_t i : members) {
      const Eigen::Vector4d j = measured[i].J - Jm;
      JtJ += j * j.transpose(), Jty += j * (measured[i].y - ym);
    }
  }
  const Eigen::Vector4d xi = JtJ.ldlt().solve(Jty);
  if (!xi.allFinite()) return out;
  out.axis_error = xi;
  // The per-cell model: an intercept and the harmonics in every cell. Its residual is the noise's
  // measure for every test below (it fits each of their alternatives too).
  std::vector<std::vector<std::size_t>> by_cell;
  for (const auto& [key, members] : cells)
    if (members.size() >= std::size_t(3 * m)) by_cell.push_back(members);
  const HarmonicFit per_cell = fit_harmonics(measured, xi, by_cell, harmonics, /*shared=*/false);
  if (!(per_cell.dof > 4) || !(per_cell.dof_residual > 0) || !(per_cell.residual > 0)) return out;
  const double noise = per_cell.residual / per_cell.dof_residual;
  auto score = [&](double explained, double dof) { return ((explained / dof) / noise - 1) * std::sqrt(dof / 2); };
  out.z = score(per_cell.explained, per_cell.dof - 4);  // ξ is fitted from the same cells
  out.f = (per_cell.explained / (per_cell.dof - 4)) / noise;
  out.share = per_cell.explained / (per_cell.explained + per_cell.residual);
  out.rms = std::sqrt(per_cell.explained / (per_cell.dof_residual + per_cell.dof));
  // Shared along a column of cells (one distance from the axis: a hexagon's sides, a shaft's
  // flat) or a row (one place along it: an end face's slots), with the cells' own intercepts:
  // a detail that does not turn with the profile keeps its phase there, and its power is no
  // longer shared with a coefficient pair per cell.
  const auto lines_of = [&](bool column) {
    std::map<std::int64_t, std::vector<std::size_t>> lines;
    for (const std::vector<std::size_t>& members : by_cell) {
      const auto& key = measured[members.front()].cell;
      std::vector<std::size_t>& line = lines[column ? key.second : key.first];
      line.insert(line.end(), members.begin(), members.end());
    }
    std::vector<std::vector<std::size_t>> groups;
    for (auto& [key, members] : lines) groups.push_back(std::move(members));
    return groups;
  };
  for (const bool column : {true, false}) {
    if (!scores) break;
    const HarmonicFit shared = fit_harmonics(measured, xi, lines_of(column), harmonics, /*shared=*/true);
    if (shared.dof > 4) out.shared_z = std::max(std::isnan(out.shared_z) ? -1e300 : out.shared_z, score(shared.explained, shared.dof - 4));
    for (int k = 1; k <= harmonics; ++k) {
      const double dof = shared.dof_by_harmonic[std::size_t(k - 1)] - (k == 1 ? 4 : 0);
      if (!(dof > 0)) continue;
      const double z = score(shared.by_harmonic[std::size_t(k - 1)], dof);
      if (!(z <= out.harmonic_z)) out.harmonic_z = z, out.harmonic = k;
    }
  }
  if (!helix) return out;
  const std::vector<std::vector<std::size_t>> columns = lines_of(true);
  // The screws' angles ψ = φ − 2π f s along each column (helix_pitch): the frequencies f, of
  // either sign, from 1.5 turns over the columns' extent along the axis (fewer are the axis's
  // tilt) to a turn per 4 `along` (two noise widths, past which the noise along the axis blurs the
  // phase away) or 100 turns, in steps of a quarter of a cycle over the extent; about the best,
  // eighths of a step, then sixty-fourths.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const std::vector<std::size_t>& members : columns)
    for (const std::size_t i : members) lo = std::min(lo, measured[i].s), hi = std::max(hi, measured[i].s);
  const double extent = hi - lo, f_lo = 1.5 / extent, f_hi = std::min(1 / (4 * along), 100 / extent), step = 0.25 / extent;
  if (!(extent > 0) || !(f_hi > f_lo)) return out;
  // The peak is refined on the power the helix would have without the noise along the axis,
  // which blurs the phase 2π f s and so weakens the power by exp(−(2π f σ)²) (σ the position
  // noise): the weakening tilts the peak of a thread's finite extent E towards lower frequencies,
  // by about 12 σ² / E² of its own (a thread of 5 turns at σ = 2 %: its pitch 2.5 % long, at 3 %
  // 7 %). Not in the scan, where it would lift the noise's power at the highest frequencies.
  double best_f = 0, best_z = -std::numeric_limits<double>::infinity(), best_key = best_z;
  auto scan = [&](double f0, double df, int count, bool unblurred) {
    const std::vector<std::pair<double, double>> power = helix_power(measured, xi, columns, f0, df, count);
    for (int k = 0; k < count; ++k) {
      const auto [explained, dof] = power[std::size_t(k)];
      if (!(dof > 0)) continue;
      const double f = f0 + k * df;
      const double key = score(explained * (unblurred ? std::exp(std::pow(2 * M_PI * f * position_noise, 2)) : 1.0), dof);
      if (key > best_key) best_key = key, best_z = score(explained, dof), best_f = f;
    }
  };
  const int steps = int(std::floor((f_hi - f_lo) / step)) + 1;
  scan(f_lo, step, steps, false), scan(-f_lo, -step, steps, false);
  if (!std::isfinite(best_z)) return out;
  best_key = -std::numeric_limits<double>::infinity();
  for (const double fine : {step / 8, step / 64}) scan(best_f - 8 * fine, fine, 17, true);
  if (!std::isfinite(best_z)) return out;
  out.helix_z = best_z, out.helix_pitch = 1 / best_f;
  // A thread's helix over a few turns is not orthogonal to the axis's tilt (z cos φ): ξ, fitted
  // without it, takes a share of it (a thread at σ = 1 % about its true axis: 0.76° of tilt). It
  // is fitted again with the helix, a coefficient pair β_g per column g beside it, all centred per
  // cell. Each query touches ξ and its own column's pair only, so the normal equations
  // [[A, B_g], [B_gᵀ, D_g]] are reduced to ξ's by the Schur complement: (A − Σ B_g D_g⁻¹ B_gᵀ) ξ =
  // a − Σ B_g D_g⁻¹ d_g.
  // Queries within a strip's length of the profile's ends along the axis are left out: their
  // strips are one-sided, which offsets them at a thread's open end by an amount that turns with
  // the helix and, at the two ends, with opposite signs of the tilt's lever (a thread at σ = 2 %
  // about its true axis: 1.0° of tilt with them, 0.3° without).
  auto inside = [&](const CoherenceQuery& q) { return q.s > lo + across && q.s < hi - across; };
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  auto regressors = [&](const CoherenceQuery& q) {
    const double psi = q.phi - 2 * M_PI * best_f * q.s;
    Vector6 x;
    x << q.J, std::cos(psi), std::sin(psi);
    return x;
  };
  Eigen::Matrix4d reduced = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (const std::vector<std::size_t>& members : columns) {
    struct Sums {
      Vector6 x = Vector6::Zero();
      double y = 0, n = 0;
    };
    std::map<std::size_t, Sums> cell;  // per cell: the sums of the regressors and of the offset, and the count
    for (const std::size_t i : members)
      if (inside(measured[i])) {
        Sums& c = cell[measured[i].cell_id];
        c.x += regressors(measured[i]), c.y += measured[i].y, c.n += 1;
      }
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Vector6 right = Vector6::Zero();
    for (const std::size_t i : members)
      if (inside(measured[i])) {
        const Sums& c = cell.at(measured[i].cell_id);
        const Vector6 x = regressors(measured[i]) - c.x / c.n;
        normal += x * x.transpose(), right += (measured[i].y - c.y / c.n) * x;
      }
    const Eigen::Matrix2d D = normal.bottomRightCorner<2, 2>();
    if (!(D.determinant() > 1e-12 * D.trace() * D.trace())) {
      reduced += normal.topLeftCorner<4, 4>(), rhs += right.head<4>();  // no helix to tell in this column
      continue;
    }
    const Eigen::Matrix<double, 4, 2> B = normal.topRightCorner<4, 2>();
    const Eigen::Matrix<double, 4, 2> BDinv = B * D.inverse();
    reduced += normal.topLeftCorner<4, 4>() - BDinv * B.transpose(), rhs += right.head<4>() - BDinv * right.tail<2>();
  }
  const Eigen::LDLT<Eigen::Matrix4d> joint(reduced);
  if (joint.info() == Eigen::Success && joint.rcond() > 1e-10)
    if (const Eigen::Vector4d refit = joint.solve(rhs); refit.allFinite()) out.axis_error = refit;
  return out;
}

/// ProfileCoherence::sphere from its queries' places (s, r) on the profile and their offsets from
/// their strips' lines.
struct SphereQuery {
  double s, r, local;
};
ProfileSphere sphere_of(const std::vector<SphereQuery>& queries) {
  ProfileSphere out;
  if (queries.size() < 32) return out;
  // The circle (s − c)² + r² = R²: algebraically first (linear in c and k = R² − c²), then
  // Gauss–Newton on the geometric residuals √((s − c)² + r²) − R, trimmed once.
  double centre = 0, radius = 0;
  {
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (const SphereQuery& q : queries) {
      const Eigen::Vector2d x(2 * q.s, 1);
      A += x * x.transpose(), b += x * (q.s * q.s + q.r * q.r);
    }
    const Eigen::Vector2d ck = A.ldlt().solve(b);
    centre = ck(0), radius = std::sqrt(std::max(0.0, ck(1) + ck(0) * ck(0)));
  }
  auto residual = [&](const SphereQuery& q) { return std::hypot(q.s - centre, q.r) - radius; };
  std::vector<double> deviations;
  double cut = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    for (int iteration = 0; iteration < 10; ++iteration) {
      Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
      Eigen::Vector2d g = Eigen::Vector2d::Zero();
      for (const SphereQuery& q : queries) {
        const double d = std::hypot(q.s - centre, q.r), e = d - radius;
        if (!(d > 0) || !(std::abs(e) < cut)) continue;
        const Eigen::Vector2d J(-(q.s - centre) / d, -1);
        H += J * J.transpose(), g += e * J;
      }
      const Eigen::Vector2d step = H.ldlt().solve(-g);
      if (!step.allFinite()) return out;
      centre += step(0), radius += step(1);
      if (step.norm() < 1e-12 * (std::abs(centre) + radius)) break;
    }
    if (pass == 1) break;
    deviations.clear();
    for (const SphereQuery& q : queries) deviations.push_back(std::abs(residual(q)));
    cut = 2.5 * 1.4826 * median(deviations);
  }
  double s_mean = 0;
  for (const SphereQuery& q : queries) s_mean += q.s;
  s_mean /= double(queries.size());
  // Capped alike (at 3 × the strips' robust deviation), so that a few strays weigh the same in all three.
  deviations.clear();
  for (const SphereQuery& q : queries) deviations.push_back(std::abs(q.local));
  const double cap = std::pow(3 * 1.4826 * median(deviations), 2);
  double circle = 0, plane = 0, local = 0;
  for (const SphereQuery& q : queries) {
    circle += std::min(cap, std::pow(residual(q), 2));
    plane += std::min(cap, std::pow(q.s - s_mean, 2));
    local += std::min(cap, q.local * q.local);
  }
  const double n = double(queries.size());
  out.centre = centre, out.radius = radius, out.circle = circle / n, out.plane = plane / n, out.local = local / n, out.queries = queries.size();
  return out;
}

}  // namespace

ProfileCoherence profile_coherence(const SurfaceSamples& all, const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double pitch,
                                   double across, double along, int harmonics) {
  const CarriedProfile c = carried(all, direction, point, pitch, across, along, kCoherenceSamples / 2, kCoherenceSamples, kCoherenceReference);
  if (c.queries.empty() || harmonics < 1) return {};
  // Each query's offset y from its strip's line (the surface the profile says it lies on), in
  // the cell of the profile where that surface is: cells 2 × `along` wide, so that a thread's
  // offsets, which turn with the angle at a fixed place of the profile, are not averaged over its
  // pitch. An axis a little off its true place (the classification's, from noisy normals) turns
  // every offset with the angle too, by J ξ: ξ the axis's shift (a, b) and tilt (c, e) across it,
  // J = (n_r cos φ + κ sin φ, n_r sin φ − κ cos φ, L cos φ + κ z sin φ, L sin φ − κ z cos φ),
  // L = n_r z − n_s r and κ = n_s h / r (h = P / 2π), from the first-order change of the sample's
  // (z, r, φ) in the true axis's frame: dz = r (c cos φ + e sin φ), dr = −(a cos φ + b sin φ) −
  // z (c cos φ + e sin φ), dφ = ((a + z c) sin φ − (b + z e) cos φ) / r, the profile's s = z − h φ
  // (n_s, n_r its profile normal; the offset measured is the true one less n_s ds + n_r dr). ξ is fitted first, over all
  // cells at once with an intercept per cell (the strip medians' shared error); then, per cell,
  // what is left is regressed on cos kφ and sin kφ, k = 1 … harmonics. The scores are of offsets
  // from the profile's centroid (Side); a rotation's helix, and the axis's error refitted with it,
  // of the side whose helix scores more (the side away from the axis flips with the noise where
  // the profile's normal is at 45° to the axis: a cone at σ = 1 % scored 8.7 on it).
  struct Offset {
    SurfaceOffset on;
    const ProfilePoint* q;
  };
  std::vector<Offset> offsets;
  const double w = 2 * along, h = pitch / (2 * M_PI);
  std::vector<std::pair<double, double>> strip;
  std::vector<double> deviations;
  double s_centre = 0, r_centre = 0;
  for (const ProfilePoint& q : c.queries) s_centre += q.s, r_centre += q.r;
  s_centre /= double(c.queries.size()), r_centre /= double(c.queries.size());
  for (const ProfilePoint& q : c.queries) {
    // Near the axis the angle is ill defined and an axis's small shift δ moves the distance from it
    // by δ² / 4r at twice the angle: samples within 2 × `across` of the axis are left out.
    if (q.r < 2 * across) continue;
    const std::optional<SurfaceOffset> on = surface_offset(*c.grid, q, across, strip, deviations);
    if (!on) continue;
    if (!(std::abs(on->s) / w < 1e15) || !(std::abs(on->r) / w < 1e15)) continue;
    offsets.push_back({*on, &q});
  }
  ProfileCoherence out;
  for (const Side side : {Side::from_centroid, Side::from_axis}) {
    if (side == Side::from_axis && pitch != 0) break;
    std::vector<CoherenceQuery> measured;
    measured.reserve(offsets.size());
    for (const auto& [unturned, q] : offsets) {
      const SurfaceOffset on = turned_to(unturned, side, s_centre, r_centre);
      const double cs = std::cos(q->phi), sn = std::sin(q->phi), lever = on.nr * q->z - on.ns * q->r, kappa = on.ns * h / q->r;
      measured.push_back(
          {{std::int64_t(std::floor(on.s / w)), std::int64_t(std::floor(on.r / w))},
           on.offset,
           q->phi,
           on.s,
           Eigen::Vector4d(on.nr * cs + kappa * sn, on.nr * sn - kappa * cs, lever * cs + kappa * q->z * sn, lever * sn - kappa * q->z * cs)});
    }
    const bool from_centroid = side == Side::from_centroid;
    const ProfileCoherence scored =
        coherence_of(std::move(measured), /*scores=*/from_centroid, /*helix=*/pitch == 0, across, along, all.position_noise, harmonics);
    if (from_centroid) {
      out = scored;
    } else if (scored.helix_z > out.helix_z || std::isnan(out.helix_z)) {
      out.helix_pitch = scored.helix_pitch, out.helix_z = scored.helix_z, out.axis_error = scored.axis_error;
    }
  }
  if (pitch == 0) {
    std::vector<SphereQuery> places;
    places.reserve(offsets.size());
    for (const auto& [on, q] : offsets) places.push_back({q->s, q->r, on.offset});
    out.sphere = sphere_of(places);
  }
  // The axis moved by its fitted error ξ = (a, b, c, e) in the frame carried() takes.
  const Eigen::Vector3d d = direction.normalized(), e1 = d.unitOrthogonal(), e2 = d.cross(e1);
  out.axis_direction = (d + out.axis_error(2) * e1 + out.axis_error(3) * e2).normalized();
  out.axis_point = point + out.axis_error(0) * e1 + out.axis_error(1) * e2;
  return out;
}

}  // namespace reuleaux
