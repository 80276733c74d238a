#include <reuleaux/moment_matrix.hpp>

#include <array>
#include <cmath>

namespace reuleaux {
namespace {

bool finite(const Eigen::Vector3d& x) { return std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(x.z()); }

// Sums of the moments in a frame shifted to `origin` (to keep the sums well conditioned); the
// scaling by L comes at the end, where it is exact. Kept as plain scalars so that the compiler can
// keep them in registers: 21 entries of w wᵀ, 6 of y yᵀ, 3 of y, the area.
struct Accumulator {
  Eigen::Vector3d origin;
  double area = 0, variance = 0;
  std::array<double, 21> ww{};
  std::array<double, 6> yy{};
  std::array<double, 3> y1{};
  std::size_t count = 0;

  explicit Accumulator(const Eigen::Vector3d& o) : origin(o) {}

  void add(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double a) {
    const double yx = p.x() - origin.x(), yy_ = p.y() - origin.y(), yz = p.z() - origin.z();
    const double w[6] = {yy_ * n.z() - yz * n.y(), yz * n.x() - yx * n.z(), yx * n.y() - yy_ * n.x(),
                         n.x(), n.y(), n.z()};
    int k = 0;
    for (int i = 0; i < 6; ++i) {
      const double awi = a * w[i];
      for (int j = i; j < 6; ++j) ww[k++] += awi * w[j];
    }
    yy[0] += a * yx * yx, yy[1] += a * yx * yy_, yy[2] += a * yx * yz;
    yy[3] += a * yy_ * yy_, yy[4] += a * yy_ * yz, yy[5] += a * yz * yz;
    y1[0] += a * yx, y1[1] += a * yy_, y1[2] += a * yz;
    area += a;
    ++count;
  }

  MomentMatrix finish() const {
    MomentMatrix m;
    m.samples = count;
    if (!(area > 0)) return m;
    Eigen::Matrix3d S;
    S << yy[0], yy[1], yy[2], yy[1], yy[3], yy[4], yy[2], yy[4], yy[5];
    const Eigen::Vector3d first(y1[0], y1[1], y1[2]);
    // Second moment about the centroid; the origin is the centroid up to rounding, but the
    // correction keeps L exact for any origin.
    const Eigen::Vector3d mean = first / area;
    const double rms2 = S.trace() / area - mean.squaredNorm();
    const double L = rms2 > 0 ? std::sqrt(rms2) : 0;
    m.frame.centroid = origin;
    m.frame.scale = L > 0 ? L : 1;
    m.frame.area = area;
    const double inv_L = 1 / m.frame.scale;
    int k = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) {
        const double si = i < 3 ? inv_L : 1, sj = j < 3 ? inv_L : 1;
        m.C(i, j) = m.C(j, i) = ww[k++] * si * sj / area;
      }
    m.second = S * (inv_L * inv_L / area);
    m.first = first * (inv_L / area);
    m.D.topLeftCorner<3, 3>() = m.second.trace() * Eigen::Matrix3d::Identity() - m.second;
    m.D.topRightCorner<3, 3>() = hat(m.first);
    m.D.bottomLeftCorner<3, 3>() = -hat(m.first);
    m.D.bottomRightCorner<3, 3>().setIdentity();
    m.normal_variance = variance / area;
    return m;
  }
};

// Degree-4, 6-point rule on the triangle (Dunavant 1985, table for p = 4): barycentric points
// and weights summing to 1.
constexpr double kD4a = 0.445948490915965, kD4b = 0.091576213509771;
constexpr double kD4wa = 0.223381589678011, kD4wb = 0.109951743655322;
const std::array<std::array<double, 4>, 6> kDunavant4 = {{
    {1 - 2 * kD4a, kD4a, kD4a, kD4wa}, {kD4a, 1 - 2 * kD4a, kD4a, kD4wa}, {kD4a, kD4a, 1 - 2 * kD4a, kD4wa},
    {1 - 2 * kD4b, kD4b, kD4b, kD4wb}, {kD4b, 1 - 2 * kD4b, kD4b, kD4wb}, {kD4b, kD4b, 1 - 2 * kD4b, kD4wb},
}};

/// Calls f(p, n, a) for the quadrature samples of every face with positive area.
template <class F> void for_each_quadrature_sample(const TriangleMesh& mesh, F&& f) {
  const bool smooth = mesh.smooth();
  for (Eigen::Index i = 0; i < mesh.faces.cols(); ++i) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, i));
    const Eigen::Vector3d b = mesh.vertices.col(mesh.faces(1, i));
    const Eigen::Vector3d c = mesh.vertices.col(mesh.faces(2, i));
    const Eigen::Vector3d cr = (b - a).cross(c - a);
    const double twice_area = cr.norm();
    if (!(twice_area > 0) || !std::isfinite(twice_area)) continue;
    const double area = twice_area / 2;
    if (!smooth) {
      const Eigen::Vector3d n = cr / twice_area;
      f(0.5 * (a + b), n, area / 3);
      f(0.5 * (b + c), n, area / 3);
      f(0.5 * (c + a), n, area / 3);
      continue;
    }
    const Eigen::Vector3d na = mesh.corner_normals.col(3 * i), nb = mesh.corner_normals.col(3 * i + 1),
                          nc = mesh.corner_normals.col(3 * i + 2);
    for (const auto& q : kDunavant4) {
      Eigen::Vector3d n = q[0] * na + q[1] * nb + q[2] * nc;
      const double len = n.norm();
      // Opposite corner normals cancelling is a broken input; fall back to the face normal.
      n = len > 1e-6 ? Eigen::Vector3d(n / len) : Eigen::Vector3d(cr / twice_area);
      f(q[0] * a + q[1] * b + q[2] * c, n, area * q[3]);
    }
  }
}

}  // namespace

Frame sample_frame(const SurfaceSamples& s) {
  Frame fr;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const double a = s.areas(i);
    if (!(a > 0) || !std::isfinite(a) || !finite(s.points.col(i))) continue;
    sum += a * s.points.col(i);
    area += a;
  }
  fr.area = area;
  if (area > 0) fr.centroid = sum / area;
  return fr;
}

MomentMatrix moment_matrix(const SurfaceSamples& s) {
  Accumulator acc(sample_frame(s).centroid);
  const bool has_variance = s.normal_variance.size() == s.points.cols();
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const double a = s.areas(i);
    if (!(a > 0) || !std::isfinite(a) || !finite(s.points.col(i)) || !finite(s.normals.col(i))) continue;
    acc.add(s.points.col(i), s.normals.col(i), a);
    if (has_variance && std::isfinite(s.normal_variance(i))) acc.variance += a * s.normal_variance(i);
  }
  return acc.finish();
}

MomentMatrix moment_matrix(const TriangleMesh& mesh) {
  // Pass 1: the exact area-weighted centroid, Σ A (a + b + c) / 3.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0;
  for (Eigen::Index i = 0; i < mesh.faces.cols(); ++i) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, i)), b = mesh.vertices.col(mesh.faces(1, i)),
                          c = mesh.vertices.col(mesh.faces(2, i));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    if (!(A > 0) || !std::isfinite(A)) continue;
    sum += A * (a + b + c) / 3;
    area += A;
  }
  Accumulator acc(area > 0 ? Eigen::Vector3d(sum / area) : Eigen::Vector3d::Zero());
  for_each_quadrature_sample(mesh, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, double a) { acc.add(p, n, a); });
  MomentMatrix m = acc.finish();
  m.samples = mesh.num_faces();
  return m;
}

SurfaceSamples quadrature_samples(const TriangleMesh& mesh) {
  const Eigen::Index per_face = mesh.smooth() ? 6 : 3;
  SurfaceSamples s;
  s.points.resize(3, per_face * mesh.faces.cols());
  s.normals.resize(3, s.points.cols());
  s.areas.resize(s.points.cols());
  Eigen::Index k = 0;
  for_each_quadrature_sample(mesh, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, double a) {
    s.points.col(k) = p, s.normals.col(k) = n, s.areas(k) = a, ++k;
  });
  s.points.conservativeResize(3, k);
  s.normals.conservativeResize(3, k);
  s.areas.conservativeResize(k);
  return s;
}

}  // namespace reuleaux
