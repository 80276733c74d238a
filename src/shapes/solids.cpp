// Closed solids with a known finite symmetry group (shapes.hpp): prisms, antiprisms, a box, the
// icosahedron, a gear and a spoked rim, each built from its corners so that its group is exact.
#include <reuleaux/shapes/shapes.hpp>
#include <reuleaux/geometry/mesh.hpp>

#include "tessellate.hpp"

#include <cmath>
#include <stdexcept>

namespace reuleaux::shapes {
namespace {

struct MeshBuilder {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  int vertex(const Eigen::Vector3d& p) { return v.push_back(p), int(v.size()) - 1; }
  void triangle(int a, int b, int c) { f.emplace_back(a, b, c); }
  TriangleMesh mesh() const {
    TriangleMesh m;
    m.vertices.resize(3, Eigen::Index(v.size()));
    m.faces.resize(3, Eigen::Index(f.size()));
    for (std::size_t i = 0; i < v.size(); ++i) m.vertices.col(Eigen::Index(i)) = v[i];
    for (std::size_t i = 0; i < f.size(); ++i) m.faces.col(Eigen::Index(i)) = f[i];
    detail::wind_away_from_origin(m);  // each solid here is star-shaped about the origin
    compute_face_normals(m);
    return m;
  }
};

}  // namespace

std::vector<Eigen::Vector2d> regular_polygon(int n, double r) {
  std::vector<Eigen::Vector2d> p;
  for (int k = 0; k < n; ++k) p.emplace_back(r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n));
  return p;
}

TriangleMesh extruded(const std::vector<Eigen::Vector2d>& profile, double height, int layers, double twist) {
  if (profile.size() < 3 || layers < 1) throw std::invalid_argument("extruded: a profile of three corners or more, one layer or more");
  MeshBuilder b;
  const int n = int(profile.size());
  std::vector<std::vector<int>> ring(std::size_t(layers + 1));
  for (int l = 0; l <= layers; ++l) {
    const double z = -height / 2 + height * l / layers, turn = twist * l / layers, c = std::cos(turn), s = std::sin(turn);
    for (const Eigen::Vector2d& q : profile) ring[std::size_t(l)].push_back(b.vertex({c * q.x() - s * q.y(), s * q.x() + c * q.y(), z}));
  }
  for (int l = 0; l < layers; ++l)
    for (int k = 0; k < n; ++k) {
      const int a = ring[std::size_t(l)][std::size_t(k)], d = ring[std::size_t(l)][std::size_t((k + 1) % n)];
      const int e = ring[std::size_t(l + 1)][std::size_t(k)], g = ring[std::size_t(l + 1)][std::size_t((k + 1) % n)];
      b.triangle(a, d, g), b.triangle(a, g, e);
    }
  for (const int l : {0, layers}) {  // caps: fans about the axis
    const int centre = b.vertex({0, 0, l == 0 ? -height / 2 : height / 2});
    for (int k = 0; k < n; ++k) b.triangle(centre, ring[std::size_t(l)][std::size_t(k)], ring[std::size_t(l)][std::size_t((k + 1) % n)]);
  }
  return b.mesh();
}

TriangleMesh antiprism(int n, double radius, double height) {
  MeshBuilder b;
  std::vector<int> lo, hi;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n, t = a + M_PI / n;
    lo.push_back(b.vertex({radius * std::cos(a), radius * std::sin(a), -height / 2}));
    hi.push_back(b.vertex({radius * std::cos(t), radius * std::sin(t), height / 2}));
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    b.triangle(lo[std::size_t(k)], lo[std::size_t(k1)], hi[std::size_t(k)]);
    b.triangle(hi[std::size_t(k)], lo[std::size_t(k1)], hi[std::size_t(k1)]);
  }
  const int c0 = b.vertex({0, 0, -height / 2}), c1 = b.vertex({0, 0, height / 2});
  for (int k = 0; k < n; ++k) {
    b.triangle(c0, lo[std::size_t(k)], lo[std::size_t((k + 1) % n)]);
    b.triangle(c1, hi[std::size_t(k)], hi[std::size_t((k + 1) % n)]);
  }
  return b.mesh();
}

TriangleMesh box(double x, double y, double z) { return extruded({{x / 2, -y / 2}, {x / 2, y / 2}, {-x / 2, y / 2}, {-x / 2, -y / 2}}, z); }

TriangleMesh icosahedron(double radius) {
  const double phi = (1 + std::sqrt(5.0)) / 2, s = radius / std::sqrt(1 + phi * phi);
  MeshBuilder b;
  for (const double i : {-1.0, 1.0})
    for (const double j : {-phi, phi}) {
      b.vertex(s * Eigen::Vector3d(0, i, j)), b.vertex(s * Eigen::Vector3d(i, j, 0)), b.vertex(s * Eigen::Vector3d(j, 0, i));
    }
  // Faces: the triples of corners at the edge length 2 s from one another.
  const int n = int(b.v.size());
  auto edge = [&](int p, int q) { return std::abs((b.v[std::size_t(p)] - b.v[std::size_t(q)]).norm() - 2 * s) < 1e-9 * radius; };
  for (int p = 0; p < n; ++p)
    for (int q = p + 1; q < n; ++q)
      for (int r = q + 1; r < n; ++r)
        if (edge(p, q) && edge(q, r) && edge(p, r)) b.triangle(p, q, r);
  return b.mesh();
}

std::vector<Eigen::Vector2d> gear_profile(int teeth, double outer, double inner) {
  std::vector<Eigen::Vector2d> p;
  const double pitch = 2 * M_PI / teeth;
  for (int k = 0; k < teeth; ++k) {  // per tooth: root, flank up, tip, flank down (a quarter pitch each)
    const double a = k * pitch;
    for (const auto& [r, da] : {std::pair{inner, -0.375}, {outer, -0.125}, {outer, 0.125}, {inner, 0.375}})
      p.emplace_back(r * std::cos(a + da * pitch), r * std::sin(a + da * pitch));
  }
  return p;
}

TriangleMesh gear(int teeth, double outer, double inner, double height) { return extruded(gear_profile(teeth, outer, inner), height); }

TriangleMesh merged(const std::vector<TriangleMesh>& parts) {
  TriangleMesh m;
  Eigen::Index nv = 0, nf = 0;
  for (const auto& p : parts) nv += p.vertices.cols(), nf += p.faces.cols();
  m.vertices.resize(3, nv), m.faces.resize(3, nf);
  Eigen::Index v = 0, f = 0;
  for (const auto& p : parts) {
    m.vertices.middleCols(v, p.vertices.cols()) = p.vertices;
    m.faces.middleCols(f, p.faces.cols()) = p.faces.array() + int(v);
    v += p.vertices.cols(), f += p.faces.cols();
  }
  compute_face_normals(m);
  return m;
}

TriangleMesh moved(const TriangleMesh& m, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  TriangleMesh out = m;
  out.vertices = (R * m.vertices).colwise() + t;
  if (out.corner_normals.size()) out.corner_normals = R * m.corner_normals;
  compute_face_normals(out);
  return out;
}

TriangleMesh spoked_rim(int spokes) {
  if (spokes < 2) throw std::invalid_argument("spoked_rim: two spokes or more");
  // The ring's two walls and the hub are 96- and 24-gons: their groups contain D_spokes for every
  // spoke count that divides 24, so the spokes alone decide the group.
  std::vector<TriangleMesh> parts = {extruded(regular_polygon(96, 1.0), 0.3), extruded(regular_polygon(96, 0.9), 0.3),
                                     extruded(regular_polygon(24, 0.2), 0.4)};
  for (int k = 0; k < spokes; ++k) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(2 * M_PI * k / spokes, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    parts.push_back(moved(box(0.72, 0.08, 0.08), R, R * Eigen::Vector3d(0.55, 0, 0)));
  }
  return merged(parts);
}

}  // namespace reuleaux::shapes
