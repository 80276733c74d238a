// Views: the engine on what a camera sees, views combined, and views planned (docs/maths.md §8).
#include <reuleaux/visibility/visibility.hpp>

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/lie/describe.hpp>
#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/symmetry/spectrum.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <cmath>

namespace reuleaux::visibility {

using pipeline::Part;
using pipeline::PartKind;
namespace {

/// The samples any of the masks flags.
std::vector<char> union_of(const std::vector<std::vector<char>>& masks, std::size_t size) {
  std::vector<char> any(size, 0);
  for (const auto& m : masks)
    for (std::size_t i = 0; i < size && i < m.size(); ++i) any[i] |= m[i];
  return any;
}

}  // namespace

ViewAnalysis analyze_visible(const SurfaceSamples& all, const std::vector<char>& visible, double total_area, const AnalysisOptions& analysis,
                             const VisibilityOptions& options, double position_noise) {
  ViewAnalysis out;
  std::vector<Eigen::Index> seen;
  for (std::size_t i = 0; i < visible.size() && i < all.size(); ++i)
    if (visible[i]) seen.push_back(Eigen::Index(i));
  SurfaceSamples v = all.select(seen);
  out.visible_samples = seen.size();
  out.visible_area = v.areas.sum();
  out.visible_area_fraction = total_area > 0 ? out.visible_area / total_area : 0;
  Symmetry& sym = out.analysis.classification.symmetry;
  if (seen.empty()) {
    sym.pair = LowerPair::insufficient;
    sym.reason = "nothing of the part is visible from here";
    return out;
  }
  // The moment matrix first, the sagitta after: it is not noise to subtract from C, only slack for
  // the finite-motion check (as for a whole mesh in analyze_part).
  const MomentMatrix m = moment_matrix(v);
  v.position_noise = std::max(v.position_noise, position_noise);
  // The check measures distances to at most 20 000 of the visible samples: their spacing is then a
  // fortieth of the part's radius or less, whose sagitta (h/2)² / 2R is far under the check's threshold,
  // and a tree over the whole fine sampling would cost more than the rest of the view.
  out.analysis = analyze(m, v, spatial::sample_distance(v.thinned(20000)), analysis);
  if (sym.pair == LowerPair::insufficient) return out;
  // The invisible motions first (the symmetry's own twists: they may sit above the threshold when the
  // tolerance does), then any other eigen-motion under the threshold.
  for (std::size_t i = 0; i < sym.twists.size(); ++i) {
    WeakMotion w;
    w.twist = sym.twists[i];
    w.corrected = sym.twist_rms_angle[i];
    w.rms_angle = m.rms_angle(w.twist);
    out.degenerate.push_back(w);
  }
  const auto& weak = out.analysis.classification.weak_motions;
  for (std::size_t i = std::size_t(sym.dof()); i < weak.size(); ++i)
    if (weak[i].corrected < options.registration_threshold) out.degenerate.push_back(weak[i]);
  return out;
}

std::vector<Camera> sphere_of_eyes(const Eigen::Vector3d& center, double distance, int count) {
  std::vector<Camera> eyes;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    // The Fibonacci lattice: equal-area bands in z, longitudes advancing by the golden angle.
    const double z = 1 - (2 * i + 1.0) / count, r = std::sqrt(std::max(0.0, 1 - z * z)), phi = golden * i;
    Camera c;
    c.eye = center + distance * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
    c.target = center;
    eyes.push_back(c);
  }
  return eyes;
}

namespace {

/// The raw moment sums of the samples flagged in any of `masks[chosen]`, about `origin`.
MomentSums union_sums(const SurfaceSamples& s, const std::vector<std::vector<char>>& masks, const std::vector<int>& chosen,
                      const Eigen::Vector3d& origin) {
  MomentAccumulator acc(origin);
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const bool any = std::any_of(chosen.begin(), chosen.end(), [&](int c) { return masks[std::size_t(c)][std::size_t(i)] != 0; });
    if (any) acc.add(s.points.col(i), s.normals.col(i), s.areas(i));
  }
  return acc.sums();
}

/// sqrt(λ), ascending, of λ(s) = ∫_seen (n·v)² / ∫_whole |v|²: the seen part's normal lines against the
/// whole surface's metric and frame. Unlike a view's own spectrum (normalised by its own area) this can
/// only grow as views are added, so views compare on one scale and the whole surface bounds them.
Vector6<double> revealed(const MomentSums& seen, const MomentMatrix& whole) {
  const MomentSums c = seen.about(whole.frame.centroid);
  Vector6<double> scale;
  const double inv_L = 1 / whole.frame.scale;
  scale << inv_L, inv_L, inv_L, 1, 1, 1;
  MomentMatrix m = whole;
  m.C = scale.asDiagonal() * c.C * scale.asDiagonal() / whole.frame.area;
  return spectrum(m).rms_angle();
}

}  // namespace

ViewPlan plan_views(const ViewSampler& sampler, const std::vector<Camera>& candidates, int n, const AnalysisOptions& analysis,
                    const VisibilityOptions& options, const util::Progress& progress) {
  ViewPlan plan;
  const SurfaceSamples& s = sampler.samples();
  const int K = int(candidates.size());
  std::vector<std::vector<char>> masks;
  masks.reserve(candidates.size());
  for (const Camera& c : candidates) {
    util::report(progress, "ray casting the candidate views", double(masks.size()) / double(std::max(K, 1)));
    masks.push_back(sampler.visible(c));
  }
  std::vector<int> everyone(static_cast<std::size_t>(K));
  for (int c = 0; c < K; ++c) everyone[std::size_t(c)] = c;

  // What all candidates see together bounds every choice: its symmetry stays invisible whatever is
  // chosen, so the objective is the weakest of the other motions.
  plan.unrevealable = analyze_visible(s, union_of(masks, s.size()), sampler.area(), analysis, options).analysis.symmetry();
  const int skip = std::clamp(plan.unrevealable.dof(), 0, 5);
  const Eigen::Vector3d origin = s.size() ? Eigen::Vector3d(s.points.col(0)) : Eigen::Vector3d::Zero();
  const MomentSums whole_sums = union_sums(s, {std::vector<char>(s.size(), 1)}, {0}, origin);
  const MomentMatrix whole = moment_matrix(whole_sums);
  if (s.size() == 0 || !degenerate_reason(whole).empty()) return plan;
  auto objective = [&](const std::vector<int>& chosen) { return revealed(union_sums(s, masks, chosen, origin), whole)(skip); };
  plan.all_candidates = objective(everyone);
  plan.whole_surface = revealed(whole_sums, whole)(skip);

  // Greedy: each pick the candidate that most raises the objective with those already chosen.
  std::vector<int> chosen;
  for (int pick = 0; pick < std::min(n, K); ++pick) {
    util::report(progress, "choosing view " + std::to_string(pick + 1) + " of " + std::to_string(std::min(n, K)),
                 double(pick) / double(std::min(n, K)));
    int best = -1;
    double best_value = -1;
    for (int c = 0; c < K; ++c) {
      if (std::find(chosen.begin(), chosen.end(), c) != chosen.end()) continue;
      chosen.push_back(c);
      const double value = objective(chosen);
      chosen.pop_back();
      if (value > best_value) best = c, best_value = value;
    }
    chosen.push_back(best);
  }
  util::report(progress, "improving the plan by swaps");
  // Swaps: replace a chosen view by another candidate while that helps (first improvement, a few passes).
  double value = chosen.empty() ? 0 : objective(chosen);
  for (int pass = 0; pass < 3; ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i < chosen.size(); ++i)
      for (int c = 0; c < K; ++c) {
        if (std::find(chosen.begin(), chosen.end(), c) != chosen.end()) continue;
        const int old = chosen[i];
        chosen[i] = c;
        const double v = objective(chosen);
        if (v > value + 1e-12)
          value = v, improved = true;
        else
          chosen[i] = old;
      }
    if (!improved) break;
  }
  plan.smallest = value;
  for (int c : chosen) plan.cameras.push_back(candidates[std::size_t(c)]);
  return plan;
}

VisibilityReport analyze_views(const Part& part, const VisibilityRequest& request, const AnalysisOptions& analysis, const util::Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  VisibilityReport out;
  out.analysis = analysis;
  const VisibilityOptions& opt = request.options;
  auto aimed = [](Camera c, const Eigen::Vector3d& centroid) {
    if (!c.orientation && !c.target) c.target = centroid;
    return c;
  };
  if (part.kind == PartKind::points) {
    if (request.plan > 0) throw std::invalid_argument(part.path + ": a plan (option plan) needs a mesh (a scan shows only what it shows)");
    const SurfaceSamples& s = part.samples;
    out.total_area = s.areas.sum();
    ViewAnalysis v = analyze_visible(s, std::vector<char>(s.size(), 1), out.total_area, analysis, opt);
    if (!request.views.empty()) v.cameras.push_back(aimed(request.views.front(), s.points * s.areas / out.total_area));
    out.views.push_back(v);
    out.combined = v;
    out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  const ViewSampler sampler(part.mesh, part.closed, opt.samples);
  const SurfaceSamples& s = sampler.samples();
  out.total_area = sampler.area();
  const double sagitta = tessellation_deviation(part.mesh);
  // Each camera is ray cast once; a set of views is the union of theirs.
  auto together = [&](const std::vector<Camera>& cams, const std::vector<std::vector<char>>& masks) {
    ViewAnalysis v = analyze_visible(s, union_of(masks, s.size()), out.total_area, analysis, opt, sagitta);
    for (const Camera& c : cams) v.cameras.push_back(aimed(c, sampler.centroid()));
    return v;
  };
  for (const Camera& c : request.views)
    if (sampler.inside(c.eye))
      throw std::invalid_argument("the eye " + format_vector(c.eye) + " is inside the part: a camera there sees none of its surface");
  std::vector<std::vector<char>> masks;
  for (const Camera& c : request.views) {
    masks.push_back(sampler.visible(c));
    out.views.push_back(together({c}, {masks.back()}));
  }
  if (!request.views.empty()) out.combined = request.views.size() == 1 ? out.views.front() : together(request.views, masks);
  if (request.plan > 0) {
    const Eigen::Vector3d c = sampler.centroid();
    const double radius = (part.mesh.vertices.colwise() - c).colwise().norm().maxCoeff();
    const double distance = request.distance > 0 ? request.distance : 3 * radius;
    out.plan = plan_views(sampler, sphere_of_eyes(c, distance, request.candidates), request.plan, analysis, opt, progress);
    std::vector<std::vector<char>> planned;
    for (const Camera& cam : out.plan->cameras) planned.push_back(sampler.visible(cam));
    out.planned = together(out.plan->cameras, planned);
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace reuleaux::visibility
