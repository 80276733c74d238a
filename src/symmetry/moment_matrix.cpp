#include <reuleaux/symmetry/moment_matrix.hpp>

#include <array>
#include <cmath>

namespace reuleaux {
namespace {

bool finite(const Eigen::Vector3d& x) { return std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(x.z()); }

}  // namespace

MomentSums MomentSums::about(const Eigen::Vector3d& o) const {
  if (o == origin) return *this;
  // y' = y + δ with δ = origin − o: w' = T w, T = [[I, [δ]×], [0, I]]; Σ y'y'ᵀ and Σ y' follow.
  const Eigen::Vector3d delta = origin - o;
  Matrix6<double> T = Matrix6<double>::Identity();
  T.topRightCorner<3, 3>() = hat(delta);
  MomentSums s = *this;
  s.origin = o;
  s.C = T * C * T.transpose();
  s.second = second + first * delta.transpose() + delta * first.transpose() + area * delta * delta.transpose();
  s.first = first + area * delta;
  return s;
}

MomentSums& MomentSums::operator+=(const MomentSums& other) {
  const MomentSums o = other.about(origin);
  C += o.C, second += o.second, first += o.first;
  area += o.area, variance += o.variance, samples += o.samples;
  return *this;
}

// The 21 + 6 + 3 + 1 sums are accumulated lane by lane, so that the compiler vectorises the
// inner loops.
void MomentAccumulator::flush() {
  for (int j = filled_; j < kLanes; ++j) buf_[6][j] = 0;  // padding lanes weigh nothing
  double w[6][kLanes];
  for (int j = 0; j < kLanes; ++j) {
    w[0][j] = buf_[1][j] * buf_[5][j] - buf_[2][j] * buf_[4][j];
    w[1][j] = buf_[2][j] * buf_[3][j] - buf_[0][j] * buf_[5][j];
    w[2][j] = buf_[0][j] * buf_[4][j] - buf_[1][j] * buf_[3][j];
    w[3][j] = buf_[3][j], w[4][j] = buf_[4][j], w[5][j] = buf_[5][j];
  }
  int k = 0;
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c, ++k)
      for (int j = 0; j < kLanes; ++j) acc_[k][j] += buf_[6][j] * w[r][j] * w[c][j];
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c, ++k)
      for (int j = 0; j < kLanes; ++j) acc_[k][j] += buf_[6][j] * buf_[r][j] * buf_[c][j];
  for (int r = 0; r < 3; ++r, ++k)
    for (int j = 0; j < kLanes; ++j) acc_[k][j] += buf_[6][j] * buf_[r][j];
  for (int j = 0; j < kLanes; ++j) acc_[k][j] += buf_[6][j];
  filled_ = 0;
}

MomentSums MomentAccumulator::sums() const {
  MomentAccumulator a = *this;
  if (a.filled_) a.flush();
  double sum[kSums];
  for (int k = 0; k < kSums; ++k) {
    sum[k] = 0;
    for (int j = 0; j < kLanes; ++j) sum[k] += a.acc_[k][j];
  }
  MomentSums s;
  s.origin = origin_;
  int k = 0;
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) s.C(r, c) = s.C(c, r) = sum[k++];
  s.second << sum[21], sum[22], sum[23], sum[22], sum[24], sum[25], sum[23], sum[25], sum[26];
  s.first << sum[27], sum[28], sum[29];
  s.area = sum[30];
  s.variance = variance_;
  s.samples = count_;
  return s;
}

MomentMatrix moment_matrix(const MomentSums& sums, double position_noise) {
  MomentMatrix m;
  m.samples = sums.samples;
  const double area = sums.area;
  if (!(area > 0)) return m;
  // Shift to the centroid c = origin + δ (first moments vanish there), then scale by L.
  const MomentSums s = sums.about(sums.origin + sums.first / area);
  const double rms2 = s.second.trace() / area;
  const double L = rms2 > 0 ? std::sqrt(rms2) : 0;
  m.frame.centroid = s.origin;
  m.frame.scale = L > 0 ? L : 1;
  m.frame.area = area;
  const double inv_L = 1 / m.frame.scale;
  Vector6<double> scale;
  scale << inv_L, inv_L, inv_L, 1, 1, 1;
  m.C = scale.asDiagonal() * s.C * scale.asDiagonal() / area;
  m.second = s.second * (inv_L * inv_L / area);
  m.first.setZero();
  m.D.topLeftCorner<3, 3>() = m.second.trace() * Eigen::Matrix3d::Identity() - m.second;
  m.D.topRightCorner<3, 3>().setZero();
  m.D.bottomLeftCorner<3, 3>().setZero();
  m.D.bottomRightCorner<3, 3>().setIdentity();
  m.normal_variance = sums.variance / area;
  m.position_variance = std::pow(position_noise / m.frame.scale, 2);
  return m;
}

namespace {

// Degree-4, 6-point rule on the triangle (Dunavant 1985, table for p = 4): barycentric points
// and weights summing to 1.
constexpr double kD4a = 0.445948490915965, kD4b = 0.091576213509771;
constexpr double kD4wa = 0.223381589678011, kD4wb = 0.109951743655322;
const std::array<std::array<double, 4>, 6> kDunavant4 = {{
    {1 - 2 * kD4a, kD4a, kD4a, kD4wa}, {kD4a, 1 - 2 * kD4a, kD4a, kD4wa}, {kD4a, kD4a, 1 - 2 * kD4a, kD4wa},
    {1 - 2 * kD4b, kD4b, kD4b, kD4wb}, {kD4b, 1 - 2 * kD4b, kD4b, kD4wb}, {kD4b, kD4b, 1 - 2 * kD4b, kD4wb},
}};

/// Calls f(face, p, n, a) for the quadrature samples of every face with positive area.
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
      f(i, 0.5 * (a + b), n, area / 3);
      f(i, 0.5 * (b + c), n, area / 3);
      f(i, 0.5 * (c + a), n, area / 3);
      continue;
    }
    const Eigen::Vector3d na = mesh.corner_normals.col(3 * i), nb = mesh.corner_normals.col(3 * i + 1),
                          nc = mesh.corner_normals.col(3 * i + 2);
    for (const auto& q : kDunavant4) {
      Eigen::Vector3d n = q[0] * na + q[1] * nb + q[2] * nc;
      const double len = n.norm();
      // Opposite corner normals cancelling is a broken input; fall back to the face normal.
      n = len > 1e-6 ? Eigen::Vector3d(n / len) : Eigen::Vector3d(cr / twice_area);
      f(i, q[0] * a + q[1] * b + q[2] * c, n, area * q[3]);
    }
  }
}

bool usable(const SurfaceSamples& s, Eigen::Index i) {
  const double a = s.areas(i);
  return a > 0 && std::isfinite(a) && finite(s.points.col(i)) && finite(s.normals.col(i));
}

}  // namespace

MomentMatrix moment_matrix(const SurfaceSamples& s) {
  // The first usable sample is the origin of the sums: a point of the surface.
  Eigen::Index first = 0;
  while (first < s.points.cols() && !usable(s, first)) ++first;
  MomentAccumulator acc(first < s.points.cols() ? Eigen::Vector3d(s.points.col(first)) : Eigen::Vector3d::Zero());
  const bool has_variance = s.normal_variance.size() == s.points.cols();
  for (Eigen::Index i = first; i < s.points.cols(); ++i) {
    if (!usable(s, i)) continue;
    const double v = has_variance && std::isfinite(s.normal_variance(i)) ? s.normal_variance(i) : 0.0;
    acc.add(s.points.col(i), s.normals.col(i), s.areas(i), v);
  }
  return moment_matrix(acc.sums(), s.position_noise);
}

MomentMatrix moment_matrix(const TriangleMesh& mesh) {
  MomentAccumulator acc(mesh.vertices.cols() > 0 ? Eigen::Vector3d(mesh.vertices.col(0)) : Eigen::Vector3d::Zero());
  for_each_quadrature_sample(mesh, [&](Eigen::Index, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double a) { acc.add(p, n, a); });
  // The count is of quadrature points (3 or 6 per face), which is what the six-sample rule
  // needs: a tetrahedron's 4 faces pin all six motions.
  return moment_matrix(acc.sums());
}

SurfaceSamples quadrature_samples(const TriangleMesh& mesh, std::vector<Eigen::Index>* face_of_sample) {
  const Eigen::Index per_face = mesh.smooth() ? 6 : 3;
  SurfaceSamples s;
  s.points.resize(3, per_face * mesh.faces.cols());
  s.normals.resize(3, s.points.cols());
  s.areas.resize(s.points.cols());
  Eigen::Index k = 0;
  if (face_of_sample) face_of_sample->clear();
  for_each_quadrature_sample(mesh, [&](Eigen::Index face, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double a) {
    s.points.col(k) = p, s.normals.col(k) = n, s.areas(k) = a, ++k;
    if (face_of_sample) face_of_sample->push_back(face);
  });
  s.truncate(k);
  return s;
}

}  // namespace reuleaux
