// Analytic functions of ad(s): the adjoint exponential e^{ad(s)} = Ad(e^S), the derivative of the
// exponential dexp(s) = Σ ad(s)^k / (k+1)!, and its inverse.
//
// ad(s) satisfies its minimal polynomial m(x) = x (x² + θ²)², θ = |ω| (Selig's lecture, §8–10;
// docs/maths.md §5: ad⁵ + 2θ² ad³ + θ⁴ ad = 0), so every analytic f gives
//   f(ad) = f(0) I + c₁ ad + c₂ ad² + c₃ ad³ + c₄ ad⁴,
// the cₖ(θ) being the Hermite interpolant of f at 0 (once) and ±iθ (twice). Closed forms are used
// for θ ≥ 1/2; below that they cancel catastrophically, and cₖ is instead summed from f's Taylor
// series with x^k reduced modulo m(x): exact arithmetic of the same polynomial, with no division.
#pragma once

#include <reuleaux/lie/se3.hpp>

#include <array>

namespace reuleaux {

namespace detail {

template <class S>
using AdCoefficients = std::array<S, 5>;  // f(0), c1..c4

/// cₖ from Taylor coefficients f_k (k = 0..N−1) by reduction of x^k modulo x⁵ + 2θ²x³ + θ⁴x.
template <class S, std::size_t N>
inline AdCoefficients<S> reduce_series(const std::array<S, N>& f, S theta) {
  const S t2 = theta * theta, t4 = t2 * t2;
  AdCoefficients<S> c{f[0], S(0), S(0), S(0), S(0)};
  S r1 = 1, r2 = 0, r3 = 0, r4 = 0;  // x^k mod m in the basis x, x², x³, x⁴; k = 1
  for (std::size_t k = 1; k < N; ++k) {
    c[1] += f[k] * r1;
    c[2] += f[k] * r2;
    c[3] += f[k] * r3;
    c[4] += f[k] * r4;
    // multiply by x: x⁵ ≡ −2θ² x³ − θ⁴ x
    const S n1 = -t4 * r4, n2 = r1, n3 = r2 - S(2) * t2 * r4, n4 = r3;
    r1 = n1, r2 = n2, r3 = n3, r4 = n4;
  }
  return c;
}

// For θ < 1/2 the reduced terms decay at least like (θ/2π)^k or θ^k/k!: 26 terms reach 1e-17.
constexpr std::size_t kSeriesTerms = 26;
template <class S>
inline S series_threshold() {
  return S(0.5);
}

template <class S>
inline std::array<S, kSeriesTerms> exp_taylor(std::size_t shift) {
  // 1/(k+shift)!: shift 0 gives e^x, shift 1 gives (e^x − 1)/x.
  std::array<S, kSeriesTerms> f{};
  S fact = 1;
  for (std::size_t k = 1; k <= shift; ++k) fact *= S(k);
  for (std::size_t k = 0; k < kSeriesTerms; ++k) {
    f[k] = S(1) / fact;
    fact *= S(k + shift + 1);
  }
  return f;
}

template <class S>
inline std::array<S, kSeriesTerms> bernoulli_taylor() {
  // x / (e^x − 1) = Σ B_k x^k / k!, with B₁ = −1/2 and B_odd = 0 beyond.
  const double B[] = {
      1.0,           -0.5, 1.0 / 6,       0, -1.0 / 30,       0, 1.0 / 42,       0, -1.0 / 30,           0, 5.0 / 66, 0, -691.0 / 2730, 0, 7.0 / 6, 0,
      -3617.0 / 510, 0,    43867.0 / 798, 0, -174611.0 / 330, 0, 854513.0 / 138, 0, -236364091.0 / 2730, 0};
  std::array<S, kSeriesTerms> f{};
  double fact = 1;
  for (std::size_t k = 0; k < kSeriesTerms; ++k) {
    if (k > 0) fact *= double(k);
    f[k] = S(B[k] / fact);
  }
  return f;
}

template <class S>
inline Matrix6<S> ad_polynomial(const Twist<S>& s, const AdCoefficients<S>& c) {
  const Matrix6<S> A = ad(s);
  const Matrix6<S> A2 = A * A;
  // f(0) I + A (c1 + c3 A²) + A² (c2 + c4 A²)
  Matrix6<S> inner1 = c[3] * A2;
  inner1.diagonal().array() += c[1];
  Matrix6<S> inner2 = c[4] * A2;
  inner2.diagonal().array() += c[2];
  Matrix6<S> out = A * inner1 + A2 * inner2;
  out.diagonal().array() += c[0];
  return out;
}

}  // namespace detail

/// e^{ad(s)}, in closed form; equals Ad(exp(s)).
template <class S>
inline Matrix6<S> exp_ad(const Twist<S>& s) {
  using std::cos;
  using std::sin;
  const S t = s.omega().norm();
  if (t < detail::series_threshold<S>()) return detail::ad_polynomial(s, detail::reduce_series(detail::exp_taylor<S>(0), t));
  const S st = sin(t), ct = cos(t), t2 = t * t;
  return detail::ad_polynomial<S>(s, {S(1), (S(3) * st - t * ct) / (S(2) * t), (S(4) - S(4) * ct - t * st) / (S(2) * t2),
                                      (st - t * ct) / (S(2) * t2 * t), (S(2) - S(2) * ct - t * st) / (S(2) * t2 * t2)});
}

/// dexp(s) = Σ_{k≥0} ad(s)^k / (k+1)!, the left-trivialised ("spatial") derivative of exp:
/// for a curve x(t) in se(3), (d/dt e^{X}) e^{−X} = dexp(x) ẋ. The body form
/// e^{−X} d/dt e^{X} = dexp(−x) ẋ is `dexp_right`.
template <class S>
inline Matrix6<S> dexp(const Twist<S>& s) {
  using std::cos;
  using std::sin;
  const S t = s.omega().norm();
  if (t < detail::series_threshold<S>()) return detail::ad_polynomial(s, detail::reduce_series(detail::exp_taylor<S>(1), t));
  const S st = sin(t), ct = cos(t), t2 = t * t;
  return detail::ad_polynomial<S>(s, {S(1), (S(4) - S(4) * ct - t * st) / (S(2) * t2), (S(4) * t - S(5) * st + t * ct) / (S(2) * t2 * t),
                                      (S(2) - S(2) * ct - t * st) / (S(2) * t2 * t2), (S(2) * t - S(3) * st + t * ct) / (S(2) * t2 * t2 * t)});
}

/// dexp(s)⁻¹ = x/(e^x − 1) at x = ad(s), in closed form (docs/maths.md §5, with the lecture's lost "+"
/// restored): I − ½ ad + (2/θ² + (θ + 3 sin θ)/(4θ(cos θ − 1))) ad²
///                     + (1/θ⁴ + (θ + sin θ)/(4θ³(cos θ − 1))) ad⁴.
/// Defined for θ < 2π; it grows without bound as θ → 2π, where exp stops being a local
/// diffeomorphism.
template <class S>
inline Matrix6<S> dexp_inverse(const Twist<S>& s) {
  using std::cos;
  using std::sin;
  const S t = s.omega().norm();
  if (t < detail::series_threshold<S>()) return detail::ad_polynomial(s, detail::reduce_series(detail::bernoulli_taylor<S>(), t));
  const S st = sin(t), ct = cos(t), t2 = t * t;
  return detail::ad_polynomial<S>(
      s, {S(1), S(-0.5), S(2) / t2 + (t + S(3) * st) / (S(4) * t * (ct - S(1))), S(0), S(1) / (t2 * t2) + (t + st) / (S(4) * t2 * t * (ct - S(1)))});
}

/// The body ("right") versions: e^{−X} d/dt e^{X} = dexp_right(x) ẋ = dexp(−x) ẋ.
template <class S>
inline Matrix6<S> dexp_right(const Twist<S>& s) {
  return dexp(-s);
}
template <class S>
inline Matrix6<S> dexp_right_inverse(const Twist<S>& s) {
  return dexp_inverse(-s);
}

}  // namespace reuleaux
