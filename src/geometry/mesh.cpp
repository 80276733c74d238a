#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/lie/so3.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <set>
#include <vector>

namespace reuleaux {
namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

/// Every (face, slot) use of an edge, sorted by the edge's key: uses of one edge are adjacent.
/// A sorted array rather than a hash map of lists: no allocation per edge, and it is read in order.
struct EdgeUse {
  std::uint64_t key;
  int face, slot;  // the edge runs from corner `slot` to corner `slot + 1` of `face`
  bool operator<(const EdgeUse& o) const { return key < o.key; }
};
std::vector<EdgeUse> sorted_edges(const TriangleMesh& m) {
  std::vector<EdgeUse> e;
  e.reserve(std::size_t(3 * m.faces.cols()));
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f)
    for (int s = 0; s < 3; ++s) e.push_back({edge_key(m.faces(s, f), m.faces((s + 1) % 3, f)), int(f), s});
  std::sort(e.begin(), e.end());
  return e;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

Eigen::Vector3d face_cross(const TriangleMesh& m, Eigen::Index f) {
  const Eigen::Vector3d a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)), c = m.vertices.col(m.faces(2, f));
  return (b - a).cross(c - a);
}

}  // namespace

std::size_t weld_vertices(TriangleMesh& mesh, double relative_tolerance) {
  const Eigen::Index n = mesh.vertices.cols();
  if (n == 0) return 0;
  const Eigen::Vector3d lo = mesh.vertices.rowwise().minCoeff(), hi = mesh.vertices.rowwise().maxCoeff();
  const double diag = (hi - lo).norm();
  const double cell = std::max(diag * relative_tolerance, std::numeric_limits<double>::min());
  // Quantise to a grid of the tolerance, sort by cell and merge equal cells: exact duplicates
  // (the STL case) always merge; near-duplicates merge unless a cell boundary separates them.
  // Sorting keeps it allocation-light and cache-friendly for millions of corners.
  using Key = std::array<std::int64_t, 3>;
  std::vector<std::pair<Key, int>> keyed(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d q = ((mesh.vertices.col(i) - lo) / cell).array().round();
    keyed[std::size_t(i)] = {Key{std::int64_t(q.x()), std::int64_t(q.y()), std::int64_t(q.z())}, int(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> remap(static_cast<std::size_t>(n));
  Eigen::Matrix3Xd kept(3, n);
  int count = -1;
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) kept.col(++count) = mesh.vertices.col(keyed[k].second);
    remap[std::size_t(keyed[k].second)] = count;
  }
  ++count;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
    for (int c = 0; c < 3; ++c) mesh.faces(c, f) = remap[std::size_t(mesh.faces(c, f))];
  mesh.vertices = kept.leftCols(count);
  mesh.corner_normals.resize(3, 0);
  return std::size_t(n - count);
}

std::size_t remove_degenerate_faces(TriangleMesh& mesh, double max_coordinate) {
  const Eigen::Index nv = mesh.vertices.cols();
  Eigen::Index kept = 0;
  const bool has_normals = mesh.smooth();
  auto bounded = [&](int v) { return bounded_point(mesh.vertices.col(v), max_coordinate); };
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const auto a = mesh.faces(0, f), b = mesh.faces(1, f), c = mesh.faces(2, f);
    bool ok = a != b && b != c && a != c && a >= 0 && b >= 0 && c >= 0 && a < nv && b < nv && c < nv;
    ok = ok && bounded(a) && bounded(b) && bounded(c);
    if (ok) {
      const double area2 = face_cross(mesh, f).norm();
      ok = std::isfinite(area2) && area2 > 0;
    }
    if (!ok) continue;
    mesh.faces.col(kept) = mesh.faces.col(f);
    if (has_normals) mesh.corner_normals.middleCols<3>(3 * kept) = mesh.corner_normals.middleCols<3>(3 * f);
    ++kept;
  }
  const auto dropped = std::size_t(mesh.faces.cols() - kept);
  mesh.faces.conservativeResize(3, kept);
  if (has_normals) mesh.corner_normals.conservativeResize(3, 3 * kept);
  return dropped;
}

std::size_t remove_unused_vertices(TriangleMesh& mesh) {
  std::vector<int> remap(std::size_t(mesh.vertices.cols()), -1);
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
    for (int c = 0; c < 3; ++c) remap[std::size_t(mesh.faces(c, f))] = 0;
  int n = 0;
  for (Eigen::Index v = 0; v < mesh.vertices.cols(); ++v)
    if (remap[std::size_t(v)] == 0) {
      mesh.vertices.col(n) = mesh.vertices.col(v);
      remap[std::size_t(v)] = n++;
    }
  const auto dropped = std::size_t(mesh.vertices.cols() - n);
  mesh.vertices.conservativeResize(3, n);
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
    for (int c = 0; c < 3; ++c) mesh.faces(c, f) = remap[std::size_t(mesh.faces(c, f))];
  return dropped;
}

std::size_t orient_faces(TriangleMesh& mesh) {
  const Eigen::Index nf = mesh.faces.cols();
  mesh.corner_normals.resize(3, 0);
  if (nf == 0) return 0;
  // Across a manifold edge, consistent faces run the edge in opposite directions; `same[u]` says
  // the two uses of edge u run it the same way, so exactly one of the two faces must flip.
  const std::vector<EdgeUse> edges = sorted_edges(mesh);
  // A face has at most three manifold edges: its links fit in a fixed slot per edge (−1: none).
  struct Link {
    int other = -1;
    bool same = false;
  };
  std::vector<std::array<Link, 3>> links(static_cast<std::size_t>(nf));
  std::vector<bool> boundary_of(static_cast<std::size_t>(nf), false);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 2) {
      const EdgeUse &e = edges[i], &g = edges[i + 1];
      const bool same = mesh.faces(e.slot, e.face) == mesh.faces(g.slot, g.face);
      links[std::size_t(e.face)][std::size_t(e.slot)] = {g.face, same};
      links[std::size_t(g.face)][std::size_t(g.slot)] = {e.face, same};
    } else {
      for (std::size_t k = i; k < j; ++k) boundary_of[std::size_t(edges[k].face)] = true;
    }
    i = j;
  }
  // Breadth first over each component: flip[f] relative to the component's first face.
  std::vector<int> component(static_cast<std::size_t>(nf), -1);
  std::vector<char> flip(static_cast<std::size_t>(nf), 0);
  std::vector<std::vector<int>> members;
  std::vector<bool> closed;
  for (int seed = 0; seed < int(nf); ++seed) {
    if (component[std::size_t(seed)] >= 0) continue;
    const int c = int(members.size());
    members.emplace_back(std::vector<int>{seed});
    closed.push_back(true);
    component[std::size_t(seed)] = c;
    for (std::size_t q = 0; q < members[std::size_t(c)].size(); ++q) {
      const int f = members[std::size_t(c)][q];
      if (boundary_of[std::size_t(f)]) closed[std::size_t(c)] = false;
      for (const Link& l : links[std::size_t(f)]) {
        if (l.other < 0 || component[std::size_t(l.other)] >= 0) continue;  // a conflict here means non-orientable: left as is
        component[std::size_t(l.other)] = c;
        flip[std::size_t(l.other)] = char(flip[std::size_t(f)] ^ (l.same ? 1 : 0));
        members[std::size_t(c)].push_back(l.other);
      }
    }
  }
  auto cross = [&](int f) { return face_cross(mesh, f); };
  // Signed volume (divergence theorem: V = Σ a · (b × c) / 6) of each component as made consistent,
  // about the component's first vertex so that distant parts lose no precision.
  std::vector<double> volume(members.size(), 0.0);
  std::vector<Eigen::AlignedBox3d> box(members.size());
  for (std::size_t c = 0; c < members.size(); ++c) {
    const Eigen::Vector3d o = mesh.vertices.col(mesh.faces(0, members[c][0]));
    for (int f : members[c]) {
      const double v = (mesh.vertices.col(mesh.faces(0, f)) - o).dot(cross(f)) / 6;
      volume[c] += flip[std::size_t(f)] ? -v : v;
      for (int k = 0; k < 3; ++k) box[c].extend(Eigen::Vector3d(mesh.vertices.col(mesh.faces(k, f))));
    }
  }
  // Nesting: how many other closed components contain a vertex of this one (ray parity along a
  // direction unlikely to graze an edge). Boxes cull the pairs that cannot nest.
  auto contains = [&](std::size_t d, const Eigen::Vector3d& p) {
    const Eigen::Vector3d dir = Eigen::Vector3d(0.5773, 0.5774, 0.5775).normalized();
    int hits = 0;
    for (int f : members[d]) {
      // Möller–Trumbore ray–triangle intersection.
      const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), e1 = mesh.vertices.col(mesh.faces(1, f)) - a,
                            e2 = mesh.vertices.col(mesh.faces(2, f)) - a;
      const Eigen::Vector3d h = dir.cross(e2);
      const double det = e1.dot(h);
      if (std::abs(det) < 1e-300) continue;
      const Eigen::Vector3d s = p - a;
      const double u = s.dot(h) / det;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d q = s.cross(e1);
      const double v = dir.dot(q) / det;
      if (v < 0 || u + v > 1) continue;
      if (e2.dot(q) / det > 0) ++hits;
    }
    return hits % 2 == 1;
  };
  std::size_t flipped = 0;
  for (std::size_t c = 0; c < members.size(); ++c) {
    bool reverse = false;
    if (closed[c]) {
      int depth = 0;
      const Eigen::Vector3d p = mesh.vertices.col(mesh.faces(0, members[c][0]));
      for (std::size_t d = 0; d < members.size(); ++d)
        if (d != c && closed[d] && box[d].contains(box[c]) && contains(d, p)) ++depth;
      reverse = (volume[c] < 0) == (depth % 2 == 0);
    } else {
      std::size_t kept = 0;
      for (int f : members[c]) kept += flip[std::size_t(f)] ? 0 : 1;
      reverse = 2 * kept < members[c].size();
    }
    for (int f : members[c])
      if (bool(flip[std::size_t(f)]) != reverse) {
        std::swap(mesh.faces(1, f), mesh.faces(2, f));
        ++flipped;
      }
  }
  return flipped;
}

std::vector<std::pair<int, int>> boundary_edges(const TriangleMesh& mesh) {
  std::vector<std::pair<int, int>> out;
  const std::vector<EdgeUse> edges = sorted_edges(mesh);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 1) out.emplace_back(mesh.faces(edges[i].slot, edges[i].face), mesh.faces((edges[i].slot + 1) % 3, edges[i].face));
    i = j;
  }
  return out;
}

std::size_t split_t_junctions(TriangleMesh& mesh, double relative_tolerance) {
  if (mesh.faces.cols() == 0) return 0;
  const Eigen::Vector3d lo = mesh.vertices.rowwise().minCoeff(), hi = mesh.vertices.rowwise().maxCoeff();
  const double tol = relative_tolerance * (hi - lo).norm();
  std::size_t splits = 0;
  // Each pass splits every boundary edge at the boundary vertex nearest its start that lies on it;
  // a split edge's halves are looked at again in the next pass (an edge may carry several).
  for (int pass = 0; pass < 64; ++pass) {
    const auto boundary = boundary_edges(mesh);
    if (boundary.empty()) break;
    std::vector<int> verts;
    for (const auto& [a, b] : boundary) verts.push_back(a), verts.push_back(b);
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    // A grid over the boundary vertices with cells of the median boundary edge's length (and no
    // smaller than the tolerance): a typical edge then crosses a few cells only.
    std::vector<double> lengths;
    for (const auto& [a, b] : boundary) lengths.push_back((mesh.vertices.col(a) - mesh.vertices.col(b)).norm());
    std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
    const double cell = std::max({tol, lengths[lengths.size() / 2], 1e-300});
    std::vector<std::pair<std::uint64_t, int>> grid;
    auto key = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d q = ((p - lo) / cell).array().floor();
      auto u = [](double x) { return std::uint64_t(std::int64_t(x)); };
      return (u(q.x()) * 73856093u) ^ (u(q.y()) * 19349663u) ^ (u(q.z()) * 83492791u);
    };
    for (int v : verts) grid.emplace_back(key(mesh.vertices.col(v)), v);
    std::sort(grid.begin(), grid.end());
    std::map<std::pair<int, int>, int> split_at;  // boundary edge (a, b) → vertex to split at
    for (const auto& edge : boundary) {
      const int a = edge.first, b = edge.second;
      const Eigen::Vector3d pa = mesh.vertices.col(a), pb = mesh.vertices.col(b), d = pb - pa;
      const double len2 = d.squaredNorm();
      if (!(len2 > 0)) continue;
      double best = 2;
      int best_v = -1;
      auto consider = [&](int v) {
        if (v == a || v == b) return;
        const Eigen::Vector3d pv = mesh.vertices.col(v);
        const double t = (pv - pa).dot(d) / len2;
        if (t <= 1e-9 || t >= 1 - 1e-9 || (pa + t * d - pv).norm() > tol) return;
        if (t < best) best = t, best_v = v;
      };
      // Visit the cells along the edge (sampled at half-cell steps, with their neighbours), or,
      // for an edge that would visit more cells than there are boundary vertices, every vertex.
      const double steps = std::ceil(std::sqrt(len2) / cell * 2);
      if (27 * steps > double(grid.size())) {
        for (int v : verts) consider(v);
      } else {
        std::vector<std::uint64_t> keys;
        for (int s = 0; s <= int(steps); ++s) {
          const Eigen::Vector3d p = pa + d * (double(s) / steps);
          for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dz = -1; dz <= 1; ++dz) keys.push_back(key(p + cell * Eigen::Vector3d(dx, dy, dz)));
        }
        std::sort(keys.begin(), keys.end());
        keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
        for (std::uint64_t k : keys)
          for (auto it = std::lower_bound(grid.begin(), grid.end(), std::make_pair(k, INT32_MIN)); it != grid.end() && it->first == k; ++it)
            consider(it->second);
      }
      if (best_v >= 0) split_at[{a, b}] = best_v;
    }
    if (split_at.empty()) break;
    // Split the face that owns each marked edge: (a, b, c) → (a, v, c) and (v, b, c).
    std::vector<Eigen::Vector3i> extra;
    for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f)
      for (int s = 0; s < 3; ++s) {
        const int a = mesh.faces(s, f), b = mesh.faces((s + 1) % 3, f), c = mesh.faces((s + 2) % 3, f);
        const auto it = split_at.find({a, b});
        if (it == split_at.end()) continue;
        const int v = it->second;
        split_at.erase(it);
        mesh.faces.col(f) = Eigen::Vector3i(a, v, c);
        extra.emplace_back(v, b, c);
        ++splits;
        break;  // one split per face per pass
      }
    const Eigen::Index n0 = mesh.faces.cols();
    mesh.faces.conservativeResize(3, n0 + Eigen::Index(extra.size()));
    for (std::size_t i = 0; i < extra.size(); ++i) mesh.faces.col(n0 + Eigen::Index(i)) = extra[i];
  }
  mesh.corner_normals.resize(3, 0);
  return splits;
}

MeshRepairs repair_mesh(TriangleMesh& mesh, double max_coordinate) {
  MeshRepairs r;
  r.degenerate_faces = remove_degenerate_faces(mesh, max_coordinate);
  r.unused_vertices = remove_unused_vertices(mesh);
  if (mesh.faces.cols() == 0) return r;
  weld_vertices(mesh);
  r.degenerate_faces += remove_degenerate_faces(mesh, max_coordinate);
  r.t_junctions_split = split_t_junctions(mesh);  // returns at once on a closed mesh
  r.faces_flipped = orient_faces(mesh);
  return r;
}

void compute_face_normals(TriangleMesh& mesh) {
  mesh.corner_normals.resize(3, 3 * mesh.faces.cols());
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3d n = face_cross(mesh, f).normalized();
    mesh.corner_normals.middleCols<3>(3 * f).colwise() = n;
  }
}

namespace {

/// own_flats over the mesh's sorted edges (compute_crease_normals has them already).
std::vector<int> own_flats(const TriangleMesh& mesh, const std::vector<EdgeUse>& edges, double crease_angle_deg) {
  const Eigen::Index nf = mesh.faces.cols();
  const double cos_crease = std::cos(crease_angle_deg * M_PI / 180), cos_flat = std::cos(0.25 * M_PI / 180);
  std::vector<Eigen::Vector3d> fn(static_cast<std::size_t>(nf));
  std::vector<double> area(static_cast<std::size_t>(nf));
  double total = 0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d c = face_cross(mesh, f);
    fn[std::size_t(f)] = c.normalized(), area[std::size_t(f)] = 0.5 * c.norm(), total += area[std::size_t(f)];
  }
  auto usable = [&](int f) { return fn[std::size_t(f)].allFinite(); };
  // Smooth manifold edges (dihedral angle under the crease angle): the faces and the edge's direction.
  struct Fold {
    int f, g;
    Eigen::Vector3d along;
  };
  std::vector<Fold> smooth;
  std::vector<std::vector<int>> across(static_cast<std::size_t>(nf));
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const int f = edges[i].face, g = j - i == 2 ? edges[i + 1].face : -1;
    if (g >= 0 && usable(f) && usable(g) && fn[std::size_t(f)].dot(fn[std::size_t(g)]) >= cos_crease) {
      const Eigen::Vector3d along = mesh.vertices.col(mesh.faces((edges[i].slot + 1) % 3, f)) - mesh.vertices.col(mesh.faces(edges[i].slot, f));
      smooth.push_back({f, g, along.normalized()});
      across[std::size_t(f)].push_back(g), across[std::size_t(g)].push_back(f);
    }
    i = j;
  }
  // Flats grown breadth first, each face within 0.25° of the flat's first face (pairwise
  // closeness alone would chain round a finely tessellated torus's top circle).
  std::vector<int> flat(static_cast<std::size_t>(nf), -1);
  for (Eigen::Index s0 = 0; s0 < nf; ++s0) {
    if (flat[std::size_t(s0)] >= 0 || !usable(int(s0))) continue;
    std::vector<int> queue{int(s0)};
    flat[std::size_t(s0)] = int(s0);
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (int g : across[std::size_t(queue[q])])
        if (flat[std::size_t(g)] < 0 && fn[std::size_t(g)].dot(fn[std::size_t(s0)]) >= cos_flat) flat[std::size_t(g)] = int(s0), queue.push_back(g);
  }
  auto flat_of = [&](int f) { return flat[std::size_t(f)]; };
  // Each flat's outline (the vertices of its edges that no face of the flat shares): where its
  // extent is found.
  std::vector<std::vector<int>> outline(static_cast<std::size_t>(nf));
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    for (std::size_t k = i; k < j; ++k) {
      const int f = edges[k].face;
      if (!usable(f)) continue;
      const int r = flat_of(f);
      bool inner = false;
      for (std::size_t l = i; l < j; ++l) inner = inner || (l != k && usable(edges[l].face) && flat_of(edges[l].face) == r);
      if (inner) continue;
      outline[std::size_t(r)].push_back(mesh.faces(edges[k].slot, f));
      outline[std::size_t(r)].push_back(mesh.faces((edges[k].slot + 1) % 3, f));
    }
    i = j;
  }
  for (auto& o : outline) std::sort(o.begin(), o.end()), o.erase(std::unique(o.begin(), o.end()), o.end());
  // The extent of flat r across a fold along d: in its plane, perpendicular to d.
  auto width = [&](int r, const Eigen::Vector3d& d) {
    const Eigen::Vector3d t = fn[std::size_t(r)].cross(d);
    double lo = INFINITY, hi = -INFINITY;
    for (int v : outline[std::size_t(r)]) {
      const double x = t.dot(mesh.vertices.col(v));
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    return hi - lo;
  };
  std::vector<char> turns(static_cast<std::size_t>(nf), 0), narrow(static_cast<std::size_t>(nf), 0);
  std::set<std::pair<int, int>> seen;
  for (const Fold& k : smooth) {
    const int a = flat_of(k.f), b = flat_of(k.g);
    if (a == b) continue;  // inside one flat
    if (!seen.emplace(std::min(a, b), std::max(a, b)).second) continue;
    const double wa = width(a, k.along), wb = width(b, k.along);
    turns[std::size_t(a)] = turns[std::size_t(b)] = 1;
    if (wa < 1.5 * wb) narrow[std::size_t(a)] = 1;
    if (wb < 1.5 * wa) narrow[std::size_t(b)] = 1;
  }
  std::vector<double> flat_area(static_cast<std::size_t>(nf), 0.0);
  for (Eigen::Index f = 0; f < nf; ++f)
    if (usable(int(f))) flat_area[std::size_t(flat_of(int(f)))] += area[std::size_t(f)];
  std::vector<int> out(static_cast<std::size_t>(nf), -1);
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (!usable(int(f))) continue;
    const int r = flat_of(int(f));
    if (turns[std::size_t(r)] && !narrow[std::size_t(r)] && flat_area[std::size_t(r)] >= 0.005 * total) out[std::size_t(f)] = r;
  }
  return out;
}

}  // namespace

std::vector<int> own_flats(const TriangleMesh& mesh, double crease_angle_deg) { return own_flats(mesh, sorted_edges(mesh), crease_angle_deg); }

void compute_crease_normals(TriangleMesh& mesh, double crease_angle_deg) {
  const Eigen::Index nf = mesh.faces.cols();
  const double cos_crease = std::cos(crease_angle_deg * M_PI / 180);
  std::vector<Eigen::Vector3d> fn(static_cast<std::size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) fn[std::size_t(f)] = face_cross(mesh, f).normalized();

  // Corners are (face, slot) = 3f + slot. Two faces joined across a smooth edge share the corners
  // at the edge's two ends; wedges are the resulting classes. Non-manifold edges (3+ faces) are
  // treated as sharp.
  const std::vector<EdgeUse> edges = sorted_edges(mesh);
  UnionFind uf(static_cast<std::size_t>(3 * nf));
  auto corner_of = [&](int f, int vertex) {
    for (int s = 0; s < 3; ++s)
      if (mesh.faces(s, f) == vertex) return 3 * f + s;
    return -1;
  };
  // Edge slot s of face f (from corner s to s + 1) is on the mesh's boundary (one face only).
  std::vector<char> boundary(std::size_t(3 * nf), 0);
  // A face of its own (a flat plane wider than what it turns into, own_flats) keeps its plane's
  // normal up to its edges: averaged with the next face's, the interpolated normals would lean its
  // whole face into that neighbour (a CAD face beside a tangent fillet's first facet by a quarter
  // of the facet's turn). Its smooth edges are cut, and on the far side the neighbour's corner
  // normal is reflected from its own surface (`reflected`, below).
  const std::vector<int> own = own_flats(mesh, edges, crease_angle_deg);
  std::vector<char> cut(std::size_t(3 * nf), 0);  // edge slots cut beside a face of its own
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 1) boundary[std::size_t(3 * edges[i].face + edges[i].slot)] = 1;
    if (j - i == 2) {  // a manifold edge; boundary and non-manifold edges stay sharp
      const int f = edges[i].face, g = edges[i + 1].face;
      if (!(fn[std::size_t(f)].dot(fn[std::size_t(g)]) >= cos_crease)) {
        // a crease (or a degenerate face): sharp, as it always was; a cylinder's rim stays radial
      } else if (own[std::size_t(f)] != own[std::size_t(g)]) {
        if (own[std::size_t(f)] < 0) cut[std::size_t(3 * f + edges[i].slot)] = 1;
        if (own[std::size_t(g)] < 0) cut[std::size_t(3 * g + edges[i + 1].slot)] = 1;
      } else {
        const int a = mesh.faces(edges[i].slot, f), b = mesh.faces((edges[i].slot + 1) % 3, f);
        uf.unite(corner_of(f, a), corner_of(g, a));
        uf.unite(corner_of(f, b), corner_of(g, b));
      }
    }
    i = j;
  }
  // Angle-weighted sum of face normals per wedge, and of the faces' centroids (where that mean
  // normal holds).
  std::vector<Eigen::Vector3d> sum(std::size_t(3 * nf), Eigen::Vector3d::Zero()), at(std::size_t(3 * nf), Eigen::Vector3d::Zero());
  std::vector<double> weight(std::size_t(3 * nf), 0);
  std::vector<char> open(std::size_t(3 * nf), 0);                                    // 1: at the mesh's boundary; 2: only at a cut edge
  std::vector<Eigen::Matrix3d> along(std::size_t(3 * nf), Eigen::Matrix3d::Zero());  // Σ e eᵀ of the boundary edges' directions
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int s = 0; s < 3; ++s) {
      const Eigen::Vector3d p = mesh.vertices.col(mesh.faces(s, f));
      const Eigen::Vector3d q = mesh.vertices.col(mesh.faces((s + 1) % 3, f)), r = mesh.vertices.col(mesh.faces((s + 2) % 3, f));
      const Eigen::Vector3d e1 = (q - p).normalized(), e2 = (r - p).normalized();
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      const auto w = std::size_t(uf.find(int(3 * f + s)));
      sum[w] += angle * fn[std::size_t(f)];
      at[w] += angle * (p + q + r) / 3;
      weight[w] += angle;
      // A corner on a boundary edge (the edge leaving it, or the one arriving at it) makes its wedge
      // one-sided. (A crease does too, but there the normal rarely turns across the crease as it does
      // across an open patch's edge, and a cylinder's rim must stay exactly radial.)
      if (boundary[std::size_t(3 * f + s)]) open[w] = 1, along[w] += e1 * e1.transpose();
      if (boundary[std::size_t(3 * f + (s + 2) % 3)]) open[w] = 1, along[w] += e2 * e2.transpose();
      if ((cut[std::size_t(3 * f + s)] || cut[std::size_t(3 * f + (s + 2) % 3)]) && !open[w]) open[w] = 2;
    }
  std::vector<Eigen::Vector3d> wedge(std::size_t(3 * nf));
  for (std::size_t w = 0; w < wedge.size(); ++w) wedge[w] = sum[w].norm() > 0 ? Eigen::Vector3d(sum[w].normalized()) : Eigen::Vector3d::Zero();
  // A one-sided wedge (at an open boundary) averages faces on one side only: its mean normal
  // is that of the surface half a face inward, not at the vertex, which lifts the spectrum of a
  // coarse open patch above the tolerance (a spherical cap of 16 segments per turn: 0.042 rad).
  // Extrapolate from the full wedges of the neighbours inside the same smooth region: fit the
  // normal's gradient J over the tangent plane, n_u − a ≈ J (x_u − x_a), by least squares (the
  // pseudo-inverse: a direction the neighbours do not span gets no gradient), and take
  // n(v) = a + J (v − x_a) across the edge, a and x_a the wedge's mean normal and where it holds.
  std::vector<std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> inner(std::size_t(3 * nf));  // (position, normal)
  // For each open wedge w not yet extrapolated, the neighbours across its faces whose wedge `usable`
  // accepts, each vertex once, with the normal `normal_of` gives it.
  auto gather = [&](const std::vector<char>& skip, auto&& usable, const std::vector<Eigen::Vector3d>& normal_of) {
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int s = 0; s < 3; ++s) {
        const auto w = std::size_t(uf.find(int(3 * f + s)));
        if (!open[w] || skip[w]) continue;
        for (int o = 1; o < 3; ++o) {
          const auto u = std::size_t(uf.find(int(3 * f + (s + o) % 3)));
          if (!usable(u)) continue;
          const Eigen::Vector3d x = mesh.vertices.col(mesh.faces((s + o) % 3, f));
          auto& list = inner[w];
          if (std::none_of(list.begin(), list.end(), [&](const auto& e) { return e.first == x; })) list.emplace_back(x, normal_of[u]);
        }
      }
  };
  auto extrapolated = [&](std::size_t w, const Eigen::Vector3d& v) -> Eigen::Vector3d {
    const Eigen::Vector3d a = wedge[w], xa = at[w] / weight[w];
    // A tangent basis at a.
    const auto [e1, e2] = perpendicular_basis(a);
    const Eigen::Vector3d t1 = -e1, t2 = -e2;
    Eigen::Matrix2d DD = Eigen::Matrix2d::Zero();
    Eigen::Matrix<double, 3, 2> ND = Eigen::Matrix<double, 3, 2>::Zero();
    for (const auto& [x, n] : inner[w]) {
      if (n.dot(a) < cos_crease) continue;
      const Eigen::Vector2d d((x - xa).dot(t1), (x - xa).dot(t2));
      DD += d * d.transpose(), ND += (n - a) * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(DD);
    const double top = es.eigenvalues()(1);
    if (!(top > 0)) return a;
    Eigen::Matrix2d pinv = Eigen::Matrix2d::Zero();
    for (int i = 0; i < 2; ++i)
      if (es.eigenvalues()(i) > 1e-3 * top) pinv += es.eigenvectors().col(i) * es.eigenvectors().col(i).transpose() / es.eigenvalues()(i);
    // Only the offset across the boundary edges (their mean direction: the principal axis of Σ e eᵀ) is
    // extrapolated: along the edge the wedge's faces straddle the vertex, but their centroids need not
    // (a quad's diagonal puts one triangle on one side and two on the other).
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> edges(along[w]);
    const Eigen::Vector3d edge = edges.eigenvectors().col(2);
    Eigen::Vector3d inward = a.cross(edge);
    if (!(inward.norm() > 1e-6)) return a;
    inward.normalize();
    // At a corner (boundary edges in two directions) the whole offset is across edges.
    const bool corner = edges.eigenvalues()(1) > 0.25 * edges.eigenvalues()(2);
    const Eigen::Vector3d offset = corner ? Eigen::Vector3d(v - xa) : Eigen::Vector3d((v - xa).dot(inward) * inward);
    const Eigen::Vector2d dv(offset.dot(t1), offset.dot(t2));
    const Eigen::Vector3d n = a + ND * pinv * dv;
    return n.norm() > 0 && n.normalized().dot(a) >= cos_crease ? Eigen::Vector3d(n.normalized()) : a;
  };
  // A wedge beside a face of its own holds the faces between the cut edge and its inner
  // neighbours, its mean normal holding midway: the normal at the edge turns from it as far again
  // as from the neighbours to it (a tessellated arc's first facet: exactly the arc's normal at the
  // tangent edge). The general fit above places the mean at the faces' centroids, a third of the
  // way across a facet's triangles.
  auto reflected = [&](std::size_t w) -> Eigen::Vector3d {
    const Eigen::Vector3d a = wedge[w];
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const auto& [x, n] : inner[w])
      if (n.dot(a) >= cos_crease) m += n;
    if (!(m.norm() > 0)) return a;
    const Eigen::Vector3d n = 2 * a - m.normalized();
    return n.norm() > 0 && n.normalized().dot(a) >= cos_crease ? Eigen::Vector3d(n.normalized()) : a;
  };
  // Wedges with full neighbours first; then those with none (a patch's corner, whose faces touch only
  // other edge vertices) from their neighbours as just extrapolated.
  std::vector<Eigen::Vector3d> result(wedge);
  std::vector<char> done(wedge.size(), 0);
  auto extrapolate_gathered = [&] {
    for (Eigen::Index c = 0; c < 3 * nf; ++c) {
      const auto w = std::size_t(uf.find(int(c)));
      if (done[w] || wedge[w].isZero() || !open[w] || inner[w].empty()) continue;
      result[w] = open[w] == 2 ? reflected(w) : extrapolated(w, mesh.vertices.col(mesh.faces(c % 3, c / 3)));
      done[w] = 1;
    }
  };
  gather(
      done, [&](std::size_t u) { return !open[u] && !wedge[u].isZero(); }, wedge);
  extrapolate_gathered();
  gather(
      done, [&](std::size_t u) { return done[u] != 0; }, result);
  extrapolate_gathered();
  mesh.corner_normals.resize(3, 3 * nf);
  for (Eigen::Index c = 0; c < 3 * nf; ++c) {
    const auto w = std::size_t(uf.find(int(c)));
    mesh.corner_normals.col(c) = wedge[w].isZero() ? fn[std::size_t(c / 3)] : result[w];
  }
}

Eigen::Matrix3Xi face_neighbours(const TriangleMesh& mesh) {
  Eigen::Matrix3Xi nb = Eigen::Matrix3Xi::Constant(3, mesh.faces.cols(), -1);
  const std::vector<EdgeUse> edges = sorted_edges(mesh);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 2) {
      nb(edges[i].slot, edges[i].face) = edges[i + 1].face;
      nb(edges[i + 1].slot, edges[i + 1].face) = edges[i].face;
    }
    i = j;
  }
  return nb;
}

Eigen::Vector3d point_at(const TriangleMesh& m, const SurfacePoint& s) {
  const double b0 = 1 - s.b1 - s.b2;
  return b0 * m.vertices.col(m.faces(0, s.face)) + s.b1 * m.vertices.col(m.faces(1, s.face)) + s.b2 * m.vertices.col(m.faces(2, s.face));
}

Eigen::Vector3d blended_corner_normal(const TriangleMesh& m, const SurfacePoint& s) {
  const double b0 = 1 - s.b1 - s.b2;
  return b0 * m.corner_normals.col(3 * s.face) + s.b1 * m.corner_normals.col(3 * s.face + 1) + s.b2 * m.corner_normals.col(3 * s.face + 2);
}

Eigen::Vector3d normal_at(const TriangleMesh& m, const SurfacePoint& s) {
  const Eigen::Vector3d flat = face_cross(m, s.face).normalized();
  if (!m.smooth()) return flat;
  const Eigen::Vector3d n = blended_corner_normal(m, s);
  const double len = n.norm();
  if (!(len > 1e-12)) return flat;  // opposed corner normals: no interpolated direction
  return n.dot(flat) >= 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d(-n / len);
}

AreaSampler::AreaSampler(const TriangleMesh& m, const std::vector<bool>& excluded) : cdf_(std::size_t(m.faces.cols())) {
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    if (excluded.empty() || !excluded[std::size_t(f)]) total_ += 0.5 * face_cross(m, f).norm();
    cdf_[std::size_t(f)] = total_;
  }
}

SurfacePoint AreaSampler::draw(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> U(0, 1);
  SurfacePoint s;
  // The first face whose cumulative area exceeds the draw: excluded faces (zero width) never are.
  s.face = Eigen::Index(std::upper_bound(cdf_.begin(), cdf_.end(), U(rng) * total_) - cdf_.begin());
  if (s.face >= Eigen::Index(cdf_.size())) s.face = Eigen::Index(cdf_.size()) - 1;
  s.b1 = U(rng), s.b2 = U(rng);
  if (s.b1 + s.b2 > 1) s.b1 = 1 - s.b1, s.b2 = 1 - s.b2;  // fold the square onto the triangle
  return s;
}

bool is_closed(const TriangleMesh& mesh) {
  const std::vector<EdgeUse> edges = sorted_edges(mesh);
  if (edges.empty()) return false;
  for (std::size_t i = 0; i < edges.size(); i += 2)
    if (i + 1 >= edges.size() || edges[i].key != edges[i + 1].key || (i + 2 < edges.size() && edges[i + 2].key == edges[i].key)) return false;
  return true;
}

double tessellation_deviation(const TriangleMesh& mesh) {
  if (!mesh.smooth()) return 0;
  std::vector<double> dev(static_cast<std::size_t>(mesh.faces.cols()));
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    double worst = 0;
    for (int s = 0; s < 3; ++s) {
      const int t = (s + 1) % 3;
      const double len = (mesh.vertices.col(mesh.faces(t, f)) - mesh.vertices.col(mesh.faces(s, f))).norm();
      const Eigen::Vector3d na = mesh.corner_normals.col(3 * f + s), nb = mesh.corner_normals.col(3 * f + t);
      const double phi = std::atan2(na.cross(nb).norm(), na.dot(nb));
      worst = std::max(worst, len * phi / 8);
    }
    dev[std::size_t(f)] = worst;
  }
  if (dev.empty()) return 0;
  const auto k = dev.begin() + std::ptrdiff_t(0.9 * double(dev.size() - 1));
  std::nth_element(dev.begin(), k, dev.end());
  return *k;
}

double surface_area(const TriangleMesh& mesh) {
  double a = 0;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) a += 0.5 * face_cross(mesh, f).norm();
  return a;
}

SurfaceSamples spread_samples(const TriangleMesh& mesh, std::size_t count, std::vector<Eigen::Index>* face_of_sample) {
  SurfaceSamples s;
  const double total = surface_area(mesh);
  if (face_of_sample) face_of_sample->clear();
  if (!(total > 0) || count == 0) return s;
  const double step = total / double(count);
  std::vector<Eigen::Vector3d> points, normals;
  std::vector<Eigen::Index> faces;
  // The plastic-number lattice (Roberts' R2 sequence), folded into the triangle.
  const double g = 1.32471795724474602596, a1 = 1 / g, a2 = 1 / (g * g);
  double acc = 0, next = step / 2;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3d cross = face_cross(mesh, f);
    acc += 0.5 * cross.norm();
    const Eigen::Vector3d n = cross.normalized(), p0 = mesh.vertices.col(mesh.faces(0, f)), p1 = mesh.vertices.col(mesh.faces(1, f)),
                          p2 = mesh.vertices.col(mesh.faces(2, f));
    for (int j = 0; acc > next; ++j, next += step) {
      double u = std::fmod(0.5 + a1 * (j + 1), 1.0), v = std::fmod(0.5 + a2 * (j + 1), 1.0);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      points.push_back(p0 + u * (p1 - p0) + v * (p2 - p0)), normals.push_back(n), faces.push_back(f);
    }
  }
  const auto m = Eigen::Index(points.size());
  s.points.resize(3, m), s.normals.resize(3, m), s.areas.setConstant(m, total / double(m));
  for (Eigen::Index i = 0; i < m; ++i) s.points.col(i) = points[std::size_t(i)], s.normals.col(i) = normals[std::size_t(i)];
  if (face_of_sample) *face_of_sample = std::move(faces);
  return s;
}

}  // namespace reuleaux
