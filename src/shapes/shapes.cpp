#include <reuleaux/shapes/shapes.hpp>

#include "tessellate.hpp"

#include <reuleaux/geometry/mesh.hpp>

#include <cmath>
#include <functional>
#include <tuple>
#include <random>
#include <map>
#include <stdexcept>

namespace reuleaux::shapes {
namespace detail {

void add_patch(TriangleMesh& m, const Param& f, double u0, double u1, int nu, double v0, double v1, int nv, bool periodic_v, bool flip) {
  const int cols = periodic_v ? nv : nv + 1;
  const Eigen::Index base = m.vertices.cols();
  Eigen::Matrix3Xd verts(3, (nu + 1) * cols), normals(3, (nu + 1) * cols);
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j < cols; ++j) {
      const double u = u0 + (u1 - u0) * i / nu, v = v0 + (v1 - v0) * j / nv;
      const double hu = 1e-6 * std::max(1.0, std::abs(u1 - u0)), hv = 1e-6 * std::max(1.0, std::abs(v1 - v0));
      const Vec3 fu = (f(u + hu, v) - f(u - hu, v)) / (2 * hu), fv = (f(u, v + hv) - f(u, v - hv)) / (2 * hv);
      Vec3 n = fu.cross(fv);
      if (n.norm() < 1e-12) {  // a pole of the parametrisation: step inside the patch
        const double us = u + (i == 0 ? 1e-4 : -1e-4) * (u1 - u0);
        const Vec3 gu = (f(us + hu, v) - f(us - hu, v)) / (2 * hu), gv = (f(us, v + hv) - f(us, v - hv)) / (2 * hv);
        n = gu.cross(gv);
      }
      verts.col(i * cols + j) = f(u, v);
      normals.col(i * cols + j) = (flip ? -1.0 : 1.0) * n.normalized();
    }
  const Eigen::Index nf0 = m.faces.cols();
  m.vertices.conservativeResize(3, base + verts.cols());
  m.vertices.rightCols(verts.cols()) = verts;
  std::vector<Eigen::Vector3i> faces;
  std::vector<int> corner_vertex;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int jn = periodic_v ? (j + 1) % nv : j + 1;
      const int a = i * cols + j, b = (i + 1) * cols + j, c = (i + 1) * cols + jn, d = i * cols + jn;
      for (const Eigen::Vector3i& t : {Eigen::Vector3i(a, b, c), Eigen::Vector3i(a, c, d)}) {
        const Vec3 pa = verts.col(t(0)), pb = verts.col(t(1)), pc = verts.col(t(2));
        if ((pb - pa).cross(pc - pa).norm() <= 1e-14 * (1 + pa.norm())) continue;  // pole triangles
        faces.push_back(flip ? Eigen::Vector3i(t(0), t(2), t(1)) : t);
      }
    }
  m.faces.conservativeResize(3, nf0 + Eigen::Index(faces.size()));
  m.corner_normals.conservativeResize(3, 3 * m.faces.cols());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Eigen::Index f = nf0 + Eigen::Index(k);
    for (int c = 0; c < 3; ++c) {
      m.faces(c, f) = int(base) + faces[k](c);
      m.corner_normals.col(3 * f + c) = normals.col(faces[k](c));
    }
  }
}

int segs(double turns, const Resolution& r) { return std::max(3, int(std::ceil(turns * r.segments_per_turn))); }
int segl(double length, const Resolution& r) { return std::max(2, int(std::ceil(length * r.segments_per_unit))); }

Vec3 cyl(double r, double phi, double z) { return {r * std::cos(phi), r * std::sin(phi), z}; }

void wind_away_from_origin(TriangleMesh& m) {
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const Vec3 a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)), c = m.vertices.col(m.faces(2, f));
    if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(m.faces(1, f), m.faces(2, f));
  }
}

void add_disk(TriangleMesh& m, double r, double z, bool up, const Resolution& res) {
  add_patch(
      m, [z](double rho, double phi) { return cyl(rho, phi, z); }, 0, r, segl(r, res), 0, 2 * M_PI, segs(1, res), true, !up);
}

/// A closed non-circular profile (a rounded triangle-ish curve) at parameter t ∈ [0, 2π).
Vec3 profile(double t) {
  const double r = 1 + 0.25 * std::cos(3 * t) + 0.1 * std::sin(2 * t);
  return {r * std::cos(t), r * std::sin(t), 0};
}

}  // namespace detail

namespace {

using namespace detail;

Truth revolute_z(double size) {
  Truth t;
  t.pair = LowerPair::revolute;
  t.size = size;
  return t;
}

double bbox_diag(const TriangleMesh& m) { return (m.vertices.rowwise().maxCoeff() - m.vertices.rowwise().minCoeff()).norm(); }

Shape build(const std::string& name, const Resolution& res) {
  Shape s;
  s.name = name;
  TriangleMesh& m = s.mesh;
  Truth& t = s.truth;
  const double tau = 2 * M_PI;
  if (name == "plane") {
    add_patch(
        m, [](double x, double y) { return Vec3(x, y, 0); }, -1, 1, segl(2, res), -1, 1, segl(2, res), false);
    t.pair = LowerPair::planar;
  } else if (name == "sphere") {
    add_patch(
        m, [](double th, double ph) { return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)); }, 0, M_PI, segs(0.5, res),
        0, tau, segs(1, res), true);
    t.pair = LowerPair::spherical, t.radius = 1;
  } else if (name == "spherical_cap") {
    add_patch(
        m, [](double th, double ph) { return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)); }, 0, M_PI / 3,
        segs(1.0 / 6, res), 0, tau, segs(1, res), true);
    t.pair = LowerPair::spherical, t.radius = 1;
  } else if (name == "tube") {
    add_patch(
        m, [](double z, double ph) { return cyl(1, ph, z); }, -1.5, 1.5, segl(3, res), 0, tau, segs(1, res), true);
    t.pair = LowerPair::cylindrical, t.radius = 1;
  } else if (name == "tube_patch") {
    add_patch(
        m, [](double z, double ph) { return cyl(1, ph, z); }, -1, 1, segl(2, res), 0, tau / 3, segs(1.0 / 3, res), false);
    t.pair = LowerPair::cylindrical, t.radius = 1;
  } else if (name == "capped_cylinder") {
    add_patch(
        m, [](double z, double ph) { return cyl(1, ph, z); }, -1, 1, segl(2, res), 0, tau, segs(1, res), true);
    add_disk(m, 1, 1, true, res);
    add_disk(m, 1, -1, false, res);
    t = revolute_z(0);
  } else if (name == "cone") {
    // Apex at z = 1.5, base radius 1 at z = 0.
    add_patch(
        m, [](double s_, double ph) { return cyl(s_, ph, 1.5 * (1 - s_)); }, 0, 1, segl(1.8, res), 0, tau, segs(1, res), true);
    add_disk(m, 1, 0, false, res);
    t = revolute_z(0);
  } else if (name == "torus") {
    add_patch(
        m, [](double a, double ph) { return cyl(2 + 0.6 * std::cos(a), ph, 0.6 * std::sin(a)); }, 0, tau, segs(1, res), 0, tau, segs(1, res), true,
        true);
    t = revolute_z(0);
  } else if (name == "revolution") {
    // A vase: r(z) = 1 + 0.3 sin(2z) + 0.15 z, open at both ends.
    add_patch(
        m, [](double z, double ph) { return cyl(1 + 0.3 * std::sin(2 * z) + 0.15 * z, ph, z); }, -1.5, 1.5, segl(4, res), 0, tau, segs(1, res), true);
    t = revolute_z(0);
  } else if (name == "extrusion") {
    add_patch(
        m,
        [](double z, double a) {
          Vec3 p = profile(a);
          p.z() = z;
          return p;
        },
        -1.5, 1.5, segl(3, res), 0, tau, segs(1.5, res), true);
    t.pair = LowerPair::prismatic;
  } else if (name == "capped_extrusion") {
    add_patch(
        m,
        [](double z, double a) {
          Vec3 p = profile(a);
          p.z() = z;
          return p;
        },
        -1.5, 1.5, segl(3, res), 0, tau, segs(1.5, res), true);
    for (double z : {-1.5, 1.5})
      add_patch(
          m,
          [z](double rho, double a) {
            Vec3 p = rho * profile(a);
            p.z() = z;
            return p;
          },
          0, 1, segl(1, res), 0, tau, segs(1.5, res), true, z < 0);
    t.pair = LowerPair::none;
  } else if (name == "helicoid") {
    const double h = 0.25;  // advance per radian
    add_patch(
        m, [h](double r, double a) { return cyl(r, a, h * a); }, 0.3, 1.2, segl(1, res), 0, 2 * tau, segs(2, res), false);
    t.pair = LowerPair::helical, t.pitch = h * tau;
  } else if (name == "spring") {
    // A tube of radius 0.2 around the helix (cos a, sin a, 0.1 a), 2.5 turns.
    const double h = 0.1, rt = 0.2;
    add_patch(
        m,
        [h, rt](double a, double b) {
          const Vec3 c = cyl(1, a, h * a);
          const Vec3 T = Vec3(-std::sin(a), std::cos(a), h).normalized();
          const Vec3 N(-std::cos(a), -std::sin(a), 0);
          const Vec3 B = T.cross(N);
          return Vec3(c + rt * (std::cos(b) * N + std::sin(b) * B));
        },
        0, 2.5 * tau, segs(2.5, res), 0, tau, segs(0.5, res), true, true);
    t.pair = LowerPair::helical, t.pitch = h * tau;
  } else if (name == "thread") {
    // A 60° V-thread band of pitch 0.3 on radius 1: the flanks rise 0.15·tan 60° over half a
    // pitch, with crest and root rounded over 10 % of the pitch so that normals are defined.
    const double P = 0.3, depth = 0.5 * P * std::tan(M_PI / 3) * 0.8;
    add_patch(
        m,
        [P, depth](double z, double ph) {
          const double phase = z / P - ph / (2 * M_PI);
          const double x = phase - std::floor(phase);    // 0..1 over a pitch
          const double tri = 1 - 2 * std::abs(x - 0.5);  // 0 at the root, 1 at the crest
          const double r0 = 0.1;                         // rounding, as a share of the wave
          // C¹ parabolic blends at root and crest.
          double sm = tri;
          if (tri < r0) sm = r0 / 2 + tri * tri / (2 * r0);
          if (tri > 1 - r0) sm = 1 - r0 / 2 - (1 - tri) * (1 - tri) / (2 * r0);
          return cyl(1 + depth * sm, ph, z);
        },
        -0.75, 0.75, segl(1.5, res) * 8, 0, tau, segs(1, res), true);
    t.pair = LowerPair::helical, t.pitch = P;
  } else if (name == "twisted_extrusion") {
    const double k = 0.6;  // radians of twist per unit length → pitch 2π/k
    add_patch(
        m,
        [k](double z, double a) {
          const Vec3 p = profile(a);
          const double c = std::cos(k * z), s_ = std::sin(k * z);
          return Vec3(c * p.x() - s_ * p.y(), s_ * p.x() + c * p.y(), z);
        },
        -1.5, 1.5, segl(3, res) * 2, 0, tau, segs(1.5, res), true);
    t.pair = LowerPair::helical, t.pitch = tau / k;
  } else if (name == "box") {
    // Six faces of a 2 × 1.4 × 1 box.
    const Vec3 h(1, 0.7, 0.5);
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {-1, 1}) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        add_patch(
            m,
            [=](double x, double y) {
              Vec3 p;
              p(axis) = sign * h(axis), p(a1) = x, p(a2) = y;
              return p;
            },
            -h(a1), h(a1), segl(2 * h(a1), res), -h(a2), h(a2), segl(2 * h(a2), res), false, sign < 0);
      }
    t.pair = LowerPair::none;
  } else if (name == "ellipsoid") {
    add_patch(
        m, [](double th, double ph) { return Vec3(1.2 * std::sin(th) * std::cos(ph), 0.8 * std::sin(th) * std::sin(ph), 0.5 * std::cos(th)); }, 0,
        M_PI, segs(0.5, res), 0, tau, segs(1, res), true);
    t.pair = LowerPair::none;
  } else {
    throw std::invalid_argument("unknown shape '" + name + "'");
  }
  t.size = bbox_diag(m);
  return s;
}

}  // namespace

const std::vector<std::string>& names() {
  static const std::vector<std::string> all = {"plane",  "sphere", "spherical_cap",     "tube",      "tube_patch",       "capped_cylinder",
                                               "cone",   "torus",  "revolution",        "extrusion", "capped_extrusion", "helicoid",
                                               "spring", "thread", "twisted_extrusion", "box",       "ellipsoid"};
  return all;
}

Shape make(const std::string& name, const Resolution& res) { return build(name, res); }

Shape tetrahedron() {
  Shape s;
  s.name = "tetrahedron";
  TriangleMesh& m = s.mesh;
  m.vertices.resize(3, 4);
  m.vertices << 1, 1, -1, -1, 1, -1, 1, -1, 1, -1, -1, 1;
  m.faces.resize(3, 4);
  m.faces << 0, 0, 0, 1, 1, 2, 3, 3, 2, 3, 1, 2;
  wind_away_from_origin(m);  // the centroid is the origin
  compute_face_normals(m);
  s.truth.size = bbox_diag(m);
  return s;
}

Shape hex_bolt(int n) {
  if (n < 6 || n % 6) throw std::invalid_argument("hex_bolt: segments must be a positive multiple of 6");
  // Four rings at the same n angles (which include the hexagon's corners), joined by bands, with
  // fans closing the top and bottom.
  std::vector<Vec3> v;
  auto ring = [&](double z, const std::function<double(double)>& radius) {
    const int first = int(v.size());
    for (int j = 0; j < n; ++j) {
      const double a = 2 * M_PI * j / n;
      v.push_back({radius(a) * std::cos(a), radius(a) * std::sin(a), z});
    }
    return first;
  };
  const auto hexagon = [](double a) { return std::cos(M_PI / 6) / std::cos(std::fmod(a, M_PI / 3) - M_PI / 6); };
  const auto round = [](double) { return 0.5; };
  const int top = ring(0.6, hexagon), head_bottom = ring(0.0, hexagon), shank_top = ring(0.0, round), shank_bottom = ring(-2.0, round);
  const int top_centre = int(v.size());
  v.push_back({0, 0, 0.6});
  const int bottom_centre = int(v.size());
  v.push_back({0, 0, -2.0});
  std::vector<Eigen::Vector3i> f;
  auto band = [&](int upper, int lower) {  // from an upper (or outer) ring to the next, wound outward
    for (int j = 0; j < n; ++j) {
      const int j1 = (j + 1) % n;
      f.push_back({upper + j, lower + j, lower + j1});
      f.push_back({upper + j, lower + j1, upper + j1});
    }
  };
  band(top, head_bottom);
  band(head_bottom, shank_top);  // the head's underside, an annulus facing down
  band(shank_top, shank_bottom);
  for (int j = 0; j < n; ++j) {
    f.push_back({top_centre, top + j, top + (j + 1) % n});
    f.push_back({bottom_centre, shank_bottom + (j + 1) % n, shank_bottom + j});
  }
  Shape s;
  s.name = "hex_bolt";
  s.mesh.vertices.resize(3, Eigen::Index(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) s.mesh.vertices.col(Eigen::Index(i)) = v[i];
  s.mesh.faces.resize(3, Eigen::Index(f.size()));
  for (std::size_t i = 0; i < f.size(); ++i) s.mesh.faces.col(Eigen::Index(i)) = f[i];
  compute_crease_normals(s.mesh);
  s.truth.size = bbox_diag(s.mesh);
  return s;
}

Shape blob(std::uint64_t seed) {
  TriangleMesh m = icosahedron(1);
  // Each subdivision splits a face into four at its edges' midpoints, pushed out to the sphere.
  for (int level = 0; level < 4; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    std::vector<Vec3> v(std::size_t(m.vertices.cols()));
    for (Eigen::Index i = 0; i < m.vertices.cols(); ++i) v[std::size_t(i)] = m.vertices.col(i);
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, fresh] = midpoint.emplace(key, int(v.size()));
      if (fresh) v.push_back((v[std::size_t(a)] + v[std::size_t(b)]).normalized());
      return it->second;
    };
    Eigen::Matrix3Xi faces(3, 4 * m.faces.cols());
    for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
      const int a = m.faces(0, f), b = m.faces(1, f), c = m.faces(2, f), ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      faces.col(4 * f) << a, ab, ca;
      faces.col(4 * f + 1) << ab, b, bc;
      faces.col(4 * f + 2) << ca, bc, c;
      faces.col(4 * f + 3) << ab, bc, ca;
    }
    m.faces = faces;
    m.vertices.resize(3, Eigen::Index(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) m.vertices.col(Eigen::Index(i)) = v[i];
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<std::tuple<Vec3, double, double>> bumps;
  for (int k = 0; k < 6; ++k) bumps.emplace_back(Vec3(N(rng), N(rng), N(rng)).normalized(), 0.15 + 0.25 * U(rng), 0.3 + 0.3 * U(rng));
  for (Eigen::Index i = 0; i < m.vertices.cols(); ++i) {
    const Vec3 u = m.vertices.col(i);
    double r = 1;
    for (const auto& [c, h, w] : bumps) r += h * std::exp(-std::pow(std::acos(std::clamp(u.dot(c), -1.0, 1.0)) / w, 2) / 2);
    m.vertices.col(i) = r * u;
  }
  wind_away_from_origin(m);  // the blob is star-shaped about the origin
  compute_crease_normals(m);
  Shape s;
  s.name = "blob";
  s.mesh = m;
  s.truth.size = bbox_diag(m);
  return s;
}

Shape place(const Shape& s, const SE3<double>& g, double scale) {
  Shape out = s;
  out.mesh.vertices = (g.R * (scale * s.mesh.vertices)).colwise() + g.t;
  out.mesh.corner_normals = g.R * s.mesh.corner_normals;
  Truth& t = out.truth;
  const Truth& o = s.truth;
  t.axis_point = g * (scale * o.axis_point);
  t.axis_direction = g.R * o.axis_direction;
  t.pitch = o.pitch * scale;
  t.direction = g.R * o.direction;
  t.center = g * (scale * o.center);
  t.radius = o.radius * scale;
  t.normal = g.R * o.normal;
  t.point = g * (scale * o.point);
  t.size = o.size * scale;
  return out;
}

SurfaceSamples sample(const Shape& s, std::size_t count, double noise, std::mt19937_64& rng, std::vector<Eigen::Index>* faces) {
  const AreaSampler sampler(s.mesh);
  std::normal_distribution<double> N(0, 1);
  if (faces) faces->clear();
  SurfaceSamples out;
  out.points.resize(3, Eigen::Index(count));
  out.normals.resize(3, Eigen::Index(count));
  out.areas = Eigen::VectorXd::Constant(Eigen::Index(count), sampler.area() / double(count));
  for (std::size_t i = 0; i < count; ++i) {
    const SurfacePoint p = sampler.draw(rng);
    out.points.col(Eigen::Index(i)) = point_at(s.mesh, p) + noise * Vec3(N(rng), N(rng), N(rng));
    out.normals.col(Eigen::Index(i)) = normal_at(s.mesh, p);
    if (faces) faces->push_back(p.face);
  }
  return out;
}

Errors compare(const Truth& t, const Symmetry& s) {
  Errors e;
  e.class_ok = t.pair == s.pair;
  if (!e.class_ok) return e;
  // A field the truth does not know (NaN, as in a label that names only the axis) is not compared.
  auto known = [](const Vec3& v) { return v.allFinite(); };
  auto angle = [&](const Vec3& a, const Vec3& b) { return known(a) ? std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * 180 / M_PI : 0.0; };
  auto line_offset = [&](const Vec3& p0, const Vec3& d, const Vec3& q) {
    if (!known(p0) || !known(d)) return 0.0;
    const Vec3 r = q - p0;
    return (r - r.dot(d) * d).norm();
  };
  auto relative = [](double found, double truth) { return std::isfinite(truth) ? std::abs(found - truth) / std::abs(truth) : 0.0; };
  switch (t.pair) {
    case LowerPair::revolute:
    case LowerPair::helical:
    case LowerPair::cylindrical:
      e.axis_deg = angle(t.axis_direction, s.axis_direction);
      e.offset = line_offset(t.axis_point, t.axis_direction.normalized(), s.axis_point) / t.size;
      // The sign of the pitch does not depend on the direction of the axis.
      if (t.pair == LowerPair::helical) e.pitch = relative(s.pitch, t.pitch);
      if (t.pair == LowerPair::cylindrical) e.radius = relative(s.radius, t.radius);
      break;
    case LowerPair::prismatic: e.axis_deg = angle(t.direction, s.direction); break;
    case LowerPair::spherical:
      e.offset = known(t.center) ? (t.center - s.center).norm() / t.size : 0.0;
      e.radius = relative(s.radius, t.radius);
      break;
    case LowerPair::planar:
      e.axis_deg = angle(t.normal, s.normal);
      e.offset = known(t.point) && known(t.normal) ? std::abs((s.point - t.point).dot(t.normal.normalized())) / t.size : 0.0;
      break;
    default: break;
  }
  return e;
}

}  // namespace reuleaux::shapes
