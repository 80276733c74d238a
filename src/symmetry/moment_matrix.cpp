#include <reuleaux/symmetry/moment_matrix.hpp>

#include "../cpu_clones.hpp"

#include <array>
#include <cmath>

namespace reuleaux {
namespace {

/// Σ m y'y'ᵀ of weights m (areas, or areas × σ²) at y' = y + δ, from Σ m y yᵀ, Σ m y and Σ m.
Eigen::Matrix3d shifted_second(const Eigen::Matrix3d& second, const Eigen::Vector3d& first, double mass, const Eigen::Vector3d& delta) {
  return second + first * delta.transpose() + delta * first.transpose() + mass * delta * delta.transpose();
}

/// ∫ m JᵀJ / A from the weighted moments per unit area (second ∫ m y yᵀ, first ∫ m y, mass ∫ m):
/// J(y)ᵀJ(y) = [[|y|² I − y yᵀ, [y]×], [[y]×ᵀ, I]]. With m = 1 about the centroid, D.
Matrix6<double> speed_metric(const Eigen::Matrix3d& second, const Eigen::Vector3d& first, double mass) {
  Matrix6<double> out;
  out.topLeftCorner<3, 3>() = second.trace() * Eigen::Matrix3d::Identity() - second;
  out.topRightCorner<3, 3>() = hat(first);
  out.bottomLeftCorner<3, 3>() = hat(first).transpose();
  out.bottomRightCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
  return out;
}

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
  s.second = shifted_second(second, first, area, delta);
  s.first = first + area * delta;
  s.variance_second = shifted_second(variance_second, variance_first, variance, delta);
  s.variance_first = variance_first + variance * delta;
  return s;
}

MomentSums& MomentSums::operator+=(const MomentSums& other) {
  const MomentSums o = other.about(origin);
  C += o.C, second += o.second, first += o.first;
  area += o.area, variance += o.variance, samples += o.samples;
  variance_first += o.variance_first, variance_second += o.variance_second;
  return *this;
}

namespace {

constexpr int kLanes = 8, kSums = 21 + 6 + 3 + 1;
static_assert(kLanes == MomentAccumulator::kLanes && kSums == MomentAccumulator::kSums);
using Lanes = double[kLanes];

// The 21 + 6 + 3 + 1 sums of eight samples (y, n, a in lanes), lane by lane so that each line is
// one vector operation: w = (y × n, n); C += a w wᵀ (upper triangle); Σ a y yᵀ; Σ a y; Σ a.
// a w_r is formed once per row, so C costs one multiply-add per entry.
[[gnu::always_inline]] inline void accumulate_lanes(const Lanes* in, Lanes* acc) {
  const Lanes &y0 = in[0], &y1 = in[1], &y2 = in[2], &n0 = in[3], &n1 = in[4], &n2 = in[5], &a = in[6];
  Lanes w[6], aw[6];
  for (int j = 0; j < kLanes; ++j) {
    w[0][j] = y1[j] * n2[j] - y2[j] * n1[j];
    w[1][j] = y2[j] * n0[j] - y0[j] * n2[j];
    w[2][j] = y0[j] * n1[j] - y1[j] * n0[j];
    w[3][j] = n0[j], w[4][j] = n1[j], w[5][j] = n2[j];
  }
  for (int r = 0; r < 6; ++r)
    for (int j = 0; j < kLanes; ++j) aw[r][j] = a[j] * w[r][j];
  int k = 0;
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c, ++k)
      for (int j = 0; j < kLanes; ++j) acc[k][j] += aw[r][j] * w[c][j];
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c, ++k)
      for (int j = 0; j < kLanes; ++j) acc[k][j] += a[j] * in[r][j] * in[c][j];
  for (int r = 0; r < 3; ++r, ++k)
    for (int j = 0; j < kLanes; ++j) acc[k][j] += a[j] * in[r][j];
  for (int j = 0; j < kLanes; ++j) acc[k][j] += a[j];
}

REULEAUX_CPU_CLONES void accumulate_buffer(const Lanes* in, Lanes* acc) { accumulate_lanes(in, acc); }

constexpr Eigen::Index kBlock = MomentAccumulator::kBlock;  // 9 rows of 256 doubles stay in L1

using simd::load;
using simd::Quad;
using simd::store;

/// The next block's points, normals and areas (null when there is none to fetch), fetched one
/// 64-byte line per iteration of the block's four passes. Spread so, the fetches overlap the
/// arithmetic; issued all at once at the start of a block they stall it until the line-fill
/// buffers drain, and fetching and summing then take turns.
struct NextBlock {
  const double *p = nullptr, *n = nullptr, *a = nullptr;
  static constexpr int kPointLines = int(3 * kBlock / 8), kAreaLines = int(kBlock / 8);  // 8 doubles a line; n as p
  static constexpr int kSlots = int(kBlock / 4);                                         // iterations of one pass
  static_assert(2 * kPointLines + kAreaLines <= 4 * kSlots, "the four passes fetch every line");
  [[gnu::always_inline]] void fetch(int pass, Eigen::Index i) const {
    const int line = pass * kSlots + int(i / 4);
    if (!p || line >= 2 * kPointLines + kAreaLines) return;
    __builtin_prefetch(line < kPointLines ? p + 8 * line : line < 2 * kPointLines ? n + 8 * (line - kPointLines) : a + 8 * (line - 2 * kPointLines));
  }
};

/// Rows R and R + 1 of C over a block: Σ a w_R w_c (c = R…5) and Σ a w_{R+1} w_c (c = R+1…5),
/// four lanes per sum, all 11 − 2R sums held in registers for the whole block (one multiply-add
/// per entry, no accumulator traffic). Two rows per pass share the loads of w_c: 7 + 5 + 3 loads
/// per four samples for the whole of C instead of 27 row by row.
template <int R>
[[gnu::always_inline]] inline void rows_of_c(const double* const* w, const double* a, const NextBlock& next, Quad* out) {
  constexpr int kFirst = 6 - R, kSecond = 5 - R;
  Quad s[kFirst + kSecond] = {};
  for (Eigen::Index i = 0; i < kBlock; i += 4) {
    next.fetch(R / 2, i);
    const Quad ai = load(a + i), wr = load(w[R] + i), aw = ai * wr, aw1 = ai * load(w[R + 1] + i);
    s[0] += aw * wr;
    for (int c = 1; c < kFirst; ++c) {
      const Quad wc = load(w[R + c] + i);
      s[c] += aw * wc, s[kFirst + c - 1] += aw1 * wc;
    }
  }
  for (int c = 0; c < kFirst + kSecond; ++c) out[c] = s[c];
}

/// kBlock columns of a column-major 3×N matrix (x y z x y z …) into three rows, less `origin`
/// when given. Four columns are three Quads a = [x0 y0 z0 x1], b = [y1 z1 x2 y2],
/// c = [z2 x3 y3 z3]; two blends and a swap of 128-bit halves make u = [x0 y0 | x2 y2],
/// v = [z0 x1 | z2 x3], w = [y1 z1 | y3 z3], and one in-lane shuffle each makes the rows (six
/// single-cycle AVX instructions instead of twelve scalar loads and stores).
[[gnu::always_inline]] inline void deinterleave(const double* xyz, const double* origin, double* x, double* y, double* z) {
#if defined(__GNUC__) && !defined(__clang__)
  typedef long Select __attribute__((vector_size(32)));  // 0–3 pick from the first operand, 4–7 from the second
  const Quad o0 = Quad{} + (origin ? origin[0] : 0.0), o1 = Quad{} + (origin ? origin[1] : 0.0), o2 = Quad{} + (origin ? origin[2] : 0.0);
  for (Eigen::Index i = 0; i < kBlock; i += 4) {
    const Quad a = load(xyz + 3 * i), b = load(xyz + 3 * i + 4), c = load(xyz + 3 * i + 8);
    const Quad u = __builtin_shuffle(a, b, Select{0, 1, 6, 7}), v = __builtin_shuffle(a, c, Select{2, 3, 4, 5}),
               w = __builtin_shuffle(b, c, Select{0, 1, 6, 7});
    store(x + i, __builtin_shuffle(u, v, Select{0, 5, 2, 7}) - o0);
    store(y + i, __builtin_shuffle(u, w, Select{1, 4, 3, 6}) - o1);
    store(z + i, __builtin_shuffle(v, w, Select{0, 5, 2, 7}) - o2);
  }
#else
  for (Eigen::Index i = 0; i < kBlock; ++i) {
    x[i] = xyz[3 * i] - (origin ? origin[0] : 0.0);
    y[i] = xyz[3 * i + 1] - (origin ? origin[1] : 0.0);
    z[i] = xyz[3 * i + 2] - (origin ? origin[2] : 0.0);
  }
#endif
}

/// kBlock samples as rows about the origin (y, n; rows of kBlock doubles) into `acc`, when they
/// are all usable: m = y × n once, then summed row of C by row of C, so that every pass keeps its
/// sums in registers. Whether they are usable is read off the block's own sums rather than a pass
/// of its own (which, first to touch a block from memory, cost as much as the kernel): every
/// value enters some sum with its weight a (Σ a y yᵀ, Σ a n nᵀ within C, Σ a), so with all a > 0
/// the 31 sums are finite exactly when the samples are (finite samples whose sums overflow are
/// then taken one by one, to the same infinite sums). Returns false, adding nothing, otherwise.
[[gnu::always_inline]] inline bool accumulate_rows(const double (*y)[kBlock], const double (*nn)[kBlock], const double* a, const NextBlock& next,
                                                   Lanes* acc) {
  alignas(64) double m[3][kBlock];
  for (Eigen::Index i = 0; i < kBlock; ++i) {
    m[0][i] = y[1][i] * nn[2][i] - y[2][i] * nn[1][i];
    m[1][i] = y[2][i] * nn[0][i] - y[0][i] * nn[2][i];
    m[2][i] = y[0][i] * nn[1][i] - y[1][i] * nn[0][i];
  }
  const double* w[6] = {m[0], m[1], m[2], nn[0], nn[1], nn[2]};
  Quad sums[kSums];
  rows_of_c<0>(w, a, next, sums);       // C's upper triangle row by row: rows 0–1 are entries 0–10,
  rows_of_c<2>(w, a, next, sums + 11);  // rows 2–3 entries 11–17,
  rows_of_c<4>(w, a, next, sums + 18);  // rows 4–5 entries 18–20
  // Σ a y yᵀ (upper triangle), Σ a y, Σ a: ten sums in one pass, and the smallest a.
  Quad t[10] = {}, smallest = load(a);
  for (Eigen::Index i = 0; i < kBlock; i += 4) {
    next.fetch(3, i);
    const Quad ai = load(a + i), y0 = load(y[0] + i), y1 = load(y[1] + i), y2 = load(y[2] + i);
    const Quad ay0 = ai * y0, ay1 = ai * y1, ay2 = ai * y2;
    t[0] += ay0 * y0, t[1] += ay0 * y1, t[2] += ay0 * y2, t[3] += ay1 * y1, t[4] += ay1 * y2, t[5] += ay2 * y2;
    t[6] += ay0, t[7] += ay1, t[8] += ay2, t[9] += ai;
    smallest = smallest < ai ? smallest : ai;
  }
  for (int k = 0; k < 10; ++k) sums[21 + k] = t[k];
  // x·0 is 0 for finite x and NaN otherwise; NaN areas fail `> 0`.
  Quad zero = {};
  for (int k = 0; k < kSums; ++k) zero += sums[k] * 0.0;
  for (int j = 0; j < 4; ++j)
    if (!(zero[j] == 0 && smallest[j] > 0)) return false;
  for (int k = 0; k < kSums; ++k)
    for (int j = 0; j < 4; ++j) acc[k][j] += sums[k][j];
  return true;
}

/// The same straight from column-major 3×N points and normals, about `origin`: transposed once
/// into rows, then summed as rows.
REULEAUX_CPU_CLONES bool accumulate_block(const double* p, const double* n, const double* a, const double* origin, Lanes* acc) {
  alignas(64) double y[3][kBlock], nn[3][kBlock];
  deinterleave(p, origin, y[0], y[1], y[2]);
  deinterleave(n, nullptr, nn[0], nn[1], nn[2]);
  // The next block is fetched while this one is summed (the hardware prefetcher alone leaves
  // much of the bandwidth unused).
  return accumulate_rows(y, nn, a, NextBlock{p + 3 * kBlock, n + 3 * kBlock, a + kBlock}, acc);
}

/// The same from samples staged as rows (the mesh quadrature writes them so: no transposition).
REULEAUX_CPU_CLONES bool accumulate_row_block(const double (*y)[kBlock], const double (*nn)[kBlock], const double* a, Lanes* acc) {
  return accumulate_rows(y, nn, a, NextBlock{}, acc);
}

}  // namespace

void MomentAccumulator::flush() {
  for (int j = filled_; j < kLanes; ++j) buf_[6][j] = 0;  // padding lanes weigh nothing
  accumulate_buffer(buf_, acc_);
  filled_ = 0;
}

void MomentAccumulator::add(const SurfaceSamples& s, Eigen::Index begin, Eigen::Index end) {
  if (end <= begin) return;
  const bool has_variance = s.normal_variance.size() == s.points.cols();
  add_columns(s.points.col(begin).data(), s.normals.col(begin).data(), s.areas.data() + begin,
              has_variance ? s.normal_variance.data() + begin : nullptr, end - begin);
}

void MomentAccumulator::add_columns(const double* p, const double* n, const double* a, const double* variance, Eigen::Index count) {
  const auto sigma2 = [&](Eigen::Index i) { return variance && std::isfinite(variance[i]) ? variance[i] : 0.0; };
  const auto one = [&](Eigen::Index i) {
    if (usable_sample(p + 3 * i, n + 3 * i, a[i]))
      add(Eigen::Map<const Eigen::Vector3d>(p + 3 * i), Eigen::Map<const Eigen::Vector3d>(n + 3 * i), a[i], sigma2(i));
  };
  Eigen::Index i = 0;
  // Whole blocks through the block kernel; a block with an unusable sample goes sample by
  // sample, through the buffer, until the buffer is empty again.
  while (i + kBlock <= count) {
    if (filled_ != 0) {
      one(i++);
      continue;
    }
    if (!accumulate_block(p + 3 * i, n + 3 * i, a + i, origin_.data(), acc_)) {
      for (const Eigen::Index stop = i + kBlock; i < stop;) one(i++);
      continue;
    }
    if (variance)
      for (Eigen::Index j = i; j < i + kBlock; ++j)
        if (const double w = a[j] * sigma2(j); w > 0) add_variance(Eigen::Map<const Eigen::Vector3d>(p + 3 * j) - origin_, w);
    count_ += std::size_t(kBlock);
    i += kBlock;
  }
  for (; i < count; ++i) one(i);
}

void MomentAccumulator::add_rows(const double* y, const double* n, const double* a) {
  using Rows = const double(*)[kBlock];
  if (accumulate_row_block(reinterpret_cast<Rows>(y), reinterpret_cast<Rows>(n), a, acc_))
    count_ += std::size_t(kBlock);
  else
    add_row_samples(y, n, a, kBlock);
}

void MomentAccumulator::add_row_samples(const double* y, const double* n, const double* a, Eigen::Index count) {
  for (Eigen::Index i = 0; i < count; ++i) {
    const Eigen::Vector3d yi(y[i], y[kBlock + i], y[2 * kBlock + i]), ni(n[i], n[kBlock + i], n[2 * kBlock + i]);
    if (usable_sample(yi.data(), ni.data(), a[i])) add_about_origin(yi, ni, a[i]);
  }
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
  s.variance_first = variance_first_;
  s.variance_second = variance_second_;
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
  m.D = speed_metric(m.second, m.first, 1);
  m.normal_variance = sums.variance / area;
  // The same metric weighted by σ² (its first moment need not vanish at the centroid).
  m.noise = speed_metric(s.variance_second * (inv_L * inv_L / area), s.variance_first * (inv_L / area), m.normal_variance);
  m.position_variance = std::pow(position_noise / m.frame.scale, 2);
  return m;
}

namespace {

// Degree-4, 6-point rule on the triangle (Dunavant 1985, table for p = 4): barycentric points
// and weights summing to 1.
constexpr double kD4a = 0.445948490915965, kD4b = 0.091576213509771;
constexpr double kD4wa = 0.223381589678011, kD4wb = 0.109951743655322;
const std::array<std::array<double, 4>, 6> kDunavant4 = {{
    {1 - 2 * kD4a, kD4a, kD4a, kD4wa},
    {kD4a, 1 - 2 * kD4a, kD4a, kD4wa},
    {kD4a, kD4a, 1 - 2 * kD4a, kD4wa},
    {1 - 2 * kD4b, kD4b, kD4b, kD4wb},
    {kD4b, 1 - 2 * kD4b, kD4b, kD4wb},
    {kD4b, kD4b, 1 - 2 * kD4b, kD4wb},
}};

/// Calls f(face, p, n, a) for the quadrature samples of every face with positive area.
template <class F>
[[gnu::always_inline]] inline void for_each_quadrature_sample(const TriangleMesh& mesh, F&& f) {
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
    const Eigen::Vector3d na = mesh.corner_normals.col(3 * i), nb = mesh.corner_normals.col(3 * i + 1), nc = mesh.corner_normals.col(3 * i + 2);
    for (const auto& q : kDunavant4) {
      Eigen::Vector3d n = q[0] * na + q[1] * nb + q[2] * nc;
      const double len = n.norm();
      // Opposite corner normals cancelling is a broken input; fall back to the face normal.
      n = len > 1e-6 ? Eigen::Vector3d(n / len) : Eigen::Vector3d(cr / twice_area);
      f(i, q[0] * a + q[1] * b + q[2] * c, n, area * q[3]);
    }
  }
}

}  // namespace

MomentMatrix moment_matrix(const SurfaceSamples& s) {
  // The first usable sample is the origin of the sums: a point of the surface.
  Eigen::Index first = 0;
  while (first < s.points.cols() && !s.usable(first)) ++first;
  MomentAccumulator acc(first < s.points.cols() ? Eigen::Vector3d(s.points.col(first)) : Eigen::Vector3d::Zero());
  acc.add(s, first, s.points.cols());
  return moment_matrix(acc.sums(), s.position_noise);
}

namespace {

/// The mesh's quadrature samples into `acc`, staged in blocks as rows about its origin for the
/// block kernel. A clone of its own: the per-face set-up (gathers, a cross product, a square root
/// and a division) costs more than the block kernel it feeds.
REULEAUX_CPU_CLONES void add_quadrature(const TriangleMesh& mesh, MomentAccumulator& acc) {
  alignas(64) double y[3][kBlock], n[3][kBlock], a[kBlock];
  const Eigen::Vector3d o = acc.origin();
  Eigen::Index staged = 0;
  for_each_quadrature_sample(mesh, [&](Eigen::Index, const Eigen::Vector3d& pi, const Eigen::Vector3d& ni, double ai) {
    for (int r = 0; r < 3; ++r) y[r][staged] = pi[r] - o[r], n[r][staged] = ni[r];
    a[staged] = ai;
    if (++staged == kBlock) acc.add_rows(y[0], n[0], a), staged = 0;
  });
  acc.add_row_samples(y[0], n[0], a, staged);
}

}  // namespace

MomentMatrix moment_matrix(const TriangleMesh& mesh) {
  MomentAccumulator acc(mesh.vertices.cols() > 0 ? Eigen::Vector3d(mesh.vertices.col(0)) : Eigen::Vector3d::Zero());
  add_quadrature(mesh, acc);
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
