// Evaluation of `reuleaux visibility` (issue #17): the closed forms, agreement with PCL's
// CovarianceSampling condition number over many views, time per view on parts of about 10⁵
// triangles beside PCL's condition number on the same visible points, and the real Kinect scenes
// of mOSD (each labelled object as the camera saw it).
//
//   reuleaux_evaluate_visibility [--mosd DIR] [--eyes N]
#include <reuleaux/lie/describe.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/io/formats.hpp>
#include <reuleaux/visibility/visibility.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include <Eigen/Eigenvalues>

#include "peer_covariance.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

using namespace reuleaux;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

pipeline::Part part_of(const TriangleMesh& m) { return pipeline::mesh_part(m); }

visibility::Camera eye_at(const Eigen::Vector3d& eye) {
  visibility::Camera c;
  c.eye = eye;
  return c;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void closed_forms() {
  struct Case {
    const char* shape;
    Eigen::Vector3d eye;
    const char* view;
    int expected;
  };
  const Case cases[] = {{"box", {0, 0, 6}, "face-on", 3},
                        {"box", {4, 3, 5}, "corner", 0},
                        {"capped_cylinder", {6, 1, 0.2}, "side", 2},
                        {"capped_cylinder", {0.1, -0.2, 6}, "above", 3},
                        {"capped_cylinder", {0, 4, 4}, "45°", 1},
                        {"sphere", {2, -3, 1}, "any", 3},
                        {"cone", {0, 0, 6}, "apex on", 1},
                        {"torus", {0, 0, 8}, "above", 1}};
  std::printf("## Closed forms\n\n| part | view | expected invisible | found | class | visible |\n|---|---|---|---|---|---|\n");
  int right = 0, total = 0;
  for (const Case& c : cases) {
    visibility::VisibilityRequest r;
    r.views = {eye_at(c.eye)};
    const visibility::ViewAnalysis v = visibility::analyze_views(part_of(shapes::make(c.shape).mesh), r).views.front();
    const int dof = v.analysis.symmetry().dof();
    right += dof == c.expected, ++total;
    std::printf("| %s | %s | %d | %d | %s | %.1f %% |\n", c.shape, c.view, c.expected, dof, to_string(v.analysis.symmetry().pair),
                100 * v.visible_area_fraction);
  }
  std::printf("\n%d/%d exact.\n\n", right, total);
}

void against_pcl(int eyes) {
  std::printf("## Registration verdict against PCL CovarianceSampling\n\n");
  std::printf(
      "Views of 8 parts from %d eyes each on a sphere of radius 6 (the parts are about 2 across); PCL gets the\n"
      "same visible samples (equal areas, so its unweighted sums weigh the surface as ours do).\n\n",
      eyes);
  std::map<std::string, std::vector<double>> cond_by_verdict;
  std::vector<double> ours, theirs;
  for (const char* shape : {"box", "capped_cylinder", "sphere", "ellipsoid", "cone", "torus", "capped_extrusion", "revolution"}) {
    const pipeline::Part p = part_of(shapes::make(shape).mesh);
    const visibility::ViewSampler sampler(p.mesh, p.closed, 8000);
    for (const visibility::Camera& c : visibility::sphere_of_eyes(Eigen::Vector3d(0.05, -0.03, 0.02), 6, eyes)) {
      const std::vector<char> seen = sampler.visible(c);
      std::vector<Eigen::Index> idx;
      for (std::size_t i = 0; i < seen.size(); ++i)
        if (seen[i]) idx.push_back(Eigen::Index(i));
      if (idx.size() < 100) continue;
      const double cond = peers::pcl_condition_number(sampler.samples().select(idx));
      AnalysisOptions unchecked;
      unchecked.check.enabled = false;
      const visibility::ViewAnalysis a =
          visibility::analyze_visible(sampler.samples(), seen, sampler.area(), unchecked, visibility::VisibilityOptions{});
      const double weakest = a.analysis.classification.spectrum.rms_angle()(0);
      const std::string verdict = a.analysis.symmetry().dof() > 0 ? "invisible motion (sqrt λ < 0.03)"
                                  : a.degenerate_registration()   ? "weak (0.03 ≤ sqrt λ < 0.1)"
                                                                  : "well-conditioned (sqrt λ ≥ 0.1)";
      cond_by_verdict[verdict].push_back(cond);
      ours.push_back(-std::log(std::max(weakest, 1e-12)));
      theirs.push_back(std::isfinite(cond) ? std::log(cond) : 1e9);
    }
  }
  std::printf("| our verdict | views | PCL condition number: min | median | max |\n|---|---|---|---|---|\n");
  for (const auto& [verdict, conds] : cond_by_verdict) {
    const auto [lo, hi] = std::minmax_element(conds.begin(), conds.end());
    std::printf("| %s | %zu | %.3g | %.3g | %.3g |\n", verdict.c_str(), conds.size(), *lo, median(conds), *hi);
  }
  std::printf("\nSpearman rank correlation of −log sqrt(λ_min) and log(PCL condition number): %.3f over %zu views.\n\n",
              peers::rank_correlation(ours, theirs), ours.size());
}

void timing() {
  std::printf("## Time per view, parts of about 10⁵ triangles\n\n");
  std::printf(
      "Best of 3 per view (both cores, OpenMP ray casting). PCL's condition number is computed on the visible\n"
      "samples our ray casting found: it does the cheaper half of the job (no visibility, no motions).\n\n");
  std::printf(
      "| part | faces | samples | sampler build | ray casting | analysis + check | view total | PCL condition number |\n"
      "|---|---|---|---|---|---|---|---|\n");
  shapes::Resolution res;
  res.segments_per_turn = 256;
  res.segments_per_unit = 50;
  for (const char* shape : {"capped_cylinder", "torus", "revolution"}) {
    const pipeline::Part p = part_of(shapes::make(shape, res).mesh);
    const auto t0 = std::chrono::steady_clock::now();
    const visibility::ViewSampler sampler(p.mesh, p.closed, 60000);
    const double build = ms_since(t0);
    double cast = 1e300, analysis = 1e300, pcl = 1e300;
    for (int trial = 0; trial < 3; ++trial) {
      auto t1 = std::chrono::steady_clock::now();
      const std::vector<char> seen = sampler.visible(eye_at({3, 2, 4}));
      cast = std::min(cast, ms_since(t1));
      t1 = std::chrono::steady_clock::now();
      const visibility::ViewAnalysis a =
          visibility::analyze_visible(sampler.samples(), seen, sampler.area(), AnalysisOptions{}, visibility::VisibilityOptions{});
      analysis = std::min(analysis, ms_since(t1));
      std::vector<Eigen::Index> idx;
      for (std::size_t i = 0; i < seen.size(); ++i)
        if (seen[i]) idx.push_back(Eigen::Index(i));
      const SurfaceSamples v = sampler.samples().select(idx);
      t1 = std::chrono::steady_clock::now();
      (void)peers::pcl_condition_number(v);
      pcl = std::min(pcl, ms_since(t1));
    }
    std::printf("| %s | %zu | %zu | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.1f ms |\n", shape, p.mesh.num_faces(), sampler.samples().size(), build,
                cast, analysis, cast + analysis, pcl);
  }
  std::printf("\n");
}

void mosd(const std::string& dir) {
  std::printf("## Real Kinect scenes (mOSD): each labelled object as the camera saw it\n\n");
  std::printf(
      "Points of one object label (10k+i), normals estimated; the camera at the origin. Kinect normals scatter by\n"
      "about 0.1 rad on flat ground (see the patches evaluation), so both the default tolerance and 0.12 are shown.\n\n");
  std::printf(
      "| scene | object | points | class (τ 0.03) | class (τ 0.12) | axis to table normal | motions registration cannot fix (τ 0.12, sqrt λ < 0.1) "
      "|\n|---|---|---|---|---|---|---|\n");
  for (const char* scene : {"learn34.pcd", "learn40.pcd", "learn0.pcd"}) {
    std::ifstream in(dir + "/" + scene, std::ios::binary);
    if (!in) {
      std::printf("| %s | (not found in %s) | | | | |\n", scene, dir.c_str());
      continue;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    const io::RawGeometry raw = io::read_pcd(ss.str());
    std::map<int, std::vector<Eigen::Index>> objects;
    // The table's normal (labels 1–9) by PCA, to judge the objects' axes: a can stands upright on it.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    double count = 0;
    for (Eigen::Index i = 0; i < raw.vertices.cols(); ++i)
      if (raw.vertices.col(i).allFinite() && raw.labels.size() == raw.vertices.cols() && raw.labels(i) >= 1 && raw.labels(i) < 10)
        mean += raw.vertices.col(i), scatter += raw.vertices.col(i) * raw.vertices.col(i).transpose(), ++count;
    mean /= std::max(count, 1.0);
    const Eigen::Vector3d table =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter / std::max(count, 1.0) - mean * mean.transpose()).eigenvectors().col(0);
    for (Eigen::Index i = 0; i < raw.vertices.cols(); ++i)
      if (raw.vertices.col(i).allFinite() && raw.labels.size() == raw.vertices.cols() && raw.labels(i) >= 10)
        objects[int(raw.labels(i))].push_back(i);
    for (const auto& [label, idx] : objects) {
      if (idx.size() < 300) continue;
      Eigen::Matrix3Xd pts(3, Eigen::Index(idx.size()));
      for (std::size_t k = 0; k < idx.size(); ++k) pts.col(Eigen::Index(k)) = raw.vertices.col(idx[k]);
      const pipeline::Part cloud = pipeline::cloud_part(pts);
      visibility::VisibilityRequest r;
      r.views = {eye_at(Eigen::Vector3d::Zero())};
      const visibility::ViewAnalysis a = visibility::analyze_views(cloud, r).views.front();
      AnalysisOptions wide;
      wide.classify.tolerance = 0.12;
      const visibility::ViewAnalysis b = visibility::analyze_views(cloud, r, wide).views.front();
      std::string motions;
      for (const WeakMotion& w : b.degenerate) {
        char buf[64];
        std::snprintf(buf, sizeof buf, " [%.3f]", w.corrected);
        motions += (motions.empty() ? "" : "; ") + describe(w.twist, 3, b.analysis.moments.frame.centroid) + buf;
      }
      const Symmetry& sb = b.analysis.symmetry();
      char axis[32] = "";
      if (sb.pair == LowerPair::revolute || sb.pair == LowerPair::cylindrical || sb.pair == LowerPair::helical)
        std::snprintf(axis, sizeof axis, "%.1f°", std::acos(std::min(1.0, std::abs(sb.axis_direction.dot(table)))) * 180 / M_PI);
      std::printf("| %s | %d | %zu | %s | %s | %s | %s |\n", scene, label, idx.size(), to_string(a.analysis.symmetry().pair), to_string(sb.pair),
                  axis, motions.empty() ? "none" : motions.c_str());
    }
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string mosd_dir = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/third_party/pcl-data/mOSD";
  int eyes = 24;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--mosd") mosd_dir = argv[i + 1];
    if (std::string(argv[i]) == "--eyes") eyes = std::stoi(argv[i + 1]);
  }
  closed_forms();
  against_pcl(eyes);
  timing();
  mosd(mosd_dir);
  return 0;
}
