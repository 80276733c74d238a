// Segmentation by local slippage (docs/maths.md §6).
//
// 1. Seeds in order of smoothness (the largest normal turn to a neighbour, smallest first).
// 2. A seed's region starts as its nearest `seed_samples` samples and is classified by the
//    whole-part engine. It then grows best-fitting element first: an element joins when every
//    sample's normal line is nearly annihilated by the region's motions, |n·(ω×p + v)| / |ω×p + v|
//    ≤ growth × tolerance. Every 30 % of growth the region is reclassified; a small region of a
//    curved surface looks planar, so the class may change (planar → cylindrical → revolute …);
//    when the grown region has no symmetry left it goes back to the last checkpoint and stops. (The
//    element test stops it at creases and tangent junctions well before that.)
// 3. Regions that never got established and stay small are dissolved; what no region claims
//    becomes `none` patches by connectivity. Adjacent patches whose union keeps the class merge;
//    patches under the minimum area fold into the neighbour they fit best.
#include <reuleaux/symmetry/patches.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <complex>
#include <cmath>
#include <numeric>
#include <queue>

namespace reuleaux {

const char* to_string(SurfaceType s) {
  switch (s) {
    case SurfaceType::plane: return "plane";
    case SurfaceType::sphere: return "sphere";
    case SurfaceType::cylinder: return "cylinder";
    case SurfaceType::cone: return "cone";
    case SurfaceType::torus: return "torus";
    case SurfaceType::revolution: return "revolution";
    case SurfaceType::extrusion: return "extrusion";
    case SurfaceType::helical: return "helical";
    case SurfaceType::free: return "free";
  }
  return "?";
}

namespace {

using Vec3 = Eigen::Vector3d;
using Index = Eigen::Index;

bool symmetric(const Classification& c) { return c.symmetry.dof() > 0; }

/// The neighbours of element e.
struct Neighbours {
  const Index* b;
  const Index* e;
  const Index* begin() const { return b; }
  const Index* end() const { return e; }
};
Neighbours neighbours(const SurfaceGraph& g, Index e) {
  return {g.adjacency.data() + g.adjacency_offsets[std::size_t(e)], g.adjacency.data() + g.adjacency_offsets[std::size_t(e) + 1]};
}
/// The elements e touches, across creases too.
Neighbours touching(const SurfaceGraph& g, Index e) {
  if (g.touching_offsets.size() != g.size() + 1) return neighbours(g, e);
  return {g.touching.data() + g.touching_offsets[std::size_t(e)], g.touching.data() + g.touching_offsets[std::size_t(e) + 1]};
}

double element_area(const SurfaceGraph& g, Index e) {
  double a = 0;
  for (Index j = g.first_sample[std::size_t(e)]; j < g.first_sample[std::size_t(e) + 1]; ++j) a += g.samples.areas(j);
  return a;
}

void add_element(MomentAccumulator& acc, const SurfaceGraph& g, Index e) {
  acc.add(g.samples, g.first_sample[std::size_t(e)], g.first_sample[std::size_t(e) + 1]);
}

/// The largest angle (rad) between a sample's normal line and the velocity of any of the motions
/// there, as the sine |n·u| / |u|; u is floored at `near` so that points on a rotation axis, which
/// barely move, do not decide.
double deviation(const SurfaceGraph& g, Index e, const std::vector<Twist<double>>& motions, double near) {
  double worst = 0;
  for (Index j = g.first_sample[std::size_t(e)]; j < g.first_sample[std::size_t(e) + 1]; ++j) {
    if (!g.samples.usable(j)) continue;
    const Vec3 p = g.samples.points.col(j), n = g.samples.normals.col(j);
    for (const Twist<double>& s : motions) {
      const Vec3 u = s.velocity(p);
      worst = std::max(worst, std::abs(n.dot(u)) / std::max(u.norm(), near));
    }
  }
  return worst;
}

/// The noise allowance of an element: twice the RMS normal noise of its samples.
double element_noise(const SurfaceGraph& g, Index e) {
  if (g.samples.normal_variance.size() != g.samples.points.cols()) return 0;
  double v = 0;
  for (Index j = g.first_sample[std::size_t(e)]; j < g.first_sample[std::size_t(e) + 1]; ++j)
    if (std::isfinite(g.samples.normal_variance(j))) v = std::max(v, g.samples.normal_variance(j));
  return 2 * std::sqrt(v);
}

Classification classify_sums(const MomentSums& s, const SurfaceGraph& g, const ClassifyOptions& o) {
  return classify(moment_matrix(s, g.samples.position_noise), o);
}

/// Model identity for "did the class change": the pair, and for pairs with an axis or a normal,
/// that axis (a region that slides from one cylinder onto a coaxial one of another radius has
/// not changed its motions).
bool same_motions(const Symmetry& a, const Symmetry& b, double scale) {
  if (a.pair != b.pair) return false;
  const auto parallel = [](const Vec3& x, const Vec3& y) { return std::abs(x.normalized().dot(y.normalized())) > std::cos(0.05); };
  switch (a.pair) {
    case LowerPair::planar: return parallel(a.normal, b.normal);
    case LowerPair::prismatic: return parallel(a.direction, b.direction);
    case LowerPair::spherical: return (a.center - b.center).norm() < 0.05 * scale;
    case LowerPair::revolute:
    case LowerPair::cylindrical:
    case LowerPair::helical: {
      if (!parallel(a.axis_direction, b.axis_direction)) return false;
      const Vec3 d = a.axis_direction.normalized(), r = b.axis_point - a.axis_point;
      return (r - r.dot(d) * d).norm() < 0.05 * scale;
    }
    default: return true;
  }
}

struct Region {
  std::vector<Index> elements;
  MomentAccumulator acc;
  double area = 0;
  explicit Region(const Vec3& origin) : acc(origin) {}
};

class Segmenter {
 public:
  Segmenter(const SurfaceGraph& g, const PatchOptions& o) : g_(g), o_(o), label_(g.size(), -1), tried_(g.size(), false), tiny_(g.size(), false) {
    const Index n = Index(g.size());
    area_.resize(std::size_t(n));
    for (Index e = 0; e < n; ++e) area_[std::size_t(e)] = element_area(g, e), total_area_ += area_[std::size_t(e)];
    origin_ = g.samples.points.cols() ? Vec3(g.samples.points.col(0)) : Vec3::Zero();
    MomentAccumulator all(origin_);
    for (Index e = 0; e < n; ++e) add_element(all, g, e);
    const MomentMatrix m = moment_matrix(all.sums());
    scale_ = m.frame.scale;
  }

  Segmentation run() {
    grow_all();
    leftovers_as_free_patches();
    merge_compatible();
    fold_small();
    absorb_unlabelled();
    return finish();
  }

 private:
  struct Grown {
    std::vector<Index> elements;
    MomentSums sums;
    Classification fit;
    bool established = false;
  };

  /// Seeds, smoothest first: the largest angle between an element's mean normal and a
  /// neighbour's.
  std::vector<Index> seed_order() const {
    const Index n = Index(g_.size());
    std::vector<Vec3> mean(std::size_t(n), Vec3::Zero());
    for (Index e = 0; e < n; ++e)
      for (Index j = g_.first_sample[std::size_t(e)]; j < g_.first_sample[std::size_t(e) + 1]; ++j)
        if (g_.samples.usable(j)) mean[std::size_t(e)] += g_.samples.areas(j) * g_.samples.normals.col(j);
    std::vector<double> turn(std::size_t(n), 0.0);
    for (Index e = 0; e < n; ++e) {
      const Vec3 a = mean[std::size_t(e)].normalized();
      double worst = area_[std::size_t(e)] > 0 ? 0.0 : 10.0;  // elements without weight seed last
      for (Index f : neighbours(g_, e)) worst = std::max(worst, 1 - std::abs(a.dot(mean[std::size_t(f)].normalized())));
      turn[std::size_t(e)] = worst;
    }
    std::vector<Index> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), Index(0));
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return turn[std::size_t(a)] < turn[std::size_t(b)]; });
    return order;
  }

  /// Breadth-first from the seed through unclaimed elements, until they hold `samples` samples
  /// and are at least 8.
  std::vector<Index> seed_region(Index seed, std::size_t samples) const {
    std::vector<Index> out{seed};
    std::size_t held = std::size_t(g_.first_sample[std::size_t(seed) + 1] - g_.first_sample[std::size_t(seed)]);
    auto enough = [&] { return held >= samples && out.size() >= 8; };
    mark_[std::size_t(seed)] = stamp_;
    for (std::size_t i = 0; i < out.size() && !enough(); ++i)
      for (Index f : neighbours(g_, out[i])) {
        if (label_[std::size_t(f)] != -1 || mark_[std::size_t(f)] == stamp_) continue;
        mark_[std::size_t(f)] = stamp_;
        out.push_back(f);
        held += std::size_t(g_.first_sample[std::size_t(f) + 1] - g_.first_sample[std::size_t(f)]);
        if (enough()) break;
      }
    ++stamp_;
    return out;
  }

  /// Grows a region from `seed`; with `min_dof` 2, only a plane, sphere or cylinder may result
  /// (a region whose class drops below that is undone).
  Grown grow(Index seed, int id, int min_dof) {
    Grown best;
    Region r(origin_);
    for (Index e : seed_region(seed, std::size_t(std::max(1, o_.seed_samples)))) {
      r.elements.push_back(e), add_element(r.acc, g_, e), r.area += area_[std::size_t(e)];
    }
    Classification fit = classify_sums(r.acc.sums(), g_, o_.classify);
    // No seed to grow from here; its neighbourhood would answer alike, so it is not tried again
    // in this pass.
    if (!symmetric(fit) || fit.symmetry.dof() < min_dof) return undo(r.elements);
    for (Index e : r.elements) label_[std::size_t(e)] = id;
    best = {r.elements, r.acc.sums(), fit, false};
    int stable = 0;
    std::vector<Twist<double>> motions = fit.symmetry.twists;
    double limit = o_.growth * fit.tolerance;
    const double near = 1e-3 * scale_;

    using Item = std::pair<double, Index>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> frontier;
    std::vector<Index> rejected;
    auto offer = [&](Index f) {
      if (label_[std::size_t(f)] != -1 || mark_[std::size_t(f)] == stamp_) return;
      mark_[std::size_t(f)] = stamp_;
      frontier.push({deviation(g_, f, motions, near), f});
    };
    auto restart_frontier = [&] {
      ++stamp_;
      frontier = {};
      rejected.clear();
      for (Index e : r.elements)
        for (Index f : neighbours(g_, e)) offer(f);
    };
    restart_frontier();
    double classified_area = r.area;
    bool refit_pending = false;
    for (int rounds = 0; rounds < 10000; ++rounds) {
      bool grew = false;
      while (!frontier.empty()) {
        const auto [d, e] = frontier.top();
        frontier.pop();
        if (label_[std::size_t(e)] != -1) continue;
        if (d > limit + element_noise(g_, e)) {
          rejected.push_back(e);
          continue;
        }
        label_[std::size_t(e)] = id;
        r.elements.push_back(e), add_element(r.acc, g_, e), r.area += area_[std::size_t(e)];
        grew = true;
        for (Index f : neighbours(g_, e)) offer(f);
        if (r.area > 1.3 * classified_area) break;
      }
      if (!grew) break;
      // Reclassify the grown region; while its motions still fit and no other motion has come
      // under the tolerance, the refit can wait until growth ends.
      classified_area = r.area;
      const MomentSums sums = r.acc.sums();
      if (still_fits(sums, best.fit)) {
        best.elements = r.elements, best.sums = sums, refit_pending = true;
        continue;
      }
      refit_pending = false;
      Classification next = classify_sums(sums, g_, o_.classify);
      const bool same = symmetric(next) && same_motions(next.symmetry, best.fit.symmetry, scale_);
      if (!symmetric(next)) {
        // The region has run onto another surface: back to the checkpoint.
        for (std::size_t i = best.elements.size(); i < r.elements.size(); ++i) label_[std::size_t(r.elements[i])] = -1;
        break;
      }
      if (next.symmetry.dof() < min_dof) return undo(r.elements);
      stable = same ? stable + 1 : 0;
      best = {r.elements, sums, next, best.established || (stable >= 2 && next.symmetry.residual < 0.5 * next.tolerance)};
      motions = next.symmetry.twists;
      limit = o_.growth * next.tolerance;
      if (!same) restart_frontier();
      else {
        // The same motions, refitted: the rejected may fit now (unmarked, they can be offered).
        for (Index e : rejected) mark_[std::size_t(e)] = 0;
        for (Index e : rejected) offer(e);
        rejected.clear();
      }
    }
    ++stamp_;
    if (refit_pending) {
      Classification fit = classify_sums(best.sums, g_, o_.classify);
      if (symmetric(fit)) best.fit = fit;
    }
    // A region that stopped where its surface goes on smoothly (the elements it turned away barely
    // fail: their median deviation is under twice the limit) is a piece of a surface with fewer
    // motions, e.g. an extrusion that looks like a cylinder locally; in the first pass it is undone
    // for the second to grow whole. At a crease the elements turned away fail by far.
    if (min_dof > 1 && !rejected.empty()) {
      std::vector<double> d;
      for (Index e : rejected)
        if (label_[std::size_t(e)] == -1) d.push_back(deviation(g_, e, motions, near));
      if (!d.empty()) {
        std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
        if (d[d.size() / 2] < 2 * limit) return undo(best.elements);
      }
    }
    return best;
  }

  /// Whether the motions of `fit` still pass on the region of `sums`, and no further motion
  /// does: one 6 × 6 eigenproblem instead of the decision's refits.
  bool still_fits(const MomentSums& sums, const Classification& fit) const {
    const MomentMatrix m = position_corrected(moment_matrix(sums, g_.samples.position_noise), o_.classify);
    const int dof = fit.symmetry.dof();
    if (dof == 0 || std::size_t(dof) != fit.symmetry.twists.size()) return false;
    Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3> B(6, dof);
    for (int i = 0; i < dof; ++i) B.col(i) = m.frame.to_normalised(fit.symmetry.twists[std::size_t(i)]).coeffs;
    const double tol = effective_tolerance(m, o_.classify);
    if (corrected_rms_angle(subspace_energy(m, B).maxCoeff(), m, o_.classify) >= 0.7 * tol) return false;
    const Spectrum sp = spectrum(m);
    return dof >= 6 || corrected_rms_angle(sp.lambda(dof), m, o_.classify) >= tol;
  }

  /// Gives a region's elements back, marked as tried for this pass.
  Grown undo(const std::vector<Index>& elements) {
    for (Index e : elements) label_[std::size_t(e)] = -1, tried_[std::size_t(e)] = true;
    ++stamp_;
    return {};
  }

  /// Two passes: planes, spheres and cylinders first, then every class. A cone grown first would
  /// take in the cylinder it sits on (their union is still a surface of revolution, and the
  /// cylinder's faces slip along the cone's rotation); grown first, the cylinder stops at the cone.
  void grow_all() {
    mark_.assign(g_.size(), 0);
    // Components of the graph too small to hold a patch are not seeded (a faceted thread's step
    // faces, slivers between creases): they are left for the neighbours to absorb.
    {
      std::vector<int> component(g_.size(), -1);
      std::vector<double> component_area;
      for (Index s = 0; s < Index(g_.size()); ++s) {
        if (component[std::size_t(s)] >= 0) continue;
        const int c = int(component_area.size());
        component_area.push_back(0);
        std::vector<Index> stack{s};
        component[std::size_t(s)] = c;
        while (!stack.empty()) {
          const Index e = stack.back();
          stack.pop_back();
          component_area.back() += area_[std::size_t(e)];
          for (Index f : neighbours(g_, e))
            if (component[std::size_t(f)] < 0) component[std::size_t(f)] = c, stack.push_back(f);
        }
      }
      for (Index e = 0; e < Index(g_.size()); ++e)
        if (component_area[std::size_t(component[std::size_t(e)])] < o_.min_area_fraction * total_area_) tiny_[std::size_t(e)] = true;
    }
    const std::vector<Index> order = seed_order();
    for (int min_dof : {2, 1}) {
      std::fill(tried_.begin(), tried_.end(), false);
      for (Index seed : order) grow_from(seed, min_dof);
    }
  }

  void grow_from(Index seed, int min_dof) {
    {
      if (label_[std::size_t(seed)] != -1 || tried_[std::size_t(seed)] || tiny_[std::size_t(seed)]) return;
      const int id = int(grown_.size());
      Grown r = grow(seed, id, min_dof);
      if (r.elements.empty()) {
        // Elements near a failed seed would fail alike: they are not tried again in this pass.
        tried_[std::size_t(seed)] = true;
        return;
      }
      // A region that never settled and stayed small is a piece of a surface with no symmetry
      // that happened to look like one locally: dissolve it.
      double area = 0;
      for (Index e : r.elements) area += area_[std::size_t(e)];
      if (!r.established && area < 4 * o_.min_area_fraction * total_area_) {
        for (Index e : r.elements) label_[std::size_t(e)] = -1, tried_[std::size_t(e)] = true;
        return;
      }
      grown_.push_back(std::move(r));
    }
  }

  /// What no symmetric region claimed, as `none` patches by connectivity (weightless elements,
  /// stray points, are left for absorb_unlabelled).
  /// Connected leftovers smaller than that (the bands along creases that a cloud's normals blur,
  /// stray points) are left for absorb_unlabelled.
  void leftovers_as_free_patches() {
    constexpr int kLeftover = -2;
    for (Index s = 0; s < Index(g_.size()); ++s) {
      if (label_[std::size_t(s)] != -1 || area_[std::size_t(s)] <= 0) continue;
      Grown r;
      MomentAccumulator acc(origin_);
      std::vector<Index> stack{s};
      label_[std::size_t(s)] = kLeftover;
      double area = 0;
      while (!stack.empty()) {
        const Index e = stack.back();
        stack.pop_back();
        r.elements.push_back(e), add_element(acc, g_, e), area += area_[std::size_t(e)];
        for (Index f : neighbours(g_, e))
          if (label_[std::size_t(f)] == -1 && area_[std::size_t(f)] > 0) label_[std::size_t(f)] = kLeftover, stack.push_back(f);
      }
      if (area < 4 * o_.min_area_fraction * total_area_) continue;
      const int id = int(grown_.size());
      for (Index e : r.elements) label_[std::size_t(e)] = id;
      r.sums = acc.sums();
      r.fit = classify_sums(r.sums, g_, o_.classify);
      grown_.push_back(std::move(r));
    }
    for (int& l : label_)
      if (l == kLeftover) l = -1;
  }

  std::vector<std::vector<int>> patch_adjacency() const {
    std::vector<std::vector<int>> adj(grown_.size());
    for (Index e = 0; e < Index(g_.size()); ++e) {
      const int a = label_[std::size_t(e)];
      if (a < 0) continue;
      for (Index f : neighbours(g_, e)) {
        const int b = label_[std::size_t(f)];
        if (b >= 0 && b != a && std::find(adj[std::size_t(a)].begin(), adj[std::size_t(a)].end(), b) == adj[std::size_t(a)].end())
          adj[std::size_t(a)].push_back(b);
      }
    }
    return adj;
  }

  void relabel(int from, int to) {
    for (Index e : grown_[std::size_t(from)].elements) label_[std::size_t(e)] = to;
    auto& dst = grown_[std::size_t(to)].elements;
    dst.insert(dst.end(), grown_[std::size_t(from)].elements.begin(), grown_[std::size_t(from)].elements.end());
    grown_[std::size_t(from)].elements.clear();
  }

  /// Adjacent patches of one class whose union keeps it (a surface split by noise or by the order
  /// of growth) become one; so do adjacent free patches.
  void merge_compatible() {
    for (bool merged = true; merged;) {
      merged = false;
      const auto adj = patch_adjacency();
      for (std::size_t a = 0; a < grown_.size() && !merged; ++a) {
        if (grown_[a].elements.empty()) continue;
        for (int b : adj[a]) {
          Grown& A = grown_[a];
          Grown& B = grown_[std::size_t(b)];
          if (B.elements.empty() || A.fit.symmetry.pair != B.fit.symmetry.pair) continue;
          MomentSums u = A.sums;
          u += B.sums;
          Classification fit = classify_sums(u, g_, o_.classify);
          if (fit.symmetry.pair != A.fit.symmetry.pair) continue;
          if (symmetric(fit) && !same_motions(fit.symmetry, A.fit.symmetry, scale_)) continue;
          A.sums = u, A.fit = fit, A.established = A.established || B.established;
          relabel(b, int(a));
          merged = true;
          break;
        }
      }
    }
  }

  /// Patches under the minimum area join the adjacent patch whose union fits best (their elements
  /// are labelled, their samples left out of its fit).
  void fold_small() {
    const auto adj = patch_adjacency();
    std::vector<std::size_t> order(grown_.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    auto area_of = [&](std::size_t p) {
      double a = 0;
      for (Index e : grown_[p].elements) a += area_[std::size_t(e)];
      return a;
    };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return area_of(a) < area_of(b); });
    for (std::size_t p : order) {
      if (grown_[p].elements.empty() || area_of(p) >= o_.min_area_fraction * total_area_) continue;
      int best = -1;
      double best_rms = 1e300;
      for (int q : adj[p]) {
        if (grown_[std::size_t(q)].elements.empty() || area_of(std::size_t(q)) < area_of(p)) continue;
        MomentSums u = grown_[std::size_t(q)].sums;
        u += grown_[p].sums;
        const Classification fit = classify_sums(u, g_, o_.classify);
        const double rms = fit.corrected_rms_angle(std::max(0, grown_[std::size_t(q)].fit.symmetry.dof() - 1));
        if (rms < best_rms) best_rms = rms, best = q;
      }
      if (best >= 0) relabel(int(p), best);
    }
  }

  /// Elements no patch holds (weightless or stray) take the label of a labelled neighbour,
  /// breadth first.
  void absorb_unlabelled() {
    std::vector<Index> queue;
    for (Index e = 0; e < Index(g_.size()); ++e)
      if (label_[std::size_t(e)] >= 0) queue.push_back(e);
    // Through smooth neighbours first, then across creases for what is still left (the step
    // faces of a faceted thread, a sliver between two creases).
    for (auto next : {neighbours, touching}) {
      for (std::size_t i = 0; i < queue.size(); ++i)
        for (Index f : next(g_, queue[i]))
          if (label_[std::size_t(f)] == -1) label_[std::size_t(f)] = label_[std::size_t(queue[i])], queue.push_back(f);
      queue.clear();
      for (Index e = 0; e < Index(g_.size()); ++e)
        if (label_[std::size_t(e)] >= 0) queue.push_back(e);
    }
  }

  Segmentation finish();

  /// The final fit from the elements that agree with the patch's motions to within 1.5 × the
  /// tolerance (plus twice their own noise), twice over: a cloud's normals are biased where the
  /// neighbourhood straddles a crease, and those elements would bend a cylinder into a cone or a
  /// plane into a vast sphere. The others keep their label.
  /// For a cloud, only the patch's interior takes part: the elements at least three rings of
  /// neighbours from any other patch (a cloud's normals are fitted over neighbourhoods a few
  /// spacings wide, which straddle the patch's border), when they are at least a quarter of it.
  void refit_inliers(Grown& r, int id) const {
    const double near = 1e-3 * scale_;
    std::vector<Index> fitted = r.elements;
    if (g_.samples.size() == g_.size()) {
      const std::vector<Index> inner = interior(r.elements, id, 3);
      if (inner.size() * 4 >= r.elements.size()) fitted = inner;
    }
    for (int pass = 0; pass < 2 && symmetric(r.fit); ++pass) {
      MomentAccumulator acc(origin_);
      std::size_t kept = 0;
      for (Index e : fitted)
        if (deviation(g_, e, r.fit.symmetry.twists, near) <= 1.5 * r.fit.tolerance + element_noise(g_, e)) add_element(acc, g_, e), ++kept;
      if (kept < fitted.size() / 2) return;  // the fit is not worth trimming to
      const MomentSums sums = acc.sums();
      Classification fit = classify_sums(sums, g_, o_.classify);
      if (!symmetric(fit)) return;
      r.sums = sums, r.fit = fit;
    }
  }

  /// The elements of a patch at least `rings` steps (through touching elements) from an element
  /// of another label.
  std::vector<Index> interior(const std::vector<Index>& elements, int id, int rings) const {
    depth_.assign(g_.size(), -1);
    std::vector<Index> queue;
    for (Index e : elements)
      for (Index f : touching(g_, e))
        if (label_[std::size_t(f)] != id) {
          depth_[std::size_t(e)] = 0, queue.push_back(e);
          break;
        }
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const int d = depth_[std::size_t(queue[i])];
      if (d + 1 >= rings) continue;
      for (Index f : touching(g_, queue[i]))
        if (label_[std::size_t(f)] == id && depth_[std::size_t(f)] < 0) depth_[std::size_t(f)] = d + 1, queue.push_back(f);
    }
    std::vector<Index> out;
    for (Index e : elements)
      if (depth_[std::size_t(e)] < 0) out.push_back(e);
    return out;
  }
  mutable std::vector<int> depth_;

  const SurfaceGraph& g_;
  const PatchOptions& o_;
  std::vector<int> label_;
  std::vector<bool> tried_;
  std::vector<bool> tiny_;  ///< in a component of the graph below the minimum patch area
  std::vector<double> area_;
  double total_area_ = 0;
  Vec3 origin_ = Vec3::Zero();
  double scale_ = 1;
  std::vector<Grown> grown_;
  mutable std::vector<unsigned> mark_;
  mutable unsigned stamp_ = 1;
};

/// The profile of a surface of revolution about (u, d): a cone when its distance from the axis is
/// affine in the height, a torus when (height, distance) lie on a circle, within 1 % of the
/// patch's RMS radius (or its tessellation error, whichever is larger).
void classify_profile(Patch& p, const SurfaceSamples& s, const std::vector<Index>& samples, double allowance) {
  const Vec3 u = p.symmetry.axis_point, d = p.symmetry.axis_direction.normalized();
  const Index n = Index(samples.size());
  Eigen::VectorXd z(n), r(n), w(n);
  for (Index i = 0; i < n; ++i) {
    const Vec3 q = s.points.col(samples[std::size_t(i)]) - u;
    z(i) = q.dot(d), r(i) = (q - z(i) * d).norm(), w(i) = s.areas(samples[std::size_t(i)]);
  }
  const double W = w.sum();
  if (!(W > 0) || n < 6) return;
  const double zm = w.dot(z) / W, rm = w.dot(r) / W;
  const double L = std::sqrt((w.array() * ((z.array() - zm).square() + (r.array() - rm).square())).sum() / W);
  const double tol = std::max(0.01 * L, allowance);
  // Cone: r = a + b z, weighted least squares.
  const double szz = (w.array() * (z.array() - zm).square()).sum(), szr = (w.array() * (z.array() - zm) * (r.array() - rm)).sum();
  if (szz > 0) {
    const double b = szr / szz, a = rm - b * zm;
    const double rms = std::sqrt((w.array() * (r.array() - a - b * z.array()).square()).sum() / W);
    // Along the profile, the distance to the line is the r-residual times cos(atan b).
    if (rms / std::sqrt(1 + b * b) <= tol) {
      p.surface = SurfaceType::cone;
      p.half_angle = std::atan(std::abs(b));
      return;
    }
  }
  // Torus: the circle (z − z0)² + (r − r0)² = ρ² by the algebraic fit of Kåsa (1976), then the
  // RMS geometric residual.
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd rhs(n);
  for (Index i = 0; i < n; ++i) {
    const double sw = std::sqrt(w(i));
    const double zi = z(i) - zm, ri = r(i) - rm;
    A.row(i) << sw * zi, sw * ri, sw;
    rhs(i) = -sw * (zi * zi + ri * ri);
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(rhs);
  const double z0 = -c(0) / 2, r0 = -c(1) / 2, rho2 = z0 * z0 + r0 * r0 - c(2);
  if (rho2 > 0) {
    const double rho = std::sqrt(rho2);
    double e = 0;
    for (Index i = 0; i < n; ++i) e += w(i) * std::pow(std::hypot(z(i) - zm - z0, r(i) - rm - r0) - rho, 2);
    if (std::sqrt(e / W) <= tol) {
      p.surface = SurfaceType::torus;
      p.minor_radius = rho;
      p.major_radius = r0 + rm;
      return;
    }
  }
  p.surface = SurfaceType::revolution;
}

/// A sphere ten times wider than its patch is a plane bent by noise: within the tolerance the
/// two are alike there, and the plane is the simpler model (its motions are reported).
void flatten_vast_sphere(Patch& p, double patch_radius) {
  Symmetry& s = p.symmetry;
  if (!(s.radius > 10 * patch_radius)) return;
  const Vec3 n = (p.centroid - s.center).normalized();
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t1 = n.cross(a).normalized(), t2 = n.cross(t1);
  s.pair = LowerPair::planar;
  s.normal = n, s.point = p.centroid;
  s.center.setZero(), s.radius = 0;
  s.twists = {Twist<double>::rotation(n, p.centroid), Twist<double>::translation(t1), Twist<double>::translation(t2)};
  s.twist_rms_angle.assign(3, s.residual);
  s.reason = "a sphere of radius " + std::to_string(p.symmetry.radius) + " fitted as well: taken as a plane";
}

/// The pitch of a helical arrangement from positions alone: for a helical surface of pitch P about
/// (u, d), z − P φ / 2π depends on the distance r from the axis only, so within a band of r the
/// angle θ = 2π z / P − φ is constant, while for a surface of revolution it runs all the way
/// round (it needs a full turn of the surface, which is checked). The score is the area-weighted
/// mean resultant length of θ over 16 bands of r; P is searched over ±[L/500, 2 L] on a
/// log grid and refined by golden section. Returns 0 when no P reaches a resultant length of 0.9.
/// This finds the thread of a faceted model whose facets are conical and whose advance is in the
/// steps between them (normals alone then allow only the rotation).
double positional_pitch(const SurfaceSamples& s, const std::vector<Index>& samples, const Vec3& u, const Vec3& axis) {
  const Vec3 d = axis.normalized();
  const Vec3 a = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = d.cross(a).normalized(), e2 = d.cross(e1);
  // At most 1500 samples, evenly strided.
  const std::size_t stride = std::max<std::size_t>(1, samples.size() / 1500);
  std::vector<double> z, phi, w;
  std::vector<int> band;
  double rmin = 1e300, rmax = 0;
  std::vector<double> r;
  for (std::size_t i = 0; i < samples.size(); i += stride) {
    const Vec3 q = s.points.col(samples[i]) - u;
    const double x = q.dot(e1), y = q.dot(e2);
    z.push_back(q.dot(d)), phi.push_back(std::atan2(y, x)), w.push_back(s.areas(samples[i])), r.push_back(std::hypot(x, y));
    rmin = std::min(rmin, r.back()), rmax = std::max(rmax, r.back());
  }
  if (z.size() < 50) return 0;
  // A full turn: every twelfth of the circle holds samples.
  std::array<bool, 12> sector{};
  for (double f : phi) sector[std::size_t(std::min(11.0, std::floor((f + M_PI) / (2 * M_PI) * 12)))] = true;
  if (!std::all_of(sector.begin(), sector.end(), [](bool b) { return b; })) return 0;
  constexpr int kBands = 16;
  for (double x : r) band.push_back(std::min(kBands - 1, int((x - rmin) / std::max(rmax - rmin, 1e-300) * kBands)));
  const double zmin = *std::min_element(z.begin(), z.end()), zmax = *std::max_element(z.begin(), z.end());
  const double L = std::max(zmax - zmin, rmax);
  if (!(L > 0)) return 0;
  // e^{iθ} = e^{2πi (z − z_min) / P} · w e^{−iφ}; the second factor once per sample.
  std::vector<std::complex<double>> turn(z.size());
  std::array<double, kBands> weight{};
  for (std::size_t i = 0; i < z.size(); ++i) turn[i] = w[i] * std::polar(1.0, -phi[i]), weight[std::size_t(band[i])] += w[i];
  auto score = [&](double P) {
    std::array<std::complex<double>, kBands> sum{};
    for (std::size_t i = 0; i < z.size(); ++i) sum[std::size_t(band[i])] += std::polar(1.0, 2 * M_PI * (z[i] - zmin) / P) * turn[i];
    double R = 0, W = 0;
    for (int b = 0; b < kBands; ++b) R += std::abs(sum[std::size_t(b)]), W += weight[std::size_t(b)];
    return W > 0 ? R / W : 0.0;
  };
  double best = 0, bestP = 0;
  constexpr int kGrid = 700;  // steps of 1 %: the peak is ~P / (2π z-extent) wide
  for (int sign : {1, -1})
    for (int k = 0; k < kGrid; ++k) {
      const double P = sign * L / 500 * std::pow(1000.0, double(k) / (kGrid - 1));
      const double sc = score(P);
      if (sc > best) best = sc, bestP = P;
    }
  if (best < 0.5) return 0;
  // Golden section on the grid cell around the best.
  const double ratio = std::pow(1000.0, 1.0 / (kGrid - 1));
  double lo = bestP / ratio, hi = bestP * ratio;
  if (lo > hi) std::swap(lo, hi);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = score(x1), f2 = score(x2);
  for (int it = 0; it < 60; ++it) {
    if (f1 > f2) hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = score(x1);
    else lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = score(x2);
  }
  const double P = (lo + hi) / 2;
  return score(P) >= 0.9 ? P : 0.0;
}

/// A surface of revolution by its normals whose positions are helical (positional_pitch): a
/// faceted thread flank. Reported as helical with that pitch, and why.
void helical_from_positions(Patch& p, const SurfaceSamples& s, const std::vector<Index>& samples) {
  const double P = positional_pitch(s, samples, p.symmetry.axis_point, p.symmetry.axis_direction);
  if (P == 0) return;
  Symmetry& sym = p.symmetry;
  sym.pair = LowerPair::helical;
  sym.pitch = P;  // z along d and φ right-handed about d: P > 0 is a right-handed thread either way d points
  sym.twists = {Twist<double>::screw(sym.axis_direction, sym.axis_point, sym.pitch)};
  sym.twist_rms_angle = {sym.residual};
  sym.reason = "pitch from the positions: the faces allow the rotation alone (a faceted thread whose advance is in the steps between facets)";
}

SurfaceType surface_of(LowerPair pair) {
  switch (pair) {
    case LowerPair::planar: return SurfaceType::plane;
    case LowerPair::spherical: return SurfaceType::sphere;
    case LowerPair::cylindrical: return SurfaceType::cylinder;
    case LowerPair::prismatic: return SurfaceType::extrusion;
    case LowerPair::helical: return SurfaceType::helical;
    case LowerPair::revolute: return SurfaceType::revolution;
    default: return SurfaceType::free;
  }
}

// ---- Features ------------------------------------------------------------------------------

struct FeatureContext {
  const std::vector<Patch>& patches;
  const SurfaceGraph& g;
  const PatchOptions& o;
  double size;  // RMS radius of the whole part
};

bool has_axis(LowerPair p) { return p == LowerPair::revolute || p == LowerPair::cylindrical || p == LowerPair::helical; }

double line_distance(const Vec3& u1, const Vec3& d1, const Vec3& u2) {
  const Vec3 r = u2 - u1;
  return (r - r.dot(d1) * d1).norm();
}

Feature make_feature(const FeatureContext& c, const std::string& relation, const std::vector<int>& members) {
  Feature f;
  f.relation = relation;
  f.patches = members;
  MomentSums u = c.patches[std::size_t(members[0])].sums;
  for (std::size_t i = 1; i < members.size(); ++i) u += c.patches[std::size_t(members[i])].sums;
  f.symmetry = classify_sums(u, c.g, c.o.classify).symmetry;
  return f;
}

/// Greedy grouping: each patch that satisfies `eligible` joins the first group whose first
/// member it is `related` to.
template <class Eligible, class Related>
std::vector<std::vector<int>> group(const std::vector<Patch>& patches, Eligible eligible, Related related) {
  std::vector<std::vector<int>> groups;
  for (const Patch& p : patches) {
    if (!eligible(p)) continue;
    auto it = std::find_if(groups.begin(), groups.end(), [&](const std::vector<int>& g) { return related(patches[std::size_t(g[0])], p); });
    if (it == groups.end()) groups.push_back({p.id});
    else it->push_back(p.id);
  }
  return groups;
}

/// The direction a congruent patch is oriented by: the axis, the extrusion direction or the normal.
Vec3 orientation(const Patch& p) {
  const Symmetry& s = p.symmetry;
  if (has_axis(s.pair)) return s.axis_direction;
  if (s.pair == LowerPair::prismatic) return s.direction;
  if (s.pair == LowerPair::planar) return s.normal;
  return Vec3::Zero();
}

/// A circular pattern: congruent patches (one class and surface, areas within 3 %) that a rotation
/// by 2π/N about one axis maps onto each other. The axis runs along the direction orthogonal to
/// the members' normals (planes) or along their common direction (axes, extrusions), through the
/// mean of their centroids.
void find_patterns(const FeatureContext& c, std::vector<Feature>& out) {
  const double cos_tol = std::cos(c.o.feature_angle_deg * M_PI / 180);
  auto congruent = [&](const Patch& a, const Patch& b) {
    return a.symmetry.pair == b.symmetry.pair && a.surface == b.surface && std::abs(a.area - b.area) <= 0.03 * std::max(a.area, b.area) &&
           std::abs(a.symmetry.radius - b.symmetry.radius) <= 0.02 * std::max(a.symmetry.radius, b.symmetry.radius) + 1e-12;
  };
  const auto groups = group(c.patches, [](const Patch& p) { return p.symmetry.dof() > 0 && p.area_fraction > 0; }, congruent);
  for (const auto& members : groups) {
    const int N = int(members.size());
    if (N < 3) continue;
    Eigen::MatrixXd dirs(3, N);
    Vec3 mean = Vec3::Zero();
    for (int i = 0; i < N; ++i) {
      const Patch& p = c.patches[std::size_t(members[std::size_t(i)])];
      dirs.col(i) = orientation(p).normalized();
      mean += p.centroid / N;
    }
    Vec3 axis;
    if (c.patches[std::size_t(members[0])].symmetry.pair == LowerPair::planar) {
      // The axis is orthogonal to every normal: the least singular vector of the normals.
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(dirs.transpose(), Eigen::ComputeFullV);
      axis = svd.matrixV().col(2);
    } else {
      // Parallel members: their common direction (signs aligned to the first).
      axis = Vec3::Zero();
      for (int i = 0; i < N; ++i) axis += dirs.col(i).dot(dirs.col(0)) >= 0 ? Vec3(dirs.col(i)) : Vec3(-dirs.col(i));
      axis.normalize();
    }
    if (!axis.allFinite() || axis.norm() < 0.5) continue;
    const Eigen::AngleAxisd step(2 * M_PI / N, axis);
    bool ok = true;
    for (int i = 0; i < N && ok; ++i) {
      const Patch& p = c.patches[std::size_t(members[std::size_t(i)])];
      const Vec3 moved = mean + step * (p.centroid - mean);
      const Vec3 dir = step * Vec3(dirs.col(i));
      ok = std::any_of(members.begin(), members.end(), [&](int m) {
        const Patch& q = c.patches[std::size_t(m)];
        return (q.centroid - moved).norm() <= c.o.feature_offset * c.size * 3 &&
               std::abs(orientation(q).normalized().dot(dir)) >= cos_tol;
      });
      // The members must not lie on the axis (coaxial patches repeat trivially).
      ok = ok && line_distance(mean, axis, p.centroid) > c.o.feature_offset * c.size;
    }
    if (!ok) continue;
    Feature f = make_feature(c, "pattern", members);
    f.rotational_order = N;
    f.order_axis_direction = axis;
    f.order_axis_point = mean;
    out.push_back(f);
  }
}

std::vector<Feature> find_features(const FeatureContext& c) {
  std::vector<Feature> out;
  const double cos_tol = std::cos(c.o.feature_angle_deg * M_PI / 180);
  const double offset = c.o.feature_offset * c.size * 2;  // RMS radius ≈ half the diagonal
  const auto& P = c.patches;
  auto parallel = [&](const Vec3& a, const Vec3& b) { return std::abs(a.normalized().dot(b.normalized())) >= cos_tol; };
  // Coaxial and threads.
  for (const auto& m : group(P, [](const Patch& p) { return has_axis(p.symmetry.pair); },
                             [&](const Patch& a, const Patch& b) {
                               return parallel(a.symmetry.axis_direction, b.symmetry.axis_direction) &&
                                      line_distance(a.symmetry.axis_point, a.symmetry.axis_direction.normalized(), b.symmetry.axis_point) <= offset;
                             })) {
    if (m.size() >= 2) out.push_back(make_feature(c, "coaxial", m));
    // A thread: the helical members of one pitch (within 2 %), with the coaxial cylinders they
    // touch (crest and root).
    std::vector<int> helical;
    for (int i : m)
      if (P[std::size_t(i)].symmetry.pair == LowerPair::helical) helical.push_back(i);
    std::vector<bool> taken(helical.size(), false);
    for (std::size_t a = 0; a < helical.size(); ++a) {
      if (taken[a]) continue;
      const double pitch = P[std::size_t(helical[a])].symmetry.pitch;
      std::vector<int> flanks;
      for (std::size_t b = a; b < helical.size(); ++b)
        if (!taken[b] && std::abs(P[std::size_t(helical[b])].symmetry.pitch - pitch) <= 0.02 * std::abs(pitch)) taken[b] = true, flanks.push_back(helical[b]);
      std::vector<int> members = flanks;
      for (int i : m) {
        const Patch& q = P[std::size_t(i)];
        if (q.symmetry.pair != LowerPair::cylindrical) continue;
        const bool touches = std::any_of(flanks.begin(), flanks.end(), [&](int f) {
          const auto& nb = P[std::size_t(f)].neighbors;
          return std::find(nb.begin(), nb.end(), i) != nb.end();
        });
        if (touches) members.push_back(i);
      }
      Feature f = make_feature(c, "thread", members);
      if (f.symmetry.pair != LowerPair::helical) {
        // Faceted flanks whose pitch came from their positions: the thread has their common pitch.
        std::vector<double> pitches;
        for (int i : flanks) pitches.push_back(P[std::size_t(i)].symmetry.pitch);
        std::nth_element(pitches.begin(), pitches.begin() + std::ptrdiff_t(pitches.size() / 2), pitches.end());
        const Symmetry& first = P[std::size_t(flanks[0])].symmetry;
        f.symmetry = first;
        f.symmetry.pitch = pitches[pitches.size() / 2];
        f.symmetry.twists = {Twist<double>::screw(first.axis_direction, first.axis_point, f.symmetry.pitch)};
      }
      out.push_back(f);
    }
  }
  for (const auto& m : group(P, [](const Patch& p) { return p.symmetry.pair == LowerPair::planar; },
                             [&](const Patch& a, const Patch& b) {
                               return parallel(a.symmetry.normal, b.symmetry.normal) &&
                                      std::abs(a.symmetry.normal.normalized().dot(b.symmetry.point - a.symmetry.point)) <= offset;
                             }))
    if (m.size() >= 2) out.push_back(make_feature(c, "coplanar", m));
  for (const auto& m : group(P, [](const Patch& p) { return p.symmetry.pair == LowerPair::spherical; },
                             [&](const Patch& a, const Patch& b) {
                               return (a.symmetry.center - b.symmetry.center).norm() <= offset &&
                                      std::abs(a.symmetry.radius - b.symmetry.radius) <= 0.02 * a.symmetry.radius;
                             }))
    if (m.size() >= 2) out.push_back(make_feature(c, "cospherical", m));
  // Prisms: planes (normal ⊥ d) and extrusions (direction ∥ d) around a common direction d taken
  // from two touching planes, at least three members connected through each other. The largest
  // candidates are taken first and a patch joins one prism at most (a hex head's six sides form
  // one; the top, two opposite sides and the underside would form another around each pair).
  std::vector<std::vector<int>> candidates;
  for (const Patch& a : P) {
    if (a.symmetry.pair != LowerPair::planar) continue;
    for (int bid : a.neighbors) {
      const Patch& b = P[std::size_t(bid)];
      if (bid < a.id || b.symmetry.pair != LowerPair::planar || parallel(a.symmetry.normal, b.symmetry.normal)) continue;
      const Vec3 d = a.symmetry.normal.cross(b.symmetry.normal).normalized();
      auto along = [&](const Patch& p) {
        if (p.symmetry.pair == LowerPair::planar) return std::abs(p.symmetry.normal.normalized().dot(d)) <= std::sqrt(1 - cos_tol * cos_tol);
        if (p.symmetry.pair == LowerPair::prismatic) return parallel(p.symmetry.direction, d);
        if (p.symmetry.pair == LowerPair::cylindrical) return parallel(p.symmetry.axis_direction, d);
        return false;
      };
      std::vector<int> members{a.id};
      std::vector<bool> in(P.size(), false);
      in[std::size_t(a.id)] = true;
      for (std::size_t i = 0; i < members.size(); ++i)
        for (int q : P[std::size_t(members[i])].neighbors)
          if (!in[std::size_t(q)] && along(P[std::size_t(q)])) in[std::size_t(q)] = true, members.push_back(q);
      std::sort(members.begin(), members.end());
      if (members.size() >= 3 && std::find(candidates.begin(), candidates.end(), members) == candidates.end()) candidates.push_back(members);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
  std::vector<bool> used(P.size(), false);
  for (const auto& members : candidates) {
    if (std::any_of(members.begin(), members.end(), [&](int q) { return used[std::size_t(q)]; })) continue;
    Feature f = make_feature(c, "prism", members);
    if (f.symmetry.pair != LowerPair::prismatic) continue;
    for (int q : members) used[std::size_t(q)] = true;
    out.push_back(f);
  }
  find_patterns(c, out);
  return out;
}

Segmentation Segmenter::finish() {
  Segmentation out;
  // Patch ids by decreasing area.
  std::vector<double> area(grown_.size(), 0.0);
  std::vector<std::size_t> count(grown_.size(), 0);
  for (Index e = 0; e < Index(g_.size()); ++e)
    if (label_[std::size_t(e)] >= 0) area[std::size_t(label_[std::size_t(e)])] += area_[std::size_t(e)], ++count[std::size_t(label_[std::size_t(e)])];
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < grown_.size(); ++i)
    if (!grown_[i].elements.empty() && count[i] > 0) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return area[a] > area[b]; });
  std::vector<int> id_of(grown_.size(), -1);
  for (std::size_t k = 0; k < order.size(); ++k) id_of[order[k]] = int(k);
  out.labels.resize(g_.size());
  for (std::size_t e = 0; e < g_.size(); ++e) out.labels[e] = label_[e] >= 0 ? id_of[std::size_t(label_[e])] : -1;

  std::vector<std::vector<Index>> samples_of(order.size());
  for (Index e = 0; e < Index(g_.size()); ++e) {
    const int p = out.labels[std::size_t(e)];
    if (p < 0) continue;
    for (Index j = g_.first_sample[std::size_t(e)]; j < g_.first_sample[std::size_t(e) + 1]; ++j)
      if (g_.samples.usable(j)) samples_of[std::size_t(p)].push_back(j);
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    Grown& r = grown_[order[k]];
    refit_inliers(r, int(order[k]));
    Patch p;
    p.id = int(k);
    p.symmetry = r.fit.symmetry;
    if (p.symmetry.pair == LowerPair::insufficient) p.symmetry.pair = LowerPair::none;
    p.area = area[order[k]];
    p.area_fraction = total_area_ > 0 ? p.area / total_area_ : 0;
    p.count = count[order[k]];
    p.rms_angle = p.symmetry.dof() > 0 ? p.symmetry.residual : r.fit.corrected_rms_angle(0);
    p.sums = r.sums;
    if (r.sums.area > 0) p.centroid = r.sums.origin + r.sums.first / r.sums.area;
    if (p.symmetry.pair == LowerPair::spherical) flatten_vast_sphere(p, moment_matrix(r.sums).frame.scale);
    if (p.symmetry.pair == LowerPair::revolute) helical_from_positions(p, g_.samples, samples_of[k]);
    p.surface = surface_of(p.symmetry.pair);
    if (p.symmetry.pair == LowerPair::revolute)
      classify_profile(p, g_.samples, samples_of[k], 2 * g_.samples.position_noise);
    out.patches.push_back(std::move(p));
  }
  for (Index e = 0; e < Index(g_.size()); ++e) {
    const int a = out.labels[std::size_t(e)];
    if (a < 0) continue;
    for (Index f : touching(g_, e)) {
      const int b = out.labels[std::size_t(f)];
      auto& nb = out.patches[std::size_t(a)].neighbors;
      if (b >= 0 && b != a && std::find(nb.begin(), nb.end(), b) == nb.end()) nb.push_back(b);
    }
  }
  for (Patch& p : out.patches) std::sort(p.neighbors.begin(), p.neighbors.end());
  out.features = find_features({out.patches, g_, o_, scale_});
  return out;
}

}  // namespace

Segmentation segment(const SurfaceGraph& graph, const PatchOptions& options) {
  if (graph.size() == 0) return {};
  PatchOptions o = options;
  o.classify.cylinder_over_narrow_sphere = true;
  return Segmenter(graph, o).run();
}

std::vector<Twist<double>> common_motions(const std::vector<const Symmetry*>& symmetries, const Frame& frame, double tolerance) {
  // x lies in span(B) ⇔ (I − P_B) x = 0, P_B the orthogonal projector in normalised coordinates;
  // the intersection is the null space of the stacked (I − P_B).
  if (symmetries.empty()) return {};
  Eigen::MatrixXd stacked(6 * Index(symmetries.size()), 6);
  for (std::size_t i = 0; i < symmetries.size(); ++i) {
    const auto& twists = symmetries[i]->twists;
    Matrix6<double> residual = Matrix6<double>::Identity();
    if (!twists.empty()) {
      Eigen::MatrixXd B(6, Index(twists.size()));
      for (std::size_t k = 0; k < twists.size(); ++k) B.col(Index(k)) = frame.to_normalised(twists[k]).coeffs;
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(B);
      const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(6, B.cols());
      residual -= Q * Q.transpose();
    }
    stacked.middleRows(6 * Index(i), 6) = residual;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked, Eigen::ComputeFullV);
  std::vector<Twist<double>> out;
  const auto& sv = svd.singularValues();
  for (Index k = 0; k < 6; ++k)
    if (sv(k) < tolerance) out.push_back(frame.to_input(Twist<double>(Vector6<double>(svd.matrixV().col(k)))));
  return out;
}

}  // namespace reuleaux
