// The point-cloud statistics, now in the core, against simulation and closed forms.
#include <catch2/catch.hpp>

#include <reuleaux/geometry/cloud_statistics.hpp>

#include "support.hpp"

#include <Eigen/Eigenvalues>

using namespace reuleaux;
using namespace reuleaux::test;

TEST_CASE("the PCA normal variance formula matches simulated fits on noisy planes", "[statistics]") {
  Rng rng(17);
  for (const double sigma : {0.02, 0.05, 0.1}) {
    const int k = 30, trials = 3000;
    double err2 = 0, predicted = 0;
    for (int t = 0; t < trials; ++t) {
      Eigen::Matrix3Xd p(3, k);
      for (int i = 0; i < k; ++i) {
        const double r = std::sqrt(rng.uniform()), a = rng.uniform(0, 2 * M_PI);
        p.col(i) = Vec3(r * std::cos(a), r * std::sin(a), rng.normal(sigma));
      }
      const Eigen::Matrix3Xd q = p.colwise() - p.rowwise().mean();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(q * q.transpose());
      const Vec3 n = es.eigenvectors().col(0);
      err2 += (n.x() * n.x() + n.y() * n.y()) / 2;  // per tangent direction
      predicted += pca_normal_variance(es.eigenvalues()(0) / es.eigenvalues().sum(), k);
    }
    INFO("sigma " << sigma);
    CHECK(predicted / trials == Approx(err2 / trials).epsilon(0.2));
  }
}

TEST_CASE("position noise, areas and neighbourhood size from their closed forms", "[statistics]") {
  // A disk of k samples of area a has λ₀ + λ₁ + λ₂ ≈ k a / 2π … so c = 2π σ² / (k a) gives σ back.
  const int k = 24;
  const double a = 0.01, sigma = 0.003;
  const Eigen::VectorXd areas = Eigen::VectorXd::Constant(100, a);
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(100, 2 * M_PI * sigma * sigma / (k * a));
  CHECK(position_noise_from_fits(c, k, areas) == Approx(sigma).epsilon(1e-12));
  Eigen::VectorXd r2(4), ar, sp;
  r2 << 0.08, 0.08, 0, 0.16;
  areas_from_spacing(r2, 8, ar, sp);
  CHECK(ar(0) == Approx(M_PI * 0.01));
  CHECK(ar(2) == Approx(M_PI * 0.01));  // a duplicate point gets the median area
  CHECK(sp(3) == Approx(std::sqrt(0.02)));
  CHECK(biweight(0) == 1);
  CHECK(biweight(0.5) == Approx(0.5625));
  CHECK(biweight(1) == 0);
  // k = sqrt(4π/a) σ_p / σ_n, within its clamps.
  CHECK(neighbours_for_noise(0.05, 0.01, 10, 0.03) == int(std::ceil(std::sqrt(4 * M_PI / 0.01) * 0.05 / 0.03)));
  CHECK(neighbours_for_noise(0, 0.01, 10, 0.03) == 16);
  CHECK(neighbours_for_noise(1, 0.01, 10, 0.03) == 500);
  CHECK(neighbours_for_noise(1, 0.01, 2, 0.03) == int(M_PI * 0.4 * 0.4 / 0.01));  // the 20 % radius cap
  CHECK(neighbours_for_noise(1, 0.01, 0.5, 0.03) == 16);                          // never below 16
}

TEST_CASE("given normals: the noise estimate recovers a known angular noise", "[statistics]") {
  Rng rng(23);
  const int n = 4000;
  const double sigma = 0.04;
  // Two neighbours' normals with independent errors of σ per tangent direction: their angle is
  // Rayleigh with scale σ√2. Feed such angles as each point's median angle to its neighbours.
  std::vector<double> angle(n), offset(n, 0.0);
  for (int i = 0; i < n; ++i) angle[std::size_t(i)] = std::hypot(rng.normal(sigma * std::sqrt(2.0)), rng.normal(sigma * std::sqrt(2.0)));
  // The median of 10 such draws is not one draw: use single draws, whose median is 1.665 σ.
  Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Random(3, n), nrm = Eigen::Matrix3Xd::Zero(3, n);
  nrm.row(2).setOnes();
  const SurfaceSamples s = weigh_given_normals(p, nrm, std::vector<bool>(n, true), angle, offset, Eigen::VectorXd::Ones(n));
  REQUIRE(s.size() == std::size_t(n));
  CHECK(std::sqrt(s.normal_variance(0)) == Approx(sigma).epsilon(0.05));
}
