// Shared helpers for the tests: seeded random Lie group elements, including the angles where
// closed forms are hardest (0, 1e-12, 1e-8, 1e-4, π − 1e-4, π − 1e-9, π).
#pragma once

#include <reuleaux/lie/se3.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

namespace reuleaux::test {

/// A fresh, empty folder for one test, named after it and this process.
inline std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("reuleaux_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// A file's bytes.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

using Vec3 = Vector3<double>;
using Vec6 = Vector6<double>;
using Mat3 = Matrix3<double>;
using Mat6 = Matrix6<double>;

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(std::uint64_t seed = 12345) : gen(seed) {}
  double uniform(double a = 0, double b = 1) { return std::uniform_real_distribution<double>(a, b)(gen); }
  double normal(double sd = 1) { return std::normal_distribution<double>(0, sd)(gen); }
  Vec3 unit() {
    Vec3 x(normal(), normal(), normal());
    return x.normalized();
  }
  Vec3 in_ball(double r) { return unit() * r * std::cbrt(uniform()); }
};

/// The angles every property test must cover, then uniform ones in (0, π).
inline std::vector<double> hard_angles() { return {0.0, 1e-12, 1e-8, 1e-4, 1e-2, 0.5, M_PI - 1e-4, M_PI - 1e-9, M_PI}; }

/// The i-th test angle: the hard ones first, then uniform on [0, π).
inline double test_angle(Rng& rng, int i) {
  const auto hard = hard_angles();
  return i < int(hard.size()) * 8 ? hard[i % hard.size()] : rng.uniform(0, M_PI);
}

inline Twist<double> random_twist(Rng& rng, double angle, double translation_scale = 2.0) {
  return Twist<double>(rng.unit() * angle, rng.in_ball(translation_scale));
}

inline SE3<double> random_motion(Rng& rng, double angle = -1) {
  if (angle < 0) angle = rng.uniform(0, M_PI);
  return exp(random_twist(rng, angle));
}

inline double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

/// Degrees between two lines (either sign).
inline double line_degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / M_PI;
}

}  // namespace reuleaux::test
