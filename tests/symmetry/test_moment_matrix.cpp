// The moment matrix against closed-form integrals and an independent direct evaluation of
// λ(s) = ∫(n·v)² / ∫|v|² over raw samples.
#include <catch2/catch.hpp>

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/symmetry/moment_matrix.hpp>
#include <reuleaux/shapes/shapes.hpp>
#include <reuleaux/symmetry/classify.hpp>

#include "support.hpp"

using namespace reuleaux;
using namespace reuleaux::test;

namespace {

/// Splits every face into four (edge midpoints), flat faces only.
TriangleMesh subdivide(const TriangleMesh& m) {
  TriangleMesh out;
  out.vertices.resize(3, m.vertices.cols() + 3 * m.faces.cols());
  out.vertices.leftCols(m.vertices.cols()) = m.vertices;
  out.faces.resize(3, 4 * m.faces.cols());
  Eigen::Index nv = m.vertices.cols();
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const int a = m.faces(0, f), b = m.faces(1, f), c = m.faces(2, f);
    const int ab = int(nv), bc = int(nv + 1), ca = int(nv + 2);
    out.vertices.col(ab) = 0.5 * (m.vertices.col(a) + m.vertices.col(b));
    out.vertices.col(bc) = 0.5 * (m.vertices.col(b) + m.vertices.col(c));
    out.vertices.col(ca) = 0.5 * (m.vertices.col(c) + m.vertices.col(a));
    nv += 3;
    out.faces.col(4 * f) << a, ab, ca;
    out.faces.col(4 * f + 1) << ab, b, bc;
    out.faces.col(4 * f + 2) << ca, bc, c;
    out.faces.col(4 * f + 3) << ab, bc, ca;
  }
  return out;
}

/// λ(s) computed directly from samples in input coordinates, with no normalisation at all.
double direct_lambda(const SurfaceSamples& s, const Twist<double>& t) {
  double num = 0, den = 0;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const Vec3 v = t.velocity(s.points.col(i));
    num += s.areas(i) * std::pow(s.normals.col(i).dot(v), 2);
    den += s.areas(i) * v.squaredNorm();
  }
  return num / den;
}

}  // namespace

TEST_CASE("moment matrix of a square plane patch matches the closed form", "[moment]") {
  TriangleMesh m = shapes::make("plane", {8, 3}).mesh;
  m.corner_normals.resize(3, 0);  // flat faces: exact integration
  const MomentMatrix M = moment_matrix(m);
  // Uniform on [−1,1]²: E y₁² = E y₂² = 1/3, RMS radius L = sqrt(2/3); normalised, w = (y₂, −y₁, 0, 0, 0, 1)/…
  Mat6 expected = Mat6::Zero();
  expected(0, 0) = expected(1, 1) = 0.5;
  expected(5, 5) = 1;
  CHECK(max_abs(M.C - expected) < 1e-13);
  CHECK(M.frame.scale == Approx(std::sqrt(2.0 / 3)).epsilon(1e-13));
  CHECK(M.frame.area == Approx(4).epsilon(1e-13));
  CHECK(max_abs(M.D.topLeftCorner<3, 3>() - Eigen::DiagonalMatrix<double, 3>(0.5, 0.5, 1).toDenseMatrix()) < 1e-13);
}

TEST_CASE("flat-face integration is exact: subdividing the mesh does not change C or D", "[moment]") {
  Rng rng(21);
  for (const std::string name : {"box", "cone", "torus", "helicoid"}) {
    shapes::Shape s = shapes::place(shapes::make(name, {12, 4}), random_motion(rng), rng.uniform(0.1, 10));
    s.mesh.corner_normals.resize(3, 0);
    const MomentMatrix a = moment_matrix(s.mesh), b = moment_matrix(subdivide(subdivide(s.mesh)));
    CHECK(max_abs(a.C - b.C) < 1e-11);
    CHECK(max_abs(a.D - b.D) < 1e-11);
    CHECK(a.frame.scale == Approx(b.frame.scale).epsilon(1e-12));
  }
}

TEST_CASE("a mesh's moment matrix equals that of its quadrature samples with broken faces among them", "[moment]") {
  // moment_matrix(mesh) stages its quadrature points as rows for the block kernel; the samples
  // go through the column path. A face with a NaN corner and a face of zero area must be skipped
  // by both.
  Rng rng(22);
  for (const bool smooth : {false, true}) {
    shapes::Shape s = shapes::place(shapes::make("torus", {40, 13}), random_motion(rng), 3);
    if (!smooth) s.mesh.corner_normals.resize(3, 0);
    TriangleMesh& m = s.mesh;
    const Eigen::Index v = m.vertices.cols(), f = m.faces.cols();
    m.vertices.conservativeResize(3, v + 1);
    m.vertices.col(v).setConstant(std::numeric_limits<double>::quiet_NaN());
    m.faces.conservativeResize(3, f + 2);
    m.faces.col(f) << 0, 1, int(v);  // a NaN corner
    m.faces.col(f + 1) << 2, 2, 3;   // zero area
    if (smooth) {
      m.corner_normals.conservativeResize(3, 3 * (f + 2));
      m.corner_normals.rightCols(6).setConstant(1 / std::sqrt(3.0));
    }
    INFO("smooth " << smooth << " faces " << m.faces.cols());
    const MomentMatrix a = moment_matrix(m), b = moment_matrix(quadrature_samples(m));
    CHECK(a.samples == b.samples);
    CHECK(a.samples == std::size_t((smooth ? 6 : 3) * f));
    CHECK(max_abs(a.C - b.C) < 1e-12);
    CHECK(max_abs(a.D - b.D) < 1e-12);
    CHECK(a.frame.area == Approx(b.frame.area).epsilon(1e-13));
  }
}

TEST_CASE("smooth-normal quadrature converges to the analytic sphere", "[moment]") {
  const MomentMatrix M = moment_matrix(shapes::make("sphere", {256, 8}).mesh);
  Mat6 expected = Mat6::Zero();
  expected.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() / 3;
  CHECK(max_abs(M.C - expected) < 1e-4);
  CHECK(M.frame.scale == Approx(1).epsilon(1e-3));
  CHECK(M.frame.area == Approx(4 * M_PI).epsilon(1e-3));
}

TEST_CASE("the Rayleigh quotient of C and D is the direct ratio of integrals", "[moment]") {
  Rng rng(22);
  std::mt19937_64 gen(22);
  for (const std::string name : {"ellipsoid", "capped_cylinder", "twisted_extrusion"}) {
    const shapes::Shape s = shapes::place(shapes::make(name, {48, 12}), random_motion(rng), rng.uniform(0.01, 100));
    const SurfaceSamples samples = shapes::sample(s, 20000, 0, gen);
    const MomentMatrix M = moment_matrix(samples);
    for (int i = 0; i < 50; ++i) {
      const Twist<double> t(rng.unit() * rng.uniform(0, 2), rng.unit() * s.truth.size * rng.uniform(0, 2));
      const Twist<double> tn = M.frame.to_normalised(t);
      CHECK(M.rayleigh(tn.coeffs) == Approx(direct_lambda(samples, t)).epsilon(1e-9));
      // The frame maps twists back exactly.
      CHECK(max_abs(M.frame.to_input(tn).coeffs - t.coeffs) < 1e-9 * (1 + t.coeffs.norm()));
    }
  }
}

TEST_CASE("the spectrum is independent of position, orientation, scale and normal signs", "[moment]") {
  Rng rng(23);
  const shapes::Shape base = shapes::make("ellipsoid", {48, 12});
  const Vector6<double> ref = spectrum(moment_matrix(base.mesh)).lambda;
  for (int i = 0; i < 30; ++i) {
    const double scale = std::pow(10.0, rng.uniform(-3, 3));
    const SE3<double> g = SE3<double>::translation(rng.in_ball(1e3 * scale)) * random_motion(rng);
    shapes::Shape t = shapes::place(base, g, scale);
    // Flip the orientation of every third face: C sees w wᵀ, blind to the sign of n.
    for (Eigen::Index f = 0; f < t.mesh.faces.cols(); f += 3) t.mesh.corner_normals.middleCols<3>(3 * f) *= -1;
    const Vector6<double> lam = spectrum(moment_matrix(t.mesh)).lambda;
    CHECK(max_abs(lam - ref) < 1e-10);
  }
}

TEST_CASE("sample and mesh moment matrices agree as the sampling densifies", "[moment]") {
  Rng rng(24);
  std::mt19937_64 gen(24);
  const shapes::Shape s = shapes::place(shapes::make("cone", {64, 16}), random_motion(rng), 3.0);
  const MomentMatrix mesh = moment_matrix(s.mesh);
  const MomentMatrix pts = moment_matrix(shapes::sample(s, 400000, 0, gen));
  CHECK(max_abs(mesh.C - pts.C) < 1e-2);
  CHECK(pts.frame.scale == Approx(mesh.frame.scale).epsilon(1e-2));
}

TEST_CASE("degenerate inputs are reported, not classified", "[moment][symmetry]") {
  SurfaceSamples none;
  CHECK(classify(moment_matrix(none)).symmetry.pair == LowerPair::insufficient);

  SurfaceSamples line;
  line.points.resize(3, 100);
  line.normals.resize(3, 100);
  for (int i = 0; i < 100; ++i) line.points.col(i) = Vec3(i, 2 * i, 3 * i), line.normals.col(i) = Vec3(0, 0, 1);
  line.areas = Eigen::VectorXd::Ones(100);
  const Classification c = classify(moment_matrix(line));
  CHECK(c.symmetry.pair == LowerPair::insufficient);
  CHECK(c.symmetry.reason.find("line") != std::string::npos);

  SurfaceSamples few = line;
  few.points.conservativeResize(3, 4);
  few.normals.conservativeResize(3, 4);
  few.areas.conservativeResize(4);
  few.points.col(3) = Vec3(5, 0, 1);
  CHECK(classify(moment_matrix(few)).symmetry.reason.find("too few") != std::string::npos);

  SurfaceSamples nan = line;
  nan.points.col(0).setConstant(std::numeric_limits<double>::quiet_NaN());
  nan.points.col(1) = Vec3(1, 0, 0);
  nan.points.col(2) = Vec3(0, 1, 0);
  // Non-finite samples are skipped, not propagated.
  CHECK(moment_matrix(nan).C.allFinite());
}

TEST_CASE("the block kernel equals a plain sum of outer products whatever the count and the unusable samples", "[moment]") {
  // The accumulator sums whole blocks of 256 in a SIMD kernel (AVX2 and AVX-512 clones on CPUs
  // that have them) and the rest sample by sample; both must give Σ a w wᵀ, Σ a y yᵀ, Σ a y and
  // Σ a of the usable samples, as a direct double loop computes them.
  std::mt19937_64 rng(41);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.1, 2);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const Eigen::Index n : {1, 7, 255, 256, 257, 1000, 3001}) {
    for (int bad = 0; bad < 3; ++bad) {
      SurfaceSamples s;
      s.points.resize(3, n), s.normals.resize(3, n), s.areas.resize(n), s.normal_variance.resize(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        s.points.col(i) = Vec3(g(rng), g(rng), g(rng)) + Vec3(100, -50, 20);
        s.normals.col(i) = Vec3(g(rng), g(rng), g(rng)).normalized();
        s.areas(i) = u(rng), s.normal_variance(i) = 1e-3 * u(rng);
      }
      // bad = 1: a few unusable samples in random places; bad = 2: one in every block.
      std::uniform_int_distribution<Eigen::Index> at(0, n - 1);
      const int spoiled = bad == 0 ? 0 : bad == 1 ? 7 : int(n / 200 + 1);
      for (int k = 0; k < spoiled; ++k) {
        const Eigen::Index i = at(rng);
        // Every kind of value the kernel's check (read off the block's sums) must catch.
        switch (k % 7) {
          case 0: s.points(1, i) = nan; break;
          case 1: s.normals(2, i) = inf; break;
          case 2: s.areas(i) = 0; break;
          case 3: s.areas(i) = nan; break;
          case 4: s.areas(i) = -u(rng); break;
          case 5: s.points(0, i) = -inf; break;
          default: s.normals(0, i) = nan; break;
        }
      }
      MomentSums expected;
      expected.origin = Vec3(100, -50, 20);
      for (Eigen::Index i = 0; i < n; ++i) {
        if (!(s.areas(i) > 0) || !std::isfinite(s.areas(i)) || !s.points.col(i).allFinite() || !s.normals.col(i).allFinite()) continue;
        const Vec3 y = s.points.col(i) - expected.origin, m = y.cross(Vec3(s.normals.col(i)));
        Vector6<double> w;
        w << m, s.normals.col(i);
        expected.C += s.areas(i) * w * w.transpose();
        expected.second += s.areas(i) * y * y.transpose();
        expected.first += s.areas(i) * y;
        expected.area += s.areas(i), expected.variance += s.areas(i) * s.normal_variance(i), ++expected.samples;
        expected.variance_first += s.areas(i) * s.normal_variance(i) * y;
        expected.variance_second += s.areas(i) * s.normal_variance(i) * y * y.transpose();
      }
      MomentAccumulator acc(expected.origin);
      // In two calls split at an odd place, so that a block starts with a part-filled buffer.
      const Eigen::Index split = n / 3;
      acc.add(s, 0, split), acc.add(s, split, n);
      const MomentSums got = acc.sums();
      INFO("n " << n << " bad " << bad);
      CHECK(got.samples == expected.samples);
      CHECK((got.C - expected.C).norm() <= 1e-12 * expected.C.norm());
      CHECK((got.second - expected.second).norm() <= 1e-12 * expected.second.norm());
      CHECK((got.first - expected.first).norm() <= 1e-12 * (expected.area + expected.first.norm()));
      CHECK(got.area == Approx(expected.area).epsilon(1e-13));
      CHECK(got.variance == Approx(expected.variance).epsilon(1e-12));
      CHECK((got.variance_first - expected.variance_first).norm() <= 1e-12 * (expected.variance + expected.variance_first.norm()));
      CHECK((got.variance_second - expected.variance_second).norm() <= 1e-12 * expected.variance_second.norm());
    }
  }
}

TEST_CASE("the normal-noise matrix: σ̄² D for even noise, and additive over pieces about any origin", "[moment]") {
  // ∫ σ² JᵀJ / A against its definition: with one σ² for every sample it is σ̄² D exactly; for
  // uneven σ², a direct sum of σᵢ² Jᵢᵀ Jᵢ in the normalised frame; and the sums of two pieces
  // accumulated about different origins add to the sums of the whole.
  std::mt19937_64 rng(43);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.1, 2);
  const Eigen::Index n = 900;
  SurfaceSamples s;
  s.points.resize(3, n), s.normals.resize(3, n), s.areas.resize(n), s.normal_variance.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    s.points.col(i) = Vec3(g(rng), 2 * g(rng), g(rng)) + Vec3(5, 1, -3);
    s.normals.col(i) = Vec3(g(rng), g(rng), g(rng)).normalized();
    s.areas(i) = u(rng), s.normal_variance(i) = 2e-3;
  }
  MomentMatrix even = moment_matrix(s);
  CHECK((even.noise - 2e-3 * even.D).norm() <= 1e-14 * even.D.norm());

  for (Eigen::Index i = 0; i < n; ++i) s.normal_variance(i) = 1e-3 * u(rng) * (1 + s.points(0, i) * s.points(0, i));
  const MomentMatrix m = moment_matrix(s);
  Matrix6<double> direct = Matrix6<double>::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 y = m.frame.to_normalised(Vec3(s.points.col(i)));
    Eigen::Matrix<double, 3, 6> J;
    J << -hat(y), Eigen::Matrix3d::Identity();
    direct += s.areas(i) * s.normal_variance(i) * J.transpose() * J;
  }
  direct /= s.areas.sum();
  CHECK((m.noise - direct).norm() <= 1e-12 * direct.norm());

  MomentAccumulator a(Vec3(5, 1, -3)), b(Vec3(-40, 7, 2)), whole(Vec3(0, 0, 0));
  a.add(s, 0, 300), b.add(s, 300, n), whole.add(s, 0, n);
  MomentSums sum = a.sums();
  sum += b.sums();
  const MomentSums w = whole.sums().about(sum.origin);
  CHECK((sum.variance_first - w.variance_first).norm() <= 1e-10 * (w.variance + w.variance_first.norm()));
  CHECK((sum.variance_second - w.variance_second).norm() <= 1e-10 * w.variance_second.norm());
}

TEST_CASE("uneven normal noise is corrected motion by motion: a plane with a noisy rim stays planar", "[moment][symmetry]") {
  // A square plane sampled on a grid with exact normals, tilted at random by a known amount that
  // is seven times larger on a strip at one edge (a scan's rim). The mean noise subtracted from every
  // λ is too small for a rotation about the far corner, which moves the rim fastest; the noise
  // matrix ∫ σ² JᵀJ corrects each motion by the noise of the samples it moves.
  std::mt19937_64 rng(44);
  std::normal_distribution<double> g;
  SurfaceSamples s;
  const int side = 200;
  const Eigen::Index n = side * side;
  s.points.resize(3, n), s.normals.resize(3, n), s.areas.setConstant(n, 1.0), s.normal_variance.resize(n);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const Eigen::Index k = i * side + j;
      const double x = -1 + 2 * (i + 0.5) / side, y = -1 + 2 * (j + 0.5) / side;
      const double sigma = x > 0.8 ? 0.2 : 0.03;  // rad per tangent direction
      s.points.col(k) = Vec3(x, y, 0);
      s.normals.col(k) = Vec3(sigma * g(rng), sigma * g(rng), 1).normalized();
      s.normal_variance(k) = sigma * sigma;
    }
  const MomentMatrix m = moment_matrix(s);
  const Classification c = classify(m);
  INFO("corrected sqrt(λ): " << c.corrected_rms_angle.transpose() << ", tolerance " << c.tolerance);
  CHECK(c.symmetry.pair == LowerPair::planar);
  CHECK(c.corrected_rms_angle(2) < 0.5 * c.tolerance);
  // The same moments corrected by the mean alone (the noise matrix replaced by σ̄² D) resist a motion.
  MomentMatrix mean_only = m;
  mean_only.noise = m.normal_variance * m.D;
  const Classification cm = classify(mean_only);
  CHECK(cm.corrected_rms_angle(2) > cm.tolerance);
  CHECK(cm.symmetry.pair != LowerPair::planar);
}
