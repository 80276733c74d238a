// The part as a graph of elements for the segmentation (symmetry/patches.hpp).
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/geometry/mesh.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

namespace reuleaux::pipeline {

using io::LoadError;
using spatial::nearest_neighbours;
namespace {

/// CSR adjacency from a list of neighbour candidates per element: `adjacency` where `joined`
/// says, `touching` where `touches` says (a superset). Packed by counting, in two passes over the
/// candidates and with no list per element: a cloud's graph has 40 000 elements or more, and fresh
/// memory is much of its time.
template <class Candidates, class Touches, class Joined>
void build_adjacency(SurfaceGraph& g, Eigen::Index n, Candidates candidates, Touches touches, Joined joined) {
  // A row's start per element, then its fill: counted first, then written at the row's cursor.
  struct Rows {
    std::vector<Eigen::Index> start, cursor;
  };
  Rows adj{std::vector<Eigen::Index>(std::size_t(n) + 1, 0), {}}, touch = adj;
  const auto visit = [&](auto&& add) {
    for (Eigen::Index e = 0; e < n; ++e)
      for (Eigen::Index f : candidates(e)) {
        if (f < 0 || f == e || !touches(e, f)) continue;
        add(touch, g.touching, e, f);
        if (joined(e, f)) add(adj, g.adjacency, e, f);
      }
  };
  visit([](Rows& r, std::vector<Eigen::Index>&, Eigen::Index e, Eigen::Index f) { ++r.start[std::size_t(e) + 1], ++r.start[std::size_t(f) + 1]; });
  for (auto [r, flat] : {std::pair{&adj, &g.adjacency}, std::pair{&touch, &g.touching}}) {
    for (std::size_t i = 1; i < r->start.size(); ++i) r->start[i] += r->start[i - 1];
    r->cursor.assign(r->start.begin(), r->start.end() - 1);
    flat->assign(std::size_t(r->start.back()), 0);
  }
  visit([](Rows& r, std::vector<Eigen::Index>& flat, Eigen::Index e, Eigen::Index f) {
    flat[std::size_t(r.cursor[std::size_t(e)]++)] = f, flat[std::size_t(r.cursor[std::size_t(f)]++)] = e;
  });
  // Each row sorted and without repeats, compacted in place.
  const auto compact = [n](const std::vector<Eigen::Index>& start, std::vector<Eigen::Index>& offsets, std::vector<Eigen::Index>& flat) {
    offsets.assign(1, 0);
    offsets.reserve(std::size_t(n) + 1);
    auto out = flat.begin();
    for (Eigen::Index e = 0; e < n; ++e) {
      const auto b = flat.begin() + start[std::size_t(e)], end = flat.begin() + start[std::size_t(e) + 1];
      std::sort(b, end);
      out = std::copy(b, std::unique(b, end), out);
      offsets.push_back(Eigen::Index(out - flat.begin()));
    }
    flat.resize(std::size_t(out - flat.begin()));
  };
  compact(adj.start, g.adjacency_offsets, g.adjacency);
  compact(touch.start, g.touching_offsets, g.touching);
}

}  // namespace

SurfaceGraph surface_graph(const Part& part, double crease_angle_deg, double neighbour_angle_deg) {
  SurfaceGraph g;
  const double cos_crease = std::cos(crease_angle_deg * M_PI / 180);
  if (part.kind == PartKind::mesh) {
    const TriangleMesh& m = part.mesh;
    const Eigen::Index n = m.faces.cols();
    std::vector<Eigen::Index> face_of;
    if (part.cad) {
      // A CAD part's elements are its tessellation's triangles with the exact samples drawn over
      // them: points on the surface itself, no noise to correct the moments for.
      g.samples = part.cad->samples, face_of = part.cad->sample_triangle;
    } else {
      g.samples = quadrature_samples(m, &face_of);
      g.samples.position_noise = tessellation_deviation(m);
    }
    g.first_sample.assign(std::size_t(n) + 1, 0);
    for (Eigen::Index f : face_of) ++g.first_sample[std::size_t(f) + 1];
    for (std::size_t i = 1; i < g.first_sample.size(); ++i) g.first_sample[i] += g.first_sample[i - 1];
    Eigen::Matrix3Xd normal(3, n);
    for (Eigen::Index f = 0; f < n; ++f) {
      const Eigen::Vector3d a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)), c = m.vertices.col(m.faces(2, f));
      normal.col(f) = (b - a).cross(c - a).normalized();
    }
    // Faces are joined across their edges, and also to nearby faces that share no edge: real
    // exports leave gaps, T-junctions and little steps (a thread made of one solid per segment
    // has a step face between consecutive flank facets). A face and its k = 6 nearest by centroid
    // are joined when their centroids are within 1.5 × the sum of their circumradii; either way
    // only when their outward normals agree within the crease angle (opposite walls of a thin
    // plate face away from each other, and stay apart).
    Eigen::Matrix3Xd centroid(3, n);
    Eigen::VectorXd reach(n);
    for (Eigen::Index f = 0; f < n; ++f) {
      centroid.col(f) = (m.vertices.col(m.faces(0, f)) + m.vertices.col(m.faces(1, f)) + m.vertices.col(m.faces(2, f))) / 3;
      reach(f) = 0;
      for (int c = 0; c < 3; ++c) reach(f) = std::max(reach(f), (m.vertices.col(m.faces(c, f)) - centroid.col(f)).norm());
    }
    const Eigen::Matrix3Xi across = face_neighbours(m);
    // A B-rep is watertight by construction and its tessellation shares the edges' points: its
    // triangles are joined across edges only (a near join would bridge the two floors of a step).
    constexpr int kNear = 6;
    const Eigen::MatrixXi near = part.cad ? Eigen::MatrixXi::Constant(kNear, n, -1) : nearest_neighbours(centroid, kNear);
    auto edge_adjacent = [&](Eigen::Index e, Eigen::Index f) { return across(0, e) == f || across(1, e) == f || across(2, e) == f; };
    // Only pairs with e < f are offered; build_adjacency adds both directions.
    build_adjacency(
        g, n,
        [&](Eigen::Index e) {
          std::array<Eigen::Index, 3 + kNear> out;
          for (int s = 0; s < 3; ++s) out[std::size_t(s)] = across(s, e) > e ? across(s, e) : -1;
          for (int j = 0; j < kNear; ++j) out[std::size_t(3 + j)] = near(j, e) > e ? near(j, e) : -1;
          return out;
        },
        [&](Eigen::Index e, Eigen::Index f) {
          if (edge_adjacent(e, f)) return true;
          // Near, and each in the other's tangent plane (the gap or crack of one surface; not the
          // two floors of a step, which the moment matrix could not tell apart: a plane's motions
          // are those of every plane parallel to it): the line between the centroids rises out of
          // either face's plane by under a tenth of its length.
          const Eigen::Vector3d d = centroid.col(f) - centroid.col(e);
          const double rise = std::max(std::abs(normal.col(e).dot(d)), std::abs(normal.col(f).dot(d)));
          return d.norm() <= 1.5 * (reach(e) + reach(f)) && rise <= 0.1 * d.norm();
        },
        [&](Eigen::Index e, Eigen::Index f) { return normal.col(e).dot(normal.col(f)) >= cos_crease; });
    g.own_flat = own_flats(m, crease_angle_deg);
    return g;
  }
  g.samples = part.samples;
  const Eigen::Index n = g.samples.points.cols();
  g.first_sample.resize(std::size_t(n) + 1);
  for (Eigen::Index i = 0; i <= n; ++i) g.first_sample[std::size_t(i)] = i;
  // A cloud's estimated normals turn gradually across a crease (each is fitted over a
  // neighbourhood that straddles it), so neighbours are cut at a much smaller angle than mesh
  // faces: a crease of 60° blurred over 5 spacings still turns 12° from point to point, while a
  // smooth surface turns by spacing / radius.
  const double cos_neighbour = std::cos(std::min(crease_angle_deg, neighbour_angle_deg) * M_PI / 180);
  const Eigen::MatrixXi knn = nearest_neighbours(g.samples.points, 8);
  build_adjacency(
      g, n,
      [&](Eigen::Index e) {
        std::array<Eigen::Index, 8> out;
        for (int j = 0; j < 8; ++j) out[std::size_t(j)] = knn(j, e);
        return out;
      },
      [](Eigen::Index, Eigen::Index) { return true; },
      [&](Eigen::Index e, Eigen::Index f) { return std::abs(g.samples.normals.col(e).dot(g.samples.normals.col(f))) >= cos_neighbour; });
  return g;
}

Segmentation segment_part(const Part& part, const PatchOptions& options, double crease_angle_deg, double* segment_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const SurfaceGraph graph = surface_graph(part, crease_angle_deg, options.cloud_neighbour_angle_deg);
  if (!part.cad) {
    Segmentation s = segment(graph, options);
    if (segment_ms) *segment_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return s;
  }
  // A CAD part's patches are unions of its B-rep faces, each said with the faces' CAD types. Its
  // samples are exact, so each face is classified to 1e-4 rad (the fit of a real file's B-spline
  // faces to the surfaces they stand for), not to the tolerance meant for noise: a chamfer's
  // narrow cone band is 0.02 rad from a sphere band.
  const CadSurface& cad = *part.cad;
  PatchOptions exact = options;
  exact.classify.tolerance = std::min(options.classify.tolerance, 1e-4);
  Segmentation s = segment_regions(graph, cad.triangle_face, exact);
  std::vector<std::vector<int>> faces(s.patches.size());
  for (std::size_t t = 0; t < s.labels.size(); ++t)
    if (const int p = s.labels[t]; p >= 0) faces[std::size_t(p)].push_back(cad.triangle_face[t]);
  for (std::size_t p = 0; p < s.patches.size(); ++p) {
    std::vector<int>& f = faces[p];
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
    std::vector<std::string> types;
    for (int k : f) types.push_back(io::to_string(cad.faces[std::size_t(k)].type));
    std::sort(types.begin(), types.end());
    types.erase(std::unique(types.begin(), types.end()), types.end());
    std::string joined;
    for (const std::string& t : types) joined += (joined.empty() ? "" : "+") + t;
    s.patches[p].cad_faces = std::move(f), s.patches[p].cad_type = joined;
  }
  if (segment_ms) *segment_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace reuleaux::pipeline
