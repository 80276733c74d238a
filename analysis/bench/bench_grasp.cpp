// Grasp benchmark over grippable (no-symmetry) parts: generated shapes under random motions, the
// tetrahedron and the hex bolt, and the bundled third-party meshes without symmetry. For each part:
// a certified 7-finger grasp (exact LP), ε of the best of 1000 random 7-sets, after the discrete
// local search and after the Ipopt refinement, and the time; then the same with 9 and 12 fingers on
// a few parts, with ε cross-checked against CGAL's dD hull.
//   build/bin/reuleaux_bench_grasp [meshes_dir]
#include <reuleaux/grasp/grasp.hpp>
#include <reuleaux/grasp/certificate.hpp>
#include <reuleaux/grasp/refine.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/shapes/shapes.hpp>

#ifdef REULEAUX_HAVE_QHULL
#include "../peers/peers.hpp"
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

using namespace reuleaux;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Row {
  std::string name;
  int fingers = 7;
  bool certified = false;
  double random = 0, searched = 0, refined = 0, search_ms = 0, refine_ms = 0, hull_gap = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "meshes";
  std::vector<Row> rows;
  std::vector<std::pair<std::string, TriangleMesh>> parts;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0, 1);
  for (const std::string name : {"box", "ellipsoid", "capped_extrusion"})
    for (int r = 0; r < 5; ++r) {
      const Eigen::Vector3d w = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized() * 2;
      TriangleMesh m = shapes::place(shapes::make(name, {48, 12}), exp(Twist<double>(w, Eigen::Vector3d(N(rng), N(rng), N(rng)))), 10).mesh;
      weld_vertices(m);  // the patches come unshared; the refinement walks across shared edges
      compute_crease_normals(m);
      parts.push_back({name, m});
    }
  parts.push_back({"tetrahedron", shapes::tetrahedron().mesh});
  parts.push_back({"hex_bolt", shapes::hex_bolt().mesh});
  for (const char* f : {"third_party/npm-stl-models/objects/gearwheel.bin.stl", "third_party/trimesh/models/featuretype.STL",
                        "third_party/cgal/data/meshes/ellipsoid.off", "third_party/cgal/data/meshes/pinion.off", "third_party/geomview/dodec.off",
                        "generated/box.off", "generated/ellipsoid.stl"}) {
    try {
      const pipeline::Part p = pipeline::load_part(dir + "/" + f);
      if (p.closed) parts.push_back({f, p.mesh});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
    }
  }
  auto run = [&](const std::string& name, const TriangleMesh& mesh, int fingers) {
    const auto t0 = std::chrono::steady_clock::now();
    const MomentMatrix M = moment_matrix(mesh);
    const Classification c = classify(M);
    if (c.symmetry.dof() != 0 || c.symmetry.pair == LowerPair::insufficient) return;  // not grippable
    GraspOptions opt;
    opt.fingers = fingers;
    const Grasp g = synthesise_grasp(mesh, c.symmetry, M.frame, opt);
    Row r;
    r.name = name, r.fingers = fingers, r.search_ms = ms_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const Grasp refined = g.found ? refine_grasp(mesh, g, opt) : g;
    r.refine_ms = ms_since(t1);
    r.certified = !refined.contacts.empty() && certify_form_closure(refined.contacts, refined.torque_scale, refined.torque_origin).form_closure;
    r.random = g.best_random_epsilon, r.searched = g.searched_epsilon, r.refined = refined.quality.epsilon;
    if (!refined.contacts.empty())
      r.hull_gap = std::abs(hull_epsilon(contact_wrenches(refined.contacts, refined.torque_scale, refined.torque_origin)) - refined.quality.epsilon);
    rows.push_back(r);
  };
  for (const auto& [name, mesh] : parts) run(name, mesh, 7);
  for (const auto& [name, mesh] : parts)
    if (name == "hex_bolt" || name == "tetrahedron" || name == "generated/box.off")
      for (int k : {9, 12}) run(name, mesh, k);

  std::printf(
      "| part | fingers | certified (exact LP) | ε best of 1000 random | after local search | refined (Ipopt) | refined / random | search (ms) | "
      "refine (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  int certified = 0, seven = 0;
  std::vector<double> ratios, refine_gain, total_ms;
  double worst_gap = 0;
  for (const Row& r : rows) {
    std::printf("| %s | %d | %s | %.4f | %.4f | %.4f | %.2f | %.0f | %.0f |\n", r.name.c_str(), r.fingers, r.certified ? "yes" : "**no**", r.random,
                r.searched, r.refined, r.random > 0 ? r.refined / r.random : 0, r.search_ms, r.refine_ms);
    worst_gap = std::max(worst_gap, r.hull_gap);
    total_ms.push_back(r.search_ms + r.refine_ms);
    if (r.fingers != 7) continue;
    ++seven;
    certified += r.certified;
    ratios.push_back(r.random > 0 ? r.refined / r.random : 0);
    refine_gain.push_back(r.searched > 0 ? r.refined / r.searched : 0);
  }
  std::printf(
      "\n7 fingers: %d of %d grippable parts certified (%.1f %%); refined ε / best random: median %.2f, min %.2f; refined / local search: median "
      "%.2f, min %.2f\n",
      certified, seven, 100.0 * certified / std::max(1, seven), median(ratios), *std::min_element(ratios.begin(), ratios.end()), median(refine_gain),
      *std::min_element(refine_gain.begin(), refine_gain.end()));
  std::printf("time per part (search + refinement): median %.0f ms, max %.0f ms; |ε − CGAL dD hull ε| ≤ %.1e over all rows\n", median(total_ms),
              *std::max_element(total_ms.begin(), total_ms.end()), worst_gap);

  // ε of one contact set, side by side: ours (the 7×7 simplex solve, facet enumeration above 7),
  // CGAL's dD triangulation and qhull as GraspIt! calls it. Random contacts in the unit ball with
  // random normals; the agreement is over every set (negative ε included).
  std::printf(
      "\n| contacts | sets | ours (µs) | CGAL dD hull (µs) | CGAL / ours | qhull (µs) | qhull / ours | max abs(ε − CGAL) | max abs(ε − qhull) "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  for (int k : {7, 9, 12}) {
    const int sets = k == 7 ? 3000 : k == 9 ? 500 : 150;
    std::vector<std::vector<Contact>> cs(static_cast<std::size_t>(sets));
    for (auto& c : cs)
      for (int i = 0; i < k; ++i) {
        Eigen::Vector3d p(N(rng), N(rng), N(rng)), n(N(rng), N(rng), N(rng));
        c.push_back({p.normalized() * std::cbrt(std::uniform_real_distribution<double>(0, 1)(rng)), n.normalized(), -1});
      }
    std::vector<double> ours(cs.size()), cgal(cs.size()), qh(cs.size(), NAN);
    auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < cs.size(); ++i) ours[i] = grasp_quality(cs[i], 1.0).epsilon;
    const double t_ours = ms_since(t0) * 1e3 / sets;
    t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < cs.size(); ++i) cgal[i] = hull_epsilon(contact_wrenches(cs[i], 1.0));
    const double t_cgal = ms_since(t0) * 1e3 / sets;
    double t_qhull = NAN, gap_qhull = 0, gap_cgal = 0;
#ifdef REULEAUX_HAVE_QHULL
    t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const WrenchMatrix W = contact_wrenches(cs[i], 1.0);
      qh[i] = peers::qhull_epsilon(W.data(), k);
    }
    t_qhull = ms_since(t0) * 1e3 / sets;
#endif
    for (std::size_t i = 0; i < cs.size(); ++i) {
      gap_cgal = std::max(gap_cgal, std::abs(ours[i] - cgal[i]));
      if (std::isfinite(qh[i])) gap_qhull = std::max(gap_qhull, std::abs(ours[i] - qh[i]));
    }
    std::printf("| %d | %d | %.2f | %.1f | %.2g× | %.1f | %.2g× | %.1e | %.1e |\n", k, sets, t_ours, t_cgal, t_cgal / t_ours, t_qhull,
                t_qhull / t_ours, gap_cgal, gap_qhull);
  }
}
