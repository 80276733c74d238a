#include <reuleaux/geometry/cloud_statistics.hpp>

#include <algorithm>
#include <cmath>

namespace reuleaux {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double median_of_finite(const Eigen::VectorXd& x) {
  std::vector<double> v;
  v.reserve(std::size_t(x.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::isfinite(x(i))) v.push_back(x(i));
  return median(std::move(v));
}

double biweight(double r) { return r >= 1 ? 0.0 : (1 - r * r) * (1 - r * r); }

double pca_normal_variance(double c, int k) {
  c = std::min(c, 0.3);
  return 2 * c * (1 - c) / (k * (1 - 3 * c) * (1 - 3 * c));
}

double pca_normal_variance(const Eigen::Vector3d& l, int k) {
  const double l0 = std::max(l(0), 0.0);
  auto along = [&](double lj) { return lj > 0 ? pca_normal_variance(l0 / (l0 + 2 * lj), k) : pca_normal_variance(0.3, k); };
  return 0.5 * (along(l(1)) + along(l(2)));
}

double position_noise_from_fits(const Eigen::VectorXd& c, int k, const Eigen::VectorXd& areas) {
  std::vector<double> sig2;
  sig2.reserve(std::size_t(c.size()));
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (std::isfinite(c(i))) sig2.push_back(c(i) * k * areas(i) / (2 * M_PI));
  return std::sqrt(std::max(0.0, median(sig2)));
}

void areas_from_spacing(const Eigen::VectorXd& r2, int m, Eigen::VectorXd& areas, Eigen::VectorXd& spacing) {
  const double per = std::max(1, m);
  areas = M_PI * r2 / per;
  spacing = (r2 / per).cwiseSqrt();
  const double med = median(std::vector<double>(areas.data(), areas.data() + areas.size()));
  for (Eigen::Index i = 0; i < areas.size(); ++i)
    if (!(areas(i) > 0)) areas(i) = med > 0 ? med : 1.0;
}

int largest_neighbourhood(double area_per_point, double rms_radius) {
  return std::clamp(int(M_PI * std::pow(0.2 * rms_radius, 2) / area_per_point), 16, 500);
}

int neighbours_for_noise(double sigma_p, double area_per_point, double rms_radius, double target) {
  const int k = int(std::ceil(std::sqrt(4 * M_PI / area_per_point) * sigma_p / target));
  return std::clamp(k, 16, largest_neighbourhood(area_per_point, rms_radius));
}

SurfaceSamples weigh_estimated_normals(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals, const Eigen::VectorXd& variation,
                                       const Eigen::VectorXd& normal_variance, const Eigen::VectorXd& residual, int k, const Eigen::VectorXd& areas,
                                       const Eigen::VectorXd& spacing, const Eigen::Matrix3Xd& neighbour_mean) {
  const Eigen::Index n = points.cols();
  SurfaceSamples out;
  out.position_noise = position_noise_from_fits(variation, k, areas);
  const double cut = 4 * median_of_finite(variation) + 1e-6;  // biweight: half weight at 2.2× the median, none at 4×
  const double med_spacing = median(std::vector<double>(spacing.data(), spacing.data() + spacing.size()));
  const double off_cut = std::max(6 * out.position_noise, 0.5 * med_spacing);
  const double sparse_cut = 8 * med_spacing;
  const double residual_cut = 4 * median_of_finite(residual);
  out.points.resize(3, n);
  out.normals.resize(3, n);
  out.areas.resize(n);
  out.normal_variance.resize(n);
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d v = normals.col(i);
    if (!v.allFinite() || v.norm() < 0.5 || !std::isfinite(variation(i))) continue;
    const double c = std::min(variation(i), 0.3);
    const double off = std::abs(v.normalized().dot(points.col(i) - neighbour_mean.col(i)));
    out.points.col(m) = points.col(i);
    out.normals.col(m) = v.normalized();
    out.areas(m) = areas(i) * biweight(c / cut) * biweight(off / (off_cut + 1e-300)) * biweight(spacing(i) / (sparse_cut + 1e-300)) *
                   (residual_cut > 0 ? biweight(residual(i) / residual_cut) : 1.0);
    out.normal_variance(m) = normal_variance(i);
    ++m;
  }
  out.truncate(m);
  return out;
}

SurfaceSamples weigh_given_normals(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& unit, const std::vector<bool>& valid,
                                   const std::vector<double>& angle, const std::vector<double>& offset, const Eigen::VectorXd& areas) {
  const Eigen::Index n = points.cols();
  SurfaceSamples out;
  std::vector<double> valid_angles, valid_offsets;
  for (Eigen::Index i = 0; i < n; ++i)
    if (valid[std::size_t(i)]) valid_angles.push_back(angle[std::size_t(i)]), valid_offsets.push_back(offset[std::size_t(i)]);
  const double med_angle = median(valid_angles);
  const double cut = 6 * med_angle + 0.3;  // rad: creases of real parts stay in
  // With independent errors of σ per tangent direction, the angle between two neighbours'
  // normals is Rayleigh with scale σ√2, median 1.665 σ. (Curvature adds spacing / radius, so this
  // errs on the high side for coarse clouds of curved parts.) The offset of a neighbour from a
  // point's tangent plane has the spread of a difference of two noisy positions, median 0.954 σ.
  const double sigma_n = med_angle / 1.665;
  out.position_noise = median(valid_offsets) / 0.954;
  out.points.resize(3, n);
  out.normals.resize(3, n);
  out.areas.resize(n);
  out.normal_variance = Eigen::VectorXd::Constant(n, sigma_n * sigma_n);
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!valid[std::size_t(i)]) continue;
    out.points.col(m) = points.col(i);
    out.normals.col(m) = unit.col(i);
    out.areas(m) = areas(i) * biweight(angle[std::size_t(i)] / cut);
    ++m;
  }
  out.truncate(m);
  return out;
}

}  // namespace reuleaux
