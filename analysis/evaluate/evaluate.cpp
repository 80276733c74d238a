// The evaluation harness: labelled random parts of every class under noise, tessellation,
// partial views, outliers and given/estimated normals; the peers (PCL SAC, CGAL Efficient
// RANSAC) on the same clouds; a Markdown report and SVG plots.
//   build/bin/reuleaux_evaluate OUT_DIR [--quick] [--misses]
#include "../peers/peers.hpp"

#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/symmetry/tessellated_screw.hpp>
#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/spatial/threads.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <functional>
#include <numeric>
#include <sstream>

using namespace reuleaux;
using Clock = std::chrono::steady_clock;

namespace {

struct Outcome {
  std::string shape;
  LowerPair truth, found;
  shapes::Errors err;
  double ms;
  std::string seen = {};  ///< what the decision saw, for a wrong answer's row (heavy_noise.md)
};

struct Stats {
  int n = 0, ok = 0;
  int false_symmetries = 0;  ///< a class claiming motions the part resists (not a subgroup of the truth's)
  std::vector<double> axis, pitch, offset, ms;
  void add(const Outcome& o) {
    ++n;
    ms.push_back(o.ms);
    if (o.found != LowerPair::insufficient && !is_subgroup(o.found, o.truth)) ++false_symmetries;
    if (!o.err.class_ok) return;
    ++ok;
    const LowerPair p = o.truth;
    if (p == LowerPair::revolute || p == LowerPair::helical || p == LowerPair::cylindrical || p == LowerPair::prismatic || p == LowerPair::planar)
      axis.push_back(o.err.axis_deg);
    if (p == LowerPair::helical) pitch.push_back(100 * o.err.pitch);
    if (p != LowerPair::none && p != LowerPair::prismatic) offset.push_back(100 * o.err.offset);
  }
};

double pct(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[std::size_t(q * double(v.size() - 1))];
}

std::string f(double x, const char* fmt = "%.3g") {
  if (std::isnan(x)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, fmt, x);
  return b;
}

SE3<double> random_motion(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, M_PI);
  const Eigen::Vector3d w = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized() * U(rng);
  return exp(Twist<double>(w, Eigen::Vector3d(N(rng), N(rng), N(rng)) * 5));
}

double random_scale(std::mt19937_64& rng) { return std::pow(10.0, std::uniform_real_distribution<double>(-1, 2)(rng)); }

/// --misses: every wrong class is written to standard error with what the decision saw, so that a
/// missed goal can be traced to its parts without rerunning them one by one.
bool print_misses = false;
std::string condition = "";

/// Ours on a cloud: estimated (or given) normals, the moment matrix, the decision and the check.
/// The decision on samples ready for the engine, as `reuleaux analyze` makes it after loading a
/// cloud; the time counts from t0 (before the samples were made).
Outcome run_samples(const shapes::Shape& s, const SurfaceSamples& samples, Clock::time_point t0) {
  const spatial::AveragedSurface surface = spatial::averaged_surface(samples);
  const Analysis a = analyze(moment_matrix(samples), samples, spatial::sample_distance(samples), {}, surface.floor);
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  Outcome o{s.name, s.truth.pair, a.symmetry().pair, shapes::compare(s.truth, a.symmetry()), ms};
  if (!o.err.class_ok) {
    // The claim, and why it stood or fell: the corrected sqrt(λ) of the motions against the
    // tolerance (how many motions the moment matrix allowed), and each check's floor ratio against
    // its limit 1 + floor_margin.
    const Classification& c = a.classification;
    std::string w = a.demoted_from.empty() ? "claimed " + std::string(to_string(o.found)) : "claimed " + a.demoted_from + ", demoted";
    w += "; √λ " + f(c.corrected_rms_angle(0)) + " " + f(c.corrected_rms_angle(1)) + " " + f(c.corrected_rms_angle(2)) + " vs tol " + f(c.tolerance);
    std::string floors;
    for (const MotionCheck& m : a.checks)
      if (m.floor_ratio > 0) floors += " ×" + f(m.floor_ratio);
    if (!floors.empty()) w += "; floor" + floors + " (limit ×" + f(1 + CheckOptions().floor_margin) + ")";
    o.seen = w;
  }
  if (print_misses && !o.err.class_ok) {
    // The table's account, and the rest of the spectrum and the checks' distances.
    const Classification& c = a.classification;
    std::fprintf(stderr, "miss [%s] %s: truth %s, found %s; %s; √λ 4–6", condition.c_str(), s.name.c_str(), to_string(o.truth), to_string(o.found),
                 o.seen.c_str());
    for (int i = 3; i < 6; ++i) std::fprintf(stderr, " %.4g", c.corrected_rms_angle(i));
    std::fprintf(stderr, "; noise %.4g; checks", c.noise_rms_angle);
    for (const MotionCheck& m : a.checks) std::fprintf(stderr, " %.4g(in %.2f)", m.distance, m.inside);
    std::fprintf(stderr, "; truth pitch %.4g, claimed axis %.2f° off; why: %s\n", s.truth.pitch,
                 std::acos(std::min(1.0, std::abs(c.symmetry.axis_direction.dot(s.truth.axis_direction)))) * 180 / M_PI, a.symmetry().reason.c_str());
  }
  return o;
}

Outcome run_cloud(const shapes::Shape& s, const SurfaceSamples& raw, bool estimate) {
  const auto t0 = Clock::now();
  return run_samples(s, estimate ? spatial::estimate_normals(raw.points) : spatial::with_given_normals(raw.points, raw.normals), t0);
}

/// Keeps the samples on one side of `cuts` random planes through the centroid (a partial view).
SurfaceSamples partial(const SurfaceSamples& s, int cuts, std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  const Eigen::Vector3d c = s.points.rowwise().mean();
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < cuts; ++i) dirs.push_back(Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized());
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    bool in = true;
    for (const auto& d : dirs) in = in && (s.points.col(i) - c).dot(d) > 0;
    if (in) keep.push_back(i);
  }
  return s.select(keep);
}

/// A simple SVG line chart: one polyline per series over shared x positions.
void svg_chart(const std::string& path, const std::string& title, const std::vector<std::string>& xlabels,
               const std::map<std::string, std::vector<double>>& series, double ymin, double ymax, const std::string& ylabel) {
  const double W = 720, H = 420, L = 60, R = 170, T = 40, B = 50;
  std::ofstream o(path);
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' font-size='12'>\n";
  o << "<rect width='100%' height='100%' fill='white'/><text x='" << L << "' y='22' font-size='15'>" << title << "</text>\n";
  auto X = [&](std::size_t i) { return L + (W - L - R) * (xlabels.size() > 1 ? double(i) / double(xlabels.size() - 1) : 0.5); };
  auto Y = [&](double y) { return T + (H - T - B) * (1 - (y - ymin) / (ymax - ymin)); };
  for (int k = 0; k <= 4; ++k) {
    const double y = ymin + (ymax - ymin) * k / 4;
    o << "<line x1='" << L << "' x2='" << W - R << "' y1='" << Y(y) << "' y2='" << Y(y) << "' stroke='#ddd'/>";
    o << "<text x='" << L - 8 << "' y='" << Y(y) + 4 << "' text-anchor='end'>" << f(y) << "</text>\n";
  }
  for (std::size_t i = 0; i < xlabels.size(); ++i)
    o << "<text x='" << X(i) << "' y='" << H - B + 18 << "' text-anchor='middle'>" << xlabels[i] << "</text>\n";
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 10 << "' text-anchor='middle'>position noise σ, % of bounding-box diagonal</text>";
  o << "<text x='16' y='" << (T + H - B) / 2 << "' transform='rotate(-90 16 " << (T + H - B) / 2 << ")' text-anchor='middle'>" << ylabel
    << "</text>\n";
  const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  int c = 0;
  for (const auto& [name, ys] : series) {
    const char* col = colours[c % 10];
    o << "<polyline fill='none' stroke='" << col << "' stroke-width='2' points='";
    for (std::size_t i = 0; i < ys.size(); ++i)
      if (!std::isnan(ys[i])) o << X(i) << "," << Y(std::clamp(ys[i], ymin, ymax)) << " ";
    o << "'/>\n<text x='" << W - R + 10 << "' y='" << T + 16 * c << "' fill='" << col << "'>" << name << "</text>\n";
    ++c;
  }
  o << "</svg>\n";
}

/// Issue #37: heavy noise. Every kind of shapes::names() and two parts without symmetry (a random
/// blob and a bolt-like part) as clouds of 40 000 and 10 000 points with Gaussian noise of σ = 1, 2
/// and 3 % of the diagonal, normals estimated, three random poses and scales each. A false symmetry
/// is a class claiming a motion the part resists (not a subgroup of the truth's); a miss is any
/// other wrong class. Writes OUT/heavy_noise.md with every wrong answer and what the decision saw.
/// `only`, when not empty, runs that kind alone (the others' clouds are still drawn, so that each
/// run sees the very cloud the full sweep does) and writes no table: for tracing one row.
int heavy_noise(const std::filesystem::path& out, const std::string& only) {
  std::mt19937_64 rng(3737);
  std::vector<std::pair<std::string, std::function<shapes::Shape(int)>>> kinds;
  for (const std::string& name : shapes::names()) kinds.emplace_back(name, [name](int) { return shapes::make(name); });
  kinds.emplace_back("blob", [](int rep) { return shapes::blob(std::uint64_t(11 + rep)); });
  kinds.emplace_back("hex_bolt", [](int) { return shapes::hex_bolt(48); });
  std::ostringstream md, wrong;
  md << "# Heavy noise (issue #37)\n\nGenerated by `build/bin/reuleaux_evaluate " << out.string()
     << " --heavy` (analysis/evaluate/evaluate.cpp). Each of " << kinds.size()
     << " kinds (the 17 of `shapes::names()`, a random blob and a bolt-like part, which have no continuous symmetry) at "
        "three random poses and scales, as a cloud with Gaussian position noise σ (% of the bounding-box diagonal), "
        "normals estimated from the points, default options. A false symmetry claims a motion the part resists; a miss is "
        "any other wrong class (fewer motions, or the right number of the wrong kind). For each wrong answer, what the "
        "decision saw: the class the moment matrix claimed (and whether the check demoted it), the three smallest "
        "noise-corrected sqrt(λ) (rad) against the tolerance, and each claimed motion's floor ratio.\n\n"
        "| points | σ | right | false symmetries | misses |\n|---|---|---|---|---|\n";
  print_misses = true;
  for (const std::size_t points : {std::size_t(40000), std::size_t(10000)})
    for (const double sigma : {1.0, 2.0, 3.0}) {
      Stats st;
      for (const auto& [name, make] : kinds)
        for (int rep = 0; rep < 3; ++rep) {
          const shapes::Shape s = shapes::place(make(rep), random_motion(rng), random_scale(rng));
          const SurfaceSamples raw = shapes::sample(s, points, sigma / 100 * s.truth.size, rng);
          if (!only.empty() && name != only) continue;
          condition = std::to_string(points) + " points, σ " + f(sigma) + " %";
          const Outcome o = run_cloud(s, raw, true);
          st.add(o);
          if (!o.err.class_ok)
            wrong << "| " << points << " | " << f(sigma) << " % | " << name << " | " << to_string(o.truth) << " | " << to_string(o.found) << " | "
                  << (o.found != LowerPair::insufficient && !is_subgroup(o.found, o.truth) ? "false symmetry" : "miss") << " | " << o.seen << " |\n";
        }
      md << "| " << points << " | " << f(sigma) << " % | " << st.ok << " / " << st.n << " | " << st.false_symmetries << " | "
         << st.n - st.ok - st.false_symmetries << " |\n";
      std::fprintf(stderr, "%zu points, σ %.0f %%: %d/%d right, %d false symmetries\n", points, sigma, st.ok, st.n, st.false_symmetries);
    }
  if (!only.empty()) return 0;
  md << "\nEvery wrong answer:\n\n| points | σ | part | truth | found | kind | what the decision saw |\n|---|---|---|---|---|---|---|\n"
     << wrong.str();
  std::ofstream(out / "heavy_noise.md") << md.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: reuleaux_evaluate OUT_DIR [--quick] [--misses] [--heavy [--only KIND]]\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  if (out.string().empty() || out.string()[0] == '-') {
    std::fprintf(stderr, "usage: reuleaux_evaluate OUT_DIR [--quick] [--misses] [--heavy [--only KIND]]\n");
    return 2;
  }
  bool quick = false, heavy = false;
  std::string only;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--heavy")
      heavy = true;
    else if (a == "--only" && i + 1 < argc)
      only = argv[++i];
    else if (a == "--misses")
      print_misses = true;
    else {
      std::fprintf(stderr, "reuleaux_evaluate: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  if (heavy) return heavy_noise(out, only);
  std::mt19937_64 rng(2026);
  const int reps = quick ? 2 : 5;
  const std::size_t points = quick ? 10000 : 20000;
  std::ostringstream md;
  md << "# Reuleaux evaluation\n\nGenerated by `build/bin/reuleaux_evaluate " << out.string() << (quick ? " --quick" : "")
     << "` (analysis/evaluate/evaluate.cpp). Every part is an analytic shape of `reuleaux::shapes` (ground truth in closed form), "
        "placed by a random rigid motion and a random scale in [0.1, 100], sampled with "
     << points << " points uniformly by area unless said otherwise. Default options throughout (tolerance 0.03 rad).\n\n";

  // 1. Noise sweep, estimated normals --------------------------------------------------------
  const std::vector<double> noises = {0, 0.1, 0.2, 0.5, 1, 2};
  std::map<double, Stats> by_noise;
  std::map<std::string, std::vector<double>> acc_by_class;  // class → accuracy per noise
  std::map<std::string, std::map<std::string, int>> confusion;
  std::map<std::pair<std::string, double>, Stats> by_class_noise;
  for (double noise : noises) {
    condition = "noise " + f(noise) + " %";
    for (const std::string& name : shapes::names()) {
      const shapes::Shape base = shapes::make(name, {96, 24});
      for (int r = 0; r < reps; ++r) {
        const shapes::Shape s = shapes::place(base, random_motion(rng), random_scale(rng));
        const SurfaceSamples raw = shapes::sample(s, points, noise / 100 * s.truth.size, rng);
        const Outcome o = run_cloud(s, raw, true);
        by_noise[noise].add(o);
        by_class_noise[{to_string(o.truth), noise}].add(o);
        if (noise <= 0.5) confusion[to_string(o.truth)][to_string(o.found)]++;
      }
    }
    std::fprintf(stderr, "noise %.1f %%: %d/%d\n", noise, by_noise[noise].ok, by_noise[noise].n);
  }
  md << "## Accuracy under position noise (normals estimated from the noisy points)\n\n"
        "| σ (% of diagonal) | parts | class accuracy | false symmetries | axis error median / p90 (°) | pitch error median (%) | axis or centre "
        "offset median (% of size) | time median (ms) |\n|---|---|---|---|---|---|---|---|\n";
  for (double noise : noises) {
    const Stats& s = by_noise[noise];
    md << "| " << noise << " | " << s.n << " | " << f(100.0 * s.ok / s.n, "%.1f") << " % | " << s.false_symmetries << " | " << f(pct(s.axis, 0.5))
       << " / " << f(pct(s.axis, 0.9)) << " | " << f(pct(s.pitch, 0.5)) << " | " << f(pct(s.offset, 0.5)) << " | " << f(pct(s.ms, 0.5), "%.0f")
       << " |\n";
  }
  std::vector<std::string> xl;
  for (double n : noises) xl.push_back(f(n));
  std::map<std::string, std::vector<double>> axis_series;
  for (const auto& [key, st] : by_class_noise) {
    acc_by_class[key.first].push_back(100.0 * st.ok / st.n);
    if (!st.axis.empty()) axis_series[key.first].push_back(pct(st.axis, 0.5));
  }
  svg_chart((out / "accuracy_vs_noise.svg").string(), "Class accuracy versus noise, per class", xl, acc_by_class, 0, 100, "class accuracy (%)");
  svg_chart((out / "axis_error_vs_noise.svg").string(), "Median axis error versus noise, per class", xl, axis_series, 0, 2, "axis error (°)");
  md << "\n![accuracy](accuracy_vs_noise.svg)\n![axis error](axis_error_vs_noise.svg)\n\nPer class (accuracy % at each σ):\n\n| class |";
  for (double n : noises) md << " σ=" << n << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < noises.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [c, v] : acc_by_class) {
    md << "| " << c << " |";
    for (double a : v) md << " " << f(a, "%.0f") << " |";
    md << "\n";
  }
  md << "\nConfusion matrix, σ ≤ 0.5 % (rows: truth, columns: found):\n\n| truth \\ found |";
  const std::vector<std::string> classes = {"none", "revolute", "prismatic", "helical", "cylindrical", "spherical", "planar", "insufficient"};
  for (const auto& c : classes) md << " " << c << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < classes.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [t, row] : confusion) {
    md << "| " << t << " |";
    for (const auto& c : classes) md << " " << (row.count(c) ? std::to_string(row.at(c)) : "") << " |";
    md << "\n";
  }

  // 2. Tessellation --------------------------------------------------------------------------
  md << "\n## Coarse tessellation (meshes, welded, crease-aware smooth normals as the loader makes them; a swept helix's pitch from its "
        "tessellation's own screw)\n\n"
        "| segments per turn | parts | class accuracy | axis error median / p90 (°) | pitch error median (%) |\n|---|---|---|---|---|\n";
  Stats coarse16;
  for (int segs : {16, 24, 32, 64}) {
    Stats st;
    for (const std::string& name : shapes::names()) {
      for (int r = 0; r < reps; ++r) {
        shapes::Shape s = shapes::place(shapes::make(name, {segs, std::max(4, segs / 4)}), random_motion(rng), random_scale(rng));
        const auto t0 = Clock::now();
        TriangleMesh m = s.mesh;
        weld_vertices(m);
        remove_degenerate_faces(m);
        compute_crease_normals(m);
        // The decision and, as analyze_part does for meshes, the tessellation's own screw.
        Analysis a;
        a.moments = moment_matrix(m);
        a.classification = classify(a.moments);
        take_tessellated_screw(m, a);
        st.add({name, s.truth.pair, a.symmetry().pair, shapes::compare(s.truth, a.symmetry()),
                std::chrono::duration<double, std::milli>(Clock::now() - t0).count()});
      }
    }
    md << "| " << segs << " | " << st.n << " | " << f(100.0 * st.ok / st.n, "%.1f") << " % | " << f(pct(st.axis, 0.5)) << " / "
       << f(pct(st.axis, 0.9)) << " | " << f(pct(st.pitch, 0.5)) << " |\n";
    std::fprintf(stderr, "tessellation %d: %d/%d\n", segs, st.ok, st.n);
    if (segs == 16) coarse16 = st;
  }

  // 3. Partial views, outliers, given normals -------------------------------------------------
  const std::vector<std::string> keep_class = {"sphere", "tube", "torus", "helicoid", "extrusion", "plane", "capped_cylinder", "spring", "cone"};
  md << "\n## Partial views, outliers, given versus estimated normals\n\nShapes whose patches keep the class: "
     << "sphere, tube, torus, helicoid, extrusion, plane, capped cylinder, spring, cone. A view is cut from the noise-free "
        "samples by one or two random planes through the centroid and the noise is added after (a scanner sees part of the "
        "true surface; cutting the noisy cloud would keep one sign of the noise wherever a cut grazes the surface, a tilted "
        "rim that is in the data and not in the part). Stray points are drawn uniformly in the cloud's bounding box.\n\n"
        "| condition | parts | class accuracy | axis error median (°) | pitch error median (%) |\n|---|---|---|---|---|\n";
  struct Cond {
    std::string name;
    double noise;
    int cuts;
    double outliers;
    bool estimate;
  };
  std::mt19937_64 view_noise(4242);
  for (const Cond& cond : {Cond{"half view, σ = 0.2 %", 0.2, 1, 0, true}, Cond{"quarter view, σ = 0.2 %", 0.2, 2, 0, true},
                           Cond{"1 % stray points, σ = 0.2 %", 0.2, 0, 0.01, true}, Cond{"5 % stray points, σ = 0.2 %", 0.2, 0, 0.05, true},
                           Cond{"given exact normals, σ = 0.5 %", 0.5, 0, 0, false}, Cond{"estimated normals, σ = 0.5 %", 0.5, 0, 0, true}}) {
    Stats st;
    condition = cond.name;
    for (const std::string& name : keep_class)
      for (int r = 0; r < reps; ++r) {
        const shapes::Shape s = shapes::place(shapes::make(name, {96, 24}), random_motion(rng), random_scale(rng));
        // A view keeps part of the true surface and the scanner's noise comes after: cutting the
        // noisy cloud instead would select points by their noise wherever a cut grazes the surface
        // (a plane cut at 80° to a plane keeps the upper half of the noise over a band 6σ wide),
        // a tilted rim that is in the data, not in the part.
        SurfaceSamples raw = shapes::sample(s, points * (1 + cond.cuts), cond.cuts ? 0.0 : cond.noise / 100 * s.truth.size, rng);
        if (cond.cuts) {
          raw = partial(raw, cond.cuts, rng);
          // The noise has its own generator, so that the parts and views drawn from rng stay those
          // of every earlier evaluation (sample draws its noise variates whatever the noise).
          std::normal_distribution<double> N(0, cond.noise / 100 * s.truth.size);
          for (Eigen::Index i = 0; i < raw.points.cols(); ++i) raw.points.col(i) += Eigen::Vector3d(N(view_noise), N(view_noise), N(view_noise));
        }
        if (cond.outliers > 0) {
          const Eigen::Vector3d lo = raw.points.rowwise().minCoeff(), hi = raw.points.rowwise().maxCoeff();
          std::uniform_real_distribution<double> U(0, 1);
          const auto step = Eigen::Index(1 / cond.outliers);
          for (Eigen::Index i = 0; i < raw.points.cols(); i += step)
            raw.points.col(i) = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(U(rng), U(rng), U(rng)));
        }
        st.add(run_cloud(s, raw, cond.estimate));
      }
    md << "| " << cond.name << " | " << st.n << " | " << f(100.0 * st.ok / st.n, "%.1f") << " % | " << f(pct(st.axis, 0.5)) << " | "
       << f(pct(st.pitch, 0.5)) << " |\n";
    std::fprintf(stderr, "%s: %d/%d\n", cond.name.c_str(), st.ok, st.n);
  }

  // 4. Peers ---------------------------------------------------------------------------------
  spatial::set_threads(1);  // one core for every tool (CGAL and PCL are sequential here)
  md << "\n## Side by side with PCL SACSegmentationFromNormals and CGAL Efficient RANSAC\n\n"
        "Same clouds, with the same PCA normals (estimated once by reuleaux's estimate_normals) given to all three, so "
        "that normal quality does not differ; with exact normals, normal-based fits (CGAL's cylinder axis is a cross "
        "product of two normals) are exact whatever the position noise, which says little about real scans. "
     << points
     << " points. A peer is right when its best primitive is the part's (plane → planar, sphere → spherical, "
        "cylinder → cylindrical, cone → revolute cone, torus → revolute torus); axis error for cylinders, cones and tori.\n\n"
        "| part | σ (%) | tool | primitive right | axis error median (°) | radius error median (%) | time median (ms) "
        "|\n|---|---|---|---|---|---|---|\n";
  struct PeerStats {
    int n = 0, ok = 0;
    std::vector<double> axis, radius, ms;
  };
  std::map<std::string, double> total_ms;
  std::map<std::string, std::vector<double>> axis_by_tool;  // cylinders and cones, all noise levels
  for (const auto& [name, expect] : std::vector<std::pair<std::string, std::string>>{
           {"plane", "plane"}, {"sphere", "sphere"}, {"tube", "cylinder"}, {"cone", "cone"}, {"torus", "torus"}}) {
    for (double noise : {0.0, 0.5, 2.0}) {
      std::map<std::string, PeerStats> ps;
      for (int r = 0; r < reps; ++r) {
        shapes::Shape base = shapes::make(name, {96, 24});
        if (name == "cone") {  // the cone's side only: both peers fit the lateral surface
          TriangleMesh& m = base.mesh;
          Eigen::Index k = 0;
          for (Eigen::Index fi = 0; fi < m.faces.cols(); ++fi) {
            const double zc = (m.vertices(2, m.faces(0, fi)) + m.vertices(2, m.faces(1, fi)) + m.vertices(2, m.faces(2, fi))) / 3;
            if (zc < 1e-9) continue;
            m.faces.col(k) = m.faces.col(fi);
            m.corner_normals.middleCols<3>(3 * k) = m.corner_normals.middleCols<3>(3 * fi);
            ++k;
          }
          m.faces.conservativeResize(3, k);
          m.corner_normals.conservativeResize(3, 3 * k);
        }
        const shapes::Shape s = shapes::place(base, random_motion(rng), random_scale(rng));
        const SurfaceSamples noisy = shapes::sample(s, points, noise / 100 * s.truth.size, rng);
        const auto te = Clock::now();
        const SurfaceSamples raw = spatial::estimate_normals(noisy.points);
        const Eigen::Vector3d axis = s.truth.pair == LowerPair::planar ? s.truth.normal : s.truth.axis_direction;
        auto angle = [&](const Eigen::Vector3d& a) { return std::atan2(a.cross(axis).norm(), std::abs(a.dot(axis))) * 180 / M_PI; };
        // Ours: `reuleaux analyze` on the points alone (normals, decision, check), timed from the points.
        {
          condition = "side by side, σ " + f(noise) + " %";
          const Outcome o = run_samples(s, raw, te);
          PeerStats& p = ps["reuleaux"];
          ++p.n;
          p.ms.push_back(o.ms);
          if (o.err.class_ok) {
            ++p.ok;
            if (name != "plane" && name != "sphere") p.axis.push_back(o.err.axis_deg);
            if (s.truth.radius > 0) p.radius.push_back(100 * o.err.radius);
          }
        }
        // CGAL end to end: its own PCA normals (k = 24), then its RANSAC on them.
        const auto tc = Clock::now();
        peers::Primitive own = peers::cgal_ransac(peers::cgal_pca_normals(noisy.points));
        own.ms = std::chrono::duration<double, std::milli>(Clock::now() - tc).count();
        for (const auto& [tool, prim] : {std::pair{"PCL SAC", peers::pcl_sac(raw)}, std::pair{"CGAL RANSAC", peers::cgal_ransac(raw)},
                                         std::pair{"CGAL RANSAC, own normals, end to end", own}}) {
          PeerStats& p = ps[tool];
          ++p.n;
          p.ms.push_back(prim.ms);
          total_ms[tool] += prim.ms;
          if (prim.type != expect) continue;
          ++p.ok;
          if (name == "plane") p.axis.push_back(angle(prim.axis));
          if (name == "tube" || name == "cone" || name == "torus") p.axis.push_back(angle(prim.axis));
          if (name == "tube" || name == "sphere") p.radius.push_back(100 * std::abs(prim.radius - s.truth.radius) / s.truth.radius);
        }
      }
      for (const auto& [tool, p] : ps) {
        if (name == "tube" || name == "cone") axis_by_tool[tool].insert(axis_by_tool[tool].end(), p.axis.begin(), p.axis.end());
        if (tool == "reuleaux") total_ms[tool] += std::accumulate(p.ms.begin(), p.ms.end(), 0.0);
        md << "| " << name << " | " << noise << " | " << tool << " | " << p.ok << "/" << p.n << " | " << f(pct(p.axis, 0.5)) << " | "
           << f(pct(p.radius, 0.5)) << " | " << f(pct(p.ms, 0.5), "%.0f") << " |\n";
      }
    }
    std::fprintf(stderr, "peers on %s done\n", name.c_str());
  }
  md << "\nOne core for every tool. Our time is `reuleaux analyze` on the points alone: normal estimation, the decision and "
        "the finite-motion check. PCL SAC's and CGAL RANSAC's is detection only, on our normals; \"CGAL RANSAC, own normals, "
        "end to end\" is CGAL's pca_estimate_normals (k = 24) and its RANSAC on those normals, the whole of CGAL's way to the "
        "same answer.\n";

  spatial::set_threads(0);
  // 5. The goals, met or not ------------------------------------------------------------
  Stats low;
  for (double n : noises)
    if (n <= 0.5) {
      const Stats& st = by_noise[n];
      low.n += st.n, low.ok += st.ok;
      low.axis.insert(low.axis.end(), st.axis.begin(), st.axis.end());
      low.pitch.insert(low.pitch.end(), st.pitch.begin(), st.pitch.end());
    }
  const Stats& high = by_noise[2];
  auto verdict = [](bool ok) { return ok ? "met" : "**missed**"; };
  const double acc_low = 100.0 * low.ok / low.n, acc_high = 100.0 * high.ok / high.n;
  const double speed = total_ms["CGAL RANSAC, own normals, end to end"] / std::max(1e-9, total_ms["reuleaux"]);
  const double ax_ours = pct(axis_by_tool["reuleaux"], 0.5), ax_pcl = pct(axis_by_tool["PCL SAC"], 0.5),
               ax_cgal = pct(axis_by_tool["CGAL RANSAC"], 0.5);
  md << "\n## Goals\n\n| goal | measured | |\n|---|---|---|\n";
  md << "| σ ≤ 0.5 %, estimated normals: class accuracy ≥ 98 % | " << f(acc_low, "%.1f") << " % | " << verdict(acc_low >= 98) << " |\n";
  md << "| σ ≤ 0.5 %: axis median ≤ 0.5° | " << f(pct(low.axis, 0.5)) << "° | " << verdict(pct(low.axis, 0.5) <= 0.5) << " |\n";
  md << "| σ ≤ 0.5 %: pitch median ≤ 1 % | " << f(pct(low.pitch, 0.5)) << " % | " << verdict(pct(low.pitch, 0.5) <= 1) << " |\n";
  md << "| σ = 2 %: class accuracy ≥ 90 % | " << f(acc_high, "%.1f") << " % | " << verdict(acc_high >= 90) << " |\n";
  md << "| 16 segments per turn: every class right | " << coarse16.ok << "/" << coarse16.n << " | " << verdict(coarse16.ok == coarse16.n) << " |\n";
  md << "| ≥ 10× faster than CGAL Efficient RANSAC on the same clouds, normals included on both sides | " << f(speed, "%.2f")
     << "× (total time of CGAL end to end / ours, one core each) | " << verdict(speed >= 10) << " |\n";
  md << "| more accurate axes than both peers on cylinders and cones (median over all σ) | ours " << f(ax_ours) << "°, PCL " << f(ax_pcl)
     << "°, CGAL " << f(ax_cgal) << "° | " << verdict(ax_ours < ax_pcl && ax_ours < ax_cgal) << " |\n";
  md << "\nWhy the misses: threads at 2 % were the last under noise. The noise-sized neighbourhoods (radius about 0.6 of the "
        "thread's pitch) blur its flanks until the screw gains only 0.02–0.03 σ over the rotation, less than a fitted pitch gains "
        "from noise alone on parts without one (up to 0.08 σ), so the moment matrix claims the rotation. The positions refuse it "
        "(issue #37, CheckOptions::profile_coherence): under the rotation the thread's offsets from its profile depend on the "
        "angle about the axis. The same offsets follow a helix, whose rate along the axis is the pitch "
        "(ProfileCoherence::helix_pitch, CheckOptions::profile_helix); the screw of that pitch about the axis the offsets refit "
        "is claimed when it shows no such dependence and the moment matrix allows it, else none (a miss, not a false symmetry). "
        "Our time per cloud is dominated by normal estimation (the second, noise-sized PCA), and on a noisy cloud claiming a "
        "rotation by the profile's tests (the side-by-side tables' tubes, cones and tori at 0.5 % and 2 %).\n";
  std::ofstream((out / "report.md").string()) << md.str();
  std::printf("%s", md.str().c_str());
  return 0;
}
