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
#include <reuleaux/segmentation/features.hpp>
#include <reuleaux/segmentation/segment.hpp>
#include <reuleaux/segmentation/surface_fit.hpp>

#include "graph.hpp"
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <complex>
#include <map>
#include <stdexcept>
#include <cmath>
#include <numeric>
#include <optional>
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

using namespace detail;

struct Region {
  std::vector<Index> elements;
  MomentAccumulator acc;
  double area = 0;
  explicit Region(const Vec3& origin) : acc(origin) {}
};

/// RMS distance (length units) of a piece of surface from the plane through its centroid with
/// unit normal n, from its sums (moment_matrix's second moment about the centroid, scaled back).
double spread_along(const MomentSums& s, const Vec3& n) {
  const MomentMatrix m = moment_matrix(s);
  return m.frame.scale * std::sqrt(std::max(0.0, n.dot(m.second * n)));
}

/// The RMS distance (length units) of the samples of `s` from their least-squares plane.
double off_plane(const MomentSums& s) { return plane_of(s).rms; }

class Segmenter {
 public:
  Segmenter(const SurfaceGraph& g, const PatchOptions& o) : g_(g), o_(o), label_(g.size(), -1), tried_(g.size(), false), tiny_(g.size(), false) {
    const Index n = Index(g.size());
    area_.resize(std::size_t(n));
    for (Index e = 0; e < n; ++e) area_[std::size_t(e)] = element_area(g, e), total_area_ += area_[std::size_t(e)];
    if (!cloud()) {
      // A face's area-weighted sample centroid, for the order of its seed regions (a cloud's are
      // breadth first and need none).
      centre_.assign(std::size_t(n), Vec3::Zero());
      for (Index e = 0; e < n; ++e) {
        double w = 0;
        for (Index j = g.first_sample[std::size_t(e)]; j < g.first_sample[std::size_t(e) + 1]; ++j)
          if (g.samples.usable(j)) centre_[std::size_t(e)] += g.samples.areas(j) * g.samples.points.col(j), w += g.samples.areas(j);
        if (w > 0) centre_[std::size_t(e)] /= w;
      }
    }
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
    settle_boundaries();
    merge_approximate();
    split_by_positions();
    merge_coplanar();
    return finish();
  }

  /// Regions given (a B-rep's faces): each classified whole, then merged where their union keeps
  /// the class. Nothing is grown, folded or split: every patch is a union of regions.
  Segmentation run_regions(const std::vector<int>& region) {
    std::map<int, std::size_t> index;
    for (Index e = 0; e < Index(g_.size()); ++e) {
      const int r = region[std::size_t(e)];
      if (r < 0) continue;
      const auto [it, fresh] = index.emplace(r, grown_.size());
      if (fresh) grown_.emplace_back();
      grown_[it->second].elements.push_back(e);
      label_[std::size_t(e)] = int(it->second);
    }
    for (Grown& r : grown_) refit_whole(r), r.established = true;
    merge_compatible();
    return finish();
  }

 private:
  struct Grown {
    std::vector<Index> elements;
    MomentSums sums;
    Classification fit;
    bool established = false;
    bool flat = false;                ///< its sums' samples lie on a plane within the noise (split_by_positions)
    std::optional<Symmetry> surface;  ///< the surface its positions fit (split_by_positions), reported in place of its fit's
  };

  /// A region's sums and fit from all its elements.
  void refit_whole(Grown& r) const {
    MomentAccumulator acc(origin_);
    for (Index e : r.elements) add_element(acc, g_, e);
    r.sums = acc.sums(), r.fit = classify_sums(r.sums, g_, o_.classify);
  }

  /// A cloud's element is its sample; a mesh's a triangle with several.
  bool cloud() const { return g_.samples.size() == g_.size(); }

  /// The face of its own (SurfaceGraph::own_flat) element e lies in, −1 for none.
  int own_flat(Index e) const { return g_.own_flat.size() == g_.size() ? g_.own_flat[std::size_t(e)] : -1; }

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

  /// The unclaimed elements connected to the seed, nearest first, until they hold `samples`
  /// samples and are at least 8, never across the edge of a mesh's face of its own (a CAD plane
  /// beside a 35° chamfer: a seed region holding both would be an extrusion, and grow as one).
  /// A mesh's elements are taken by the distance of their centres from the seed's (best first
  /// through the graph), not by hops: a CAD fillet's long strips each touch the dense corner blends
  /// at both ends, and a breadth-first region from one strip took in both corners before the
  /// strips beside it (a cylinder with two sphere caps fits no cylinder). A cloud's elements are
  /// its points and its graph joins nearest neighbours: breadth first.
  std::vector<Index> seed_region(Index seed, std::size_t samples) const {
    std::vector<Index> out;
    std::size_t held = 0;
    auto enough = [&] { return held >= samples && out.size() >= 8; };
    const Vec3 at = cloud() ? Vec3::Zero() : centre_[std::size_t(seed)];
    using Item = std::pair<double, Index>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> next;
    double order = 0;
    next.push({0.0, seed});
    mark_[std::size_t(seed)] = stamp_;
    while (!next.empty() && !enough()) {
      const Index e = next.top().second;
      next.pop();
      out.push_back(e);
      held += std::size_t(g_.first_sample[std::size_t(e) + 1] - g_.first_sample[std::size_t(e)]);
      for (Index f : neighbours(g_, e)) {
        if (label_[std::size_t(f)] != -1 || mark_[std::size_t(f)] == stamp_ || own_flat(f) != own_flat(seed)) continue;
        mark_[std::size_t(f)] = stamp_;
        next.push({cloud() ? ++order : (centre_[std::size_t(f)] - at).squaredNorm(), f});
      }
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
    // Only the models this pass keeps are fitted (most first-pass seeds have fewer motions).
    ClassifyOptions seed_options = o_.classify;
    seed_options.min_dof = min_dof;
    Classification fit = classify_sums(r.acc.sums(), g_, seed_options);
    // No seed to grow from here; its neighbourhood would answer alike, so it is not tried again
    // in this pass.
    if (!symmetric(fit) || fit.symmetry.dof() < min_dof) return undo(r.elements);
    for (Index e : r.elements) label_[std::size_t(e)] = id;
    best = {r.elements, r.acc.sums(), fit, false, false, std::nullopt};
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
      if (next.symmetry.dof() < min_dof) {
        // A depth camera's cylinder that became a surface of revolution has run over its rim onto a
        // cap (a can's lid: the union keeps the spin, not the slide). The camera's structured error
        // blurs the rim's normals, so the element test let the first of them in: back to the checkpoint,
        // the cylinder as grown so far, when it had settled (its motions kept over two refits, well
        // within the tolerance). Anything else (a piece of a cone or an extrusion that looked like a
        // cylinder locally) is undone for the second pass to grow whole.
        if (cloud() && g_.samples.structured_noise > 1 && best.established && best.fit.symmetry.pair == LowerPair::cylindrical &&
            next.symmetry.pair == LowerPair::revolute) {
          for (std::size_t i = best.elements.size(); i < r.elements.size(); ++i) label_[std::size_t(r.elements[i])] = -1;
          break;
        }
        return undo(r.elements);
      }
      stable = same ? stable + 1 : 0;
      best = {r.elements, sums, next, best.established || (stable >= 2 && next.symmetry.residual < 0.5 * next.tolerance), false, std::nullopt};
      motions = next.symmetry.twists;
      limit = o_.growth * next.tolerance;
      if (!same)
        restart_frontier();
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
    // for the second to grow whole. At a crease the elements turned away fail by far. A mesh's face
    // of its own that its motions fit within half the tolerance is kept: it is a plane beside a
    // tangent fillet, which its first facets leave smoothly.
    const bool own_face = own_flat(seed) >= 0 && best.fit.symmetry.residual < 0.5 * best.fit.tolerance;
    if (min_dof > 1 && !rejected.empty() && !own_face) {
      std::vector<double> d;
      for (Index e : rejected)
        if (label_[std::size_t(e)] == -1) d.push_back(deviation(g_, e, motions, near));
      if (!d.empty()) {
        std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
        if (d[d.size() / 2] < 2 * limit) {
          // The surface goes on past the rejected elements as it does here: seeds there would be
          // undone alike in this pass.
          for (Index e : rejected)
            if (label_[std::size_t(e)] == -1) tried_[std::size_t(e)] = true;
          return undo(best.elements);
        }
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

  /// `sym` (a surface fitted to positions) with its motions' noise-corrected sqrt(λ) on the
  /// region of `sums`, as the decision reports them (twist_rms_angle).
  Symmetry with_motions(Symmetry sym, const MomentSums& sums) const {
    const MomentMatrix m = moment_matrix(sums, g_.samples.position_noise);
    sym.twist_rms_angle.clear();
    sym.residual = 0;
    for (const Twist<double>& t : sym.twists) {
      const double angle = twist_rms_angle(t, m, o_.classify);
      sym.twist_rms_angle.push_back(angle), sym.residual = std::max(sym.residual, angle);
    }
    return sym;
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
      // A region that never settled, stayed small and fits its motions only loosely is a piece of
      // a surface with no symmetry that happened to look like one locally: dissolve it. A mesh
      // region that fits them within half the tolerance is a surface of its own however few its
      // faces (a CAD face of two triangles never grows through a reclassification), and stays
      // down to the documented minimum area.
      double area = 0;
      for (Index e : r.elements) area += area_[std::size_t(e)];
      // A mesh region whose facets lie on its plane, sphere or cylinder to the tessellation's own
      // accuracy is as tight: a short CAD fillet between two corner blends, whose interpolated
      // normals tilt along its strips (its normals' fit is loose, its positions' is not).
      auto on_its_surface = [&] {
        std::vector<Index> samples;
        for (Index e : r.elements) append_usable_samples(g_, e, samples);
        return position_misfit(r.fit.symmetry, g_.samples, samples) <= 2 * g_.samples.position_noise + 1e-6 * scale_;
      };
      const bool small = !r.established && area >= o_.min_area_fraction * total_area_ && area < 4 * o_.min_area_fraction * total_area_;
      const bool tight =
          !cloud() && (r.fit.symmetry.residual < 0.5 * r.fit.tolerance || (small && on_its_surface()));  // a cloud's loose fits stay suspect
      // A depth camera's region that never settled but whose points lie on a cylinder about its own
      // axis within the split's allowance is that cylinder, down to the minimum area: the camera's normals scatter by 0.05 rad, and a can 8 cm across grows as an
      // extrusion that does not settle over its few refits (mOSD learn40's small can, 0.7 % of a
      // scene whose table is 90 %).
      if (!r.established && depth_camera() && area >= o_.min_area_fraction * total_area_) settle_by_positions(r);
      // Its points on its own plane within that allowance, it is the plane, down to least_area.
      if (!r.established && depth_camera() && off_plane(r.sums) <= position_allowance() && area >= least_area(true))
        r.established = true, r.flat = true;
      if (!r.established && area < (tight ? 1 : 4) * o_.min_area_fraction * total_area_) {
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

  /// Merges adjacent patches while any pair may: for each patch x and each neighbour y, `from`
  /// joins `into`, the pair (into, from) being (x, y), or (y, x) with `into_neighbour`, when
  /// `eligible(into, from)` and then `accept(into, from, fit)`, fit the union's classification.
  template <class Eligible, class Accept>
  void merge_adjacent(bool into_neighbour, Eligible eligible, Accept accept) {
    for (bool merged = true; merged;) {
      merged = false;
      const auto adj = patch_adjacency();
      for (std::size_t x = 0; x < grown_.size() && !merged; ++x) {
        if (grown_[x].elements.empty()) continue;
        for (int y : adj[x]) {
          const int into = into_neighbour ? y : int(x), from = into_neighbour ? int(x) : y;
          Grown& A = grown_[std::size_t(into)];
          const Grown& B = grown_[std::size_t(from)];
          if (A.elements.empty() || B.elements.empty() || !eligible(A, B)) continue;
          MomentSums u = A.sums;
          u += B.sums;
          Classification fit = classify_sums(u, g_, o_.classify);
          if (!accept(A, B, fit)) continue;
          A.sums = u, A.fit = std::move(fit), A.established = A.established || B.established;
          relabel(from, into);
          merged = true;
          break;
        }
      }
    }
  }

  /// Adjacent patches of one class whose union keeps it (a surface split by noise or by the order
  /// of growth) become one; so do adjacent free patches. Planes must also be one plane: parallel
  /// planes share their motions, but a can's top and the table it stands on are two surfaces
  /// (they touch once the can's narrow side has been folded into one of them).
  void merge_compatible() {
    merge_adjacent(
        false, [](const Grown& A, const Grown& B) { return A.fit.symmetry.pair == B.fit.symmetry.pair; },
        [&](const Grown& A, const Grown& B, const Classification& fit) {
          if (fit.symmetry.pair != A.fit.symmetry.pair || (symmetric(fit) && !same_motions(fit.symmetry, A.fit.symmetry, scale_))) return false;
          if (fit.symmetry.pair != LowerPair::planar) return true;
          const Vec3 n = fit.symmetry.normal.normalized();
          MomentSums u = A.sums;
          u += B.sums;
          const double own = std::max(spread_along(A.sums, n), spread_along(B.sums, n));
          return spread_along(u, n) <= 2 * own + 3 * g_.samples.position_noise + 1e-6 * scale_;
        });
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
      if (grown_[p].elements.empty() || area_of(p) >= least_area(grown_[p].flat)) continue;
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

  /// A mesh patch grown first can take in faces of the surface beside it where the two meet
  /// without a crease (a revolved spline's flat cap the spline's first rows). Each boundary face
  /// that the neighbour's motions fit within its tolerance and less than half as far off as its
  /// own patch's goes over; the patches are refitted, and a pass that changes any patch's class is
  /// undone. Variational shape approximation's reassignment step
  /// (Cohen-Steiner, Alliez, Desbrun 2004), one face deep, with motions for proxies. Clouds are
  /// left: their boundary normals straddle both surfaces.
  void settle_boundaries() {
    if (cloud()) return;
    const double near = 1e-3 * scale_;
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<std::pair<Index, int>> moves;
      for (Index e = 0; e < Index(g_.size()); ++e) {
        const int a = label_[std::size_t(e)];
        if (a < 0 || !symmetric(grown_[std::size_t(a)].fit)) continue;
        const Grown& A = grown_[std::size_t(a)];
        const double own = deviation(g_, e, A.fit.symmetry.twists, near);
        if (own <= 0.05 * A.fit.tolerance) continue;
        int best = -1;
        double best_d = 0.5 * own;
        for (Index f : neighbours(g_, e)) {
          const int b = label_[std::size_t(f)];
          if (b < 0 || b == a || !symmetric(grown_[std::size_t(b)].fit)) continue;
          const Grown& B = grown_[std::size_t(b)];
          const double d = deviation(g_, e, B.fit.symmetry.twists, near);
          if (d < best_d && d <= B.fit.tolerance) best_d = d, best = b;
        }
        if (best >= 0) moves.emplace_back(e, best);
      }
      if (moves.empty()) return;
      std::vector<int> before(label_);
      std::vector<bool> touched(grown_.size(), false);
      for (const auto& [e, b] : moves) touched[std::size_t(label_[std::size_t(e)])] = touched[std::size_t(b)] = true, label_[std::size_t(e)] = b;
      std::vector<Grown> saved;
      std::vector<std::size_t> which;
      for (std::size_t r = 0; r < grown_.size(); ++r)
        if (touched[r]) saved.push_back(grown_[r]), which.push_back(r), grown_[r].elements.clear();
      for (Index e = 0; e < Index(g_.size()); ++e)
        if (const int r = label_[std::size_t(e)]; r >= 0 && touched[std::size_t(r)]) grown_[std::size_t(r)].elements.push_back(e);
      bool same_classes = true;
      for (std::size_t r : which) {
        Grown& G = grown_[r];
        const LowerPair was = G.fit.symmetry.pair;
        refit_whole(G);
        same_classes = same_classes && !G.elements.empty() && G.fit.symmetry.pair == was;
      }
      if (!same_classes) {
        label_ = before;
        for (std::size_t k = 0; k < which.size(); ++k) grown_[which[k]] = saved[k];
        return;
      }
    }
  }

  /// A mesh patch whose class holds only approximately (its own residual over a twentieth of the
  /// tolerance) joins an adjacent patch when their union keeps that patch's motions and fits them
  /// at under half that residual: a sphere band on a revolved spline beside its flat cap fits a
  /// sphere to 0.005 rad and the spline's revolution exactly; the more specific claim is not made
  /// where the data say it is the less specific one. Exact faces (a CAD sphere beside a coaxial
  /// torus, a cap) stay.
  void merge_approximate() {
    if (cloud()) return;
    merge_adjacent(
        true,
        [](const Grown& A, const Grown& B) {
          return symmetric(B.fit) && B.fit.symmetry.residual > 0.05 * B.fit.tolerance && symmetric(A.fit) &&
                 A.fit.symmetry.dof() < B.fit.symmetry.dof();
        },
        [&](const Grown& A, const Grown& B, const Classification& fit) {
          return same_motions(fit.symmetry, A.fit.symmetry, scale_) && fit.symmetry.residual < 0.5 * B.fit.symmetry.residual;
        });
  }

  /// Whether the samples are a depth camera's, with the noise measured on its flat regions
  /// (estimate_normals with a viewpoint).
  bool depth_camera() const { return cloud() && g_.samples.structured_noise > 1 && g_.samples.position_noise > 0; }
  /// How far (RMS) a depth camera's points may lie from the surface they are taken to be on: the
  /// faces of mOSD's boxes lie 0.97–1.11 × the measured noise off their planes, a can's side cut
  /// into planes 1.5–1.8 × (split_by_positions).
  double position_allowance() const { return 1.5 * g_.samples.position_noise; }

  /// The least area a patch keeps: PatchOptions::min_area_fraction of the whole, or half that for a
  /// depth camera's patch whose points lie on its surface within position_allowance() (`on_surface`:
  /// a region on its plane, a piece split_by_positions cut). The camera's normals are fitted over
  /// centimetres and straddle a narrow face's edges, where their weights (the area the analysis
  /// counts) drop to nothing: mOSD learn25's lower box's side keeps 56 % of its points' weights,
  /// 0.46 % of a scene whose table is 93 %, and was dissolved into its neighbours.
  double least_area(bool on_surface) const { return (depth_camera() && on_surface ? 0.5 : 1.0) * o_.min_area_fraction * total_area_; }

  /// A region's surface from its positions (depth cameras): established, with the cylinder as its
  /// surface, when they lie off every plane but on a cylinder about the region's own axis or slide
  /// within position_allowance.
  void settle_by_positions(Grown& r) const {
    const double within = position_allowance();
    if (off_plane(r.sums) <= within) return;  // flat: left to the rules for planes (a box's face beside its other pieces)
    const Symmetry& f = r.fit.symmetry;
    const Vec3 axis = f.pair == LowerPair::prismatic ? f.direction : f.axis_direction;
    if (!(axis.norm() > 0)) return;
    std::vector<Index> samples;
    for (Index e : r.elements) append_usable_samples(g_, e, samples);
    if (std::optional<Symmetry> c = cylinder_within(g_.samples, samples, axis, within)) r.surface = std::move(c), r.established = true;
  }

  /// A depth camera's patch whose points do not lie on its own surface but on simpler ones is
  /// split into those: two or three planes (planes_within, at least 30° apart), else a cylinder
  /// and a plane across its axis (cap_and_side), each within 1.5 × the position noise measured on
  /// the cloud's flat regions. The camera's normals are fitted over neighbourhoods centimetres
  /// wide and turn smoothly round an edge, so the element test lets a face's region run onto the
  /// next, and a box's two faces grow as one extrusion or surface of revolution, a can's lid and
  /// side as one surface of revolution (mOSD's boxes and cans): a more specific class than the
  /// data can tell from the simpler surfaces. A patch whose own plane, sphere or cylinder fits its
  /// points within that noise (a table, a can's side) stays. Other data are left: their normals
  /// see the crease.
  void split_by_positions() {
    if (!depth_camera()) return;
    const double within = position_allowance();
    const std::size_t patches = grown_.size();
    for (std::size_t r = 0; r < patches; ++r) {
      if (grown_[r].elements.empty() || grown_[r].surface) continue;  // its positions' surface is known
      std::vector<Index> samples, element_of;
      for (Index e : grown_[r].elements) append_usable_samples(g_, e, samples), element_of.resize(samples.size(), e);
      if (samples.size() < 60) continue;
      const Symmetry& own = grown_[r].fit.symmetry;
      const bool analytic = own.pair == LowerPair::planar || own.pair == LowerPair::spherical || own.pair == LowerPair::cylindrical;
      if (analytic && position_misfit(own, g_.samples, samples) <= within) continue;
      // Each piece: its samples' labels, and the surface it is (a plane: none given).
      std::vector<int> piece = planes_within(g_.samples, samples, 3, within, M_PI / 6);
      std::vector<std::optional<Symmetry>> surface(piece.empty() ? 0 : std::size_t(1 + *std::max_element(piece.begin(), piece.end())));
      if (piece.empty() && (own.pair == LowerPair::planar || own.pair == LowerPair::revolute || own.pair == LowerPair::cylindrical)) {
        CapAndSide cs = cap_and_side(g_.samples, samples, own.pair == LowerPair::planar ? own.normal : own.axis_direction, within);
        if (!cs.part.empty()) piece = std::move(cs.part), surface = {std::nullopt, std::move(cs.side)};
      }
      if (!piece.empty()) split(r, samples, element_of, piece, surface);
    }
  }

  /// Depth cameras: adjacent patches whose points lie on one plane within position_allowance are
  /// one plane. Their normals, fitted over centimetres, tilt near a rim where the positions do not:
  /// a can's lid cut out of its scene came out as planes whose normals are 8° apart, while its
  /// points lie on one plane within 1.2 × the noise.
  void merge_coplanar() {
    if (!depth_camera()) return;
    const double within = position_allowance();
    merge_adjacent(
        false, [&](const Grown& A, const Grown& B) { return !A.surface && !B.surface && off_plane(A.sums) <= within && off_plane(B.sums) <= within; },
        [&](const Grown& A, const Grown& B, const Classification&) {
          MomentSums u = A.sums;
          u += B.sums;
          return off_plane(u) <= within;
        });
  }

  /// Region r as the pieces of its samples (`piece[m]` of `samples[m]`, which lies in element
  /// `element_of[m]`), each a plane or the given surface. Pieces under the minimum patch area fold
  /// into the kept piece they touch most (labelled with it, left out of its fit, as fold_small
  /// does); weightless elements go with the largest.
  void split(std::size_t r, const std::vector<Index>& samples, const std::vector<Index>& element_of, const std::vector<int>& piece,
             const std::vector<std::optional<Symmetry>>& surface) {
    const std::size_t k = surface.size();
    std::vector<std::vector<Index>> pieces(k), folded(k);
    std::vector<double> piece_area(k, 0.0);
    std::vector<int> piece_of(g_.size(), -1);
    for (std::size_t m = 0; m < samples.size(); ++m) {
      const Index e = element_of[m];
      piece_area[std::size_t(piece[m])] += g_.samples.areas(samples[m]);
      if (piece_of[std::size_t(e)] < 0) piece_of[std::size_t(e)] = piece[m], pieces[std::size_t(piece[m])].push_back(e);
    }
    std::vector<std::size_t> kept;
    for (std::size_t j = 0; j < k; ++j)
      if (piece_area[j] >= least_area(true)) kept.push_back(j);
    if (kept.empty()) return;
    const std::size_t largest =
        *std::max_element(kept.begin(), kept.end(), [&](std::size_t a, std::size_t b) { return piece_area[a] < piece_area[b]; });
    for (std::size_t j = 0; j < k; ++j) {
      if (std::find(kept.begin(), kept.end(), j) != kept.end()) continue;
      std::vector<int> touches(k, 0);
      for (Index e : pieces[j])
        for (Index f : touching(g_, e))
          if (const int q = piece_of[std::size_t(f)]; q >= 0 && label_[std::size_t(f)] == int(r)) ++touches[std::size_t(q)];
      std::size_t into = largest;
      for (std::size_t q : kept)
        if (touches[q] > touches[into]) into = q;
      folded[into].insert(folded[into].end(), pieces[j].begin(), pieces[j].end());
    }
    for (Index e : grown_[r].elements)
      if (piece_of[std::size_t(e)] < 0) folded[largest].push_back(e);
    for (std::size_t q = 0; q < kept.size(); ++q) {
      const std::size_t j = kept[q], id = q == 0 ? r : grown_.size();
      if (q > 0) grown_.emplace_back();
      Grown& G = grown_[id];
      G.elements = std::move(pieces[j]);
      refit_whole(G);
      G.established = true;
      G.surface = surface[j];
      if (!G.surface) G.flat = true;
      G.elements.insert(G.elements.end(), folded[j].begin(), folded[j].end());
      for (Index e : G.elements) label_[std::size_t(e)] = int(id);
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
    if (cloud()) {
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
      // Every element kept, and they are those the fit is of (a mesh patch, mostly): it stands.
      if (kept == fitted.size() && sums.samples == r.sums.samples && (sums.C - r.sums.C).norm() <= 1e-12 * r.sums.C.norm()) return;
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
  std::vector<Vec3> centre_;  // a mesh's: each face's area-weighted sample centroid
  double total_area_ = 0;
  Vec3 origin_ = Vec3::Zero();
  double scale_ = 1;
  std::vector<Grown> grown_;
  mutable std::vector<unsigned> mark_;
  mutable unsigned stamp_ = 1;
};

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
    if (p >= 0) append_usable_samples(g_, e, samples_of[std::size_t(p)]);
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    Grown& r = grown_[order[k]];
    if (!r.flat && !r.surface) refit_inliers(r, int(order[k]));  // a piece split by positions is its surface's samples already
    Patch p;
    p.id = int(k);
    p.symmetry = r.surface ? with_motions(*r.surface, r.sums) : r.fit.symmetry;
    if (p.symmetry.pair == LowerPair::insufficient) p.symmetry.pair = LowerPair::none;
    p.area = area[order[k]];
    p.area_fraction = total_area_ > 0 ? p.area / total_area_ : 0;
    p.count = count[order[k]];
    p.rms_angle = p.symmetry.dof() > 0 ? p.symmetry.residual : r.fit.corrected_rms_angle(0);
    p.sums = r.sums;
    if (r.sums.area > 0) p.centroid = r.sums.origin + r.sums.first / r.sums.area;
    const double patch_radius = p.symmetry.pair == LowerPair::spherical ? moment_matrix(r.sums).frame.scale : 0;
    fit_surface(p, g_.samples, samples_of[k], patch_radius, 2 * g_.samples.position_noise, !cloud() || g_.samples.structured_noise > 1);
    if (cloud() && g_.samples.structured_noise > 1) flatten_if_flat(p, g_.samples, samples_of[k], 2 * g_.samples.position_noise);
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

Segmentation segment_regions(const SurfaceGraph& graph, const std::vector<int>& region, const PatchOptions& options) {
  if (graph.size() == 0) return {};
  if (region.size() != graph.size()) throw std::invalid_argument("segment_regions: one region per element");
  PatchOptions o = options;
  o.classify.cylinder_over_narrow_sphere = true;
  return Segmenter(graph, o).run_regions(region);
}

Segmentation segment(const SurfaceGraph& graph, const PatchOptions& options) {
  if (graph.size() == 0) return {};
  PatchOptions o = options;
  o.classify.cylinder_over_narrow_sphere = true;
  return Segmenter(graph, o).run();
}

}  // namespace reuleaux
