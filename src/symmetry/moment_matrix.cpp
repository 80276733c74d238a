#include <reuleaux/symmetry/moment_matrix.hpp>

#include <array>
#include <cmath>

namespace reuleaux {
namespace {

bool finite(const Eigen::Vector3d& x) { return std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(x.z()); }

// Sums of the moments in a frame shifted to `origin` (a point of the surface, so that the sums are
// well conditioned however far the part is from the input's origin), in one pass. The shift to
// the centroid and the scaling by L come at the end, where they are exact linear maps.
// Samples are buffered in blocks of kLanes and the 21 + 6 + 3 + 1 sums are accumulated lane by
// lane, so that the compiler vectorises the inner loops.
struct Accumulator {
  static constexpr int kLanes = 8;
  static constexpr int kSums = 21 + 6 + 3 + 1;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  bool has_origin = false;
  double variance = 0;
  std::size_t count = 0;
  alignas(64) double buf[7][kLanes] = {};  // y, n, a per lane
  alignas(64) double acc[kSums][kLanes] = {};
  int filled = 0;

  void add(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double a) {
    if (!has_origin) origin = p, has_origin = true;
    buf[0][filled] = p.x() - origin.x(), buf[1][filled] = p.y() - origin.y(), buf[2][filled] = p.z() - origin.z();
    buf[3][filled] = n.x(), buf[4][filled] = n.y(), buf[5][filled] = n.z();
    buf[6][filled] = a;
    ++count;
    if (++filled == kLanes) flush();
  }

  void flush() {
    for (int j = filled; j < kLanes; ++j) buf[6][j] = 0;  // padding lanes weigh nothing
    double w[6][kLanes];
    for (int j = 0; j < kLanes; ++j) {
      w[0][j] = buf[1][j] * buf[5][j] - buf[2][j] * buf[4][j];
      w[1][j] = buf[2][j] * buf[3][j] - buf[0][j] * buf[5][j];
      w[2][j] = buf[0][j] * buf[4][j] - buf[1][j] * buf[3][j];
      w[3][j] = buf[3][j], w[4][j] = buf[4][j], w[5][j] = buf[5][j];
    }
    int k = 0;
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c, ++k)
        for (int j = 0; j < kLanes; ++j) acc[k][j] += buf[6][j] * w[r][j] * w[c][j];
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c, ++k)
        for (int j = 0; j < kLanes; ++j) acc[k][j] += buf[6][j] * buf[r][j] * buf[c][j];
    for (int r = 0; r < 3; ++r, ++k)
      for (int j = 0; j < kLanes; ++j) acc[k][j] += buf[6][j] * buf[r][j];
    for (int j = 0; j < kLanes; ++j) acc[k][j] += buf[6][j];
    filled = 0;
  }

  MomentMatrix finish() {
    if (filled) flush();
    double sum[kSums];
    for (int k = 0; k < kSums; ++k) {
      sum[k] = 0;
      for (int j = 0; j < kLanes; ++j) sum[k] += acc[k][j];
    }
    MomentMatrix m;
    m.samples = count;
    const double area = sum[kSums - 1];
    if (!(area > 0)) return m;
    Matrix6<double> C;
    int k = 0;
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) C(r, c) = C(c, r) = sum[k++];
    Eigen::Matrix3d S;
    S << sum[21], sum[22], sum[23], sum[22], sum[24], sum[25], sum[23], sum[25], sum[26];
    const Eigen::Vector3d first(sum[27], sum[28], sum[29]);
    // Shift to the centroid c = origin + δ: moments about c are m − δ × n, i.e. w' = T w with
    // T = [[I, −[δ]×], [0, I]]; second moments S − A δ δᵀ; first moments vanish.
    const Eigen::Vector3d delta = first / area;
    Matrix6<double> T = Matrix6<double>::Identity();
    T.topRightCorner<3, 3>() = -hat(delta);
    C = T * C * T.transpose();
    S -= area * delta * delta.transpose();
    const double rms2 = S.trace() / area;
    const double L = rms2 > 0 ? std::sqrt(rms2) : 0;
    m.frame.centroid = origin + delta;
    m.frame.scale = L > 0 ? L : 1;
    m.frame.area = area;
    const double inv_L = 1 / m.frame.scale;
    Vector6<double> scale;
    scale << inv_L, inv_L, inv_L, 1, 1, 1;
    m.C = scale.asDiagonal() * C * scale.asDiagonal() / area;
    m.second = S * (inv_L * inv_L / area);
    m.first.setZero();
    m.D.topLeftCorner<3, 3>() = m.second.trace() * Eigen::Matrix3d::Identity() - m.second;
    m.D.topRightCorner<3, 3>().setZero();
    m.D.bottomLeftCorner<3, 3>().setZero();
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

MomentMatrix moment_matrix(const SurfaceSamples& s) {
  Accumulator acc;
  const bool has_variance = s.normal_variance.size() == s.points.cols();
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const double a = s.areas(i);
    if (!(a > 0) || !std::isfinite(a) || !finite(s.points.col(i)) || !finite(s.normals.col(i))) continue;
    acc.add(s.points.col(i), s.normals.col(i), a);
    if (has_variance && std::isfinite(s.normal_variance(i))) acc.variance += a * s.normal_variance(i);
  }
  MomentMatrix m = acc.finish();
  m.position_variance = std::pow(s.position_noise / m.frame.scale, 2);
  return m;
}

MomentMatrix moment_matrix(const TriangleMesh& mesh) {
  Accumulator acc;
  for_each_quadrature_sample(mesh, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, double a) { acc.add(p, n, a); });
  // finish() counts the quadrature points (3 or 6 per face), which is what the six-sample rule
  // needs: a tetrahedron's 4 faces pin all six motions.
  return acc.finish();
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
  s.truncate(k);
  return s;
}

}  // namespace reuleaux
