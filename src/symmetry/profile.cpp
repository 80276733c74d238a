#include <reuleaux/symmetry/profile.hpp>
#include <reuleaux/geometry/cloud_statistics.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace reuleaux {

namespace {

/// One sample carried to the profile: coordinates (s, r) and the profile's unit normal there.
struct ProfilePoint {
  double s, r, ns, nr;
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

}  // namespace

ProfileThickness profile_thickness(const SurfaceSamples& all, const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double pitch,
                                   double across, double along, std::size_t query_count) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  ProfileThickness out{nan, 0};
  const double period = std::abs(pitch);
  if (!(across > 0) || !(along > 0) || (pitch != 0 && !(period > across))) return out;
  const SurfaceSamples s = all.thinned(8000);
  const Eigen::Vector3d d = direction.normalized();
  const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
  const double h = pitch / (2 * M_PI);
  // 1 000 queries measure the mean square to about 1 %, 250 to 2 %; the reference keeps every
  // even sample, so that strips stay short.
  const Eigen::Index stride = std::max<Eigen::Index>(1, s.points.cols() / Eigen::Index(2 * std::max<std::size_t>(query_count, 1)));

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
    const double ns = n.dot(d), nr = n.dot(radial) / r, len = std::hypot(ns, nr);
    if (len < 0.3) continue;
    double sc = z - h * std::atan2(radial.dot(e2), radial.dot(e1));
    if (period > 0) sc -= period * std::floor(sc / period);
    if (i % 2 == 0)
      reference.push_back({sc, r, ns / len, nr / len});
    else if ((i / 2) % stride == 0)
      queries.push_back({sc, r, ns / len, nr / len});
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
  const ProfileGrid grid(std::move(reference), reach);

  // A strip holds the reference samples within `along` of the query, or its `needed` nearest
  // along the tangent when fewer are (out to `across`): sparse stretches of the profile (a cap
  // near the axis, where the area per unit of r is small) are measured over a longer stretch.
  constexpr std::size_t needed = 16;
  const double spread = 1.4826 * across / 2;
  double sum = 0;
  std::size_t measured = 0;
  std::vector<std::pair<double, double>> strip;  // (|t|, o)
  std::vector<double> deviations;
  for (const ProfilePoint& q : queries) {
    strip.clear();
    grid.around(q.s, q.r, [&](const ProfilePoint& p) {
      const double ds = p.s - q.s, dr = p.r - q.r;
      const double o = q.ns * ds + q.nr * dr, t = std::abs(q.nr * ds - q.ns * dr);
      if (t < across && std::abs(o) < across) strip.emplace_back(t, o);
    });
    if (strip.size() < needed) {
      // Too few to measure: the profile is spread here (or the samples too sparse), counted as a
      // uniform spread across the strip would measure.
      sum += spread * spread;
      continue;
    }
    auto near_end = std::partition(strip.begin(), strip.end(), [&](const auto& x) { return x.first < along; });
    if (std::size_t(near_end - strip.begin()) < needed) {
      std::nth_element(strip.begin(), strip.begin() + std::ptrdiff_t(needed - 1), strip.end());
      near_end = strip.begin() + std::ptrdiff_t(needed);
    }
    deviations.clear();
    for (auto it = strip.begin(); it != near_end; ++it) deviations.push_back(it->second);
    const double m = median(deviations);
    for (double& x : deviations) x = std::abs(x - m);
    const double thickness = 1.4826 * median(std::move(deviations));
    sum += thickness * thickness;
    ++measured;
  }
  out.measured = double(measured) / double(queries.size());
  out.mean_square = sum / double(queries.size());
  return out;
}

}  // namespace reuleaux
