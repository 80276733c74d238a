// Composite parts with ground-truth pieces, for the segmentation's tests and evaluation.
#include <reuleaux/shapes/shapes.hpp>

#include "tessellate.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace reuleaux::shapes {
namespace {

using namespace detail;

double bbox_diagonal(const TriangleMesh& m) { return (m.vertices.rowwise().maxCoeff() - m.vertices.rowwise().minCoeff()).norm(); }

struct Builder {
  Composite c;
  const Resolution& res;
  int around() const { return std::max(6, res.segments_per_turn / 6 * 6); }  // a multiple of 6: hexagon corners on the grid

  void add(const Param& f, double u0, double u1, int nu, double v0, double v1, int nv, bool periodic, PatchTruth t, bool flip = false) {
    add_patch(c.mesh, f, u0, u1, nu, v0, v1, nv, periodic, flip);
    c.face_piece.resize(std::size_t(c.mesh.faces.cols()), int(c.pieces.size()));
    c.pieces.push_back(std::move(t));
  }

  /// A straight piece of a profile (r, z), revolved about z: a plane (annulus or disk), a
  /// cylinder or a cone.
  void revolve_line(const std::string& name, double r0, double z0, double r1, double z1) {
    PatchTruth t;
    t.name = name;
    if (std::abs(r1 - r0) < 1e-12) {
      t.surface = SurfaceType::cylinder, t.truth.pair = LowerPair::cylindrical, t.truth.radius = r0;
    } else if (std::abs(z1 - z0) < 1e-12) {
      t.surface = SurfaceType::plane, t.truth.pair = LowerPair::planar, t.truth.point = Vec3(0, 0, z0);
    } else {
      t.surface = SurfaceType::cone, t.truth.pair = LowerPair::revolute, t.half_angle = std::atan(std::abs((r1 - r0) / (z1 - z0)));
    }
    const double len = std::hypot(r1 - r0, z1 - z0);
    add([=](double s, double ph) { return cyl(r0 + s * (r1 - r0), ph, z0 + s * (z1 - z0)); }, 0, 1,
        std::max(2, int(std::ceil(len * res.segments_per_unit))), 0, 2 * M_PI, around(), true, t);
  }

  /// An arc of the profile (centre (rc, zc), radius ρ, angles a0 → a1 from the +r direction),
  /// revolved about z: a piece of a torus.
  void revolve_arc(const std::string& name, double rc, double zc, double rho, double a0, double a1) {
    PatchTruth t;
    t.name = name;
    t.surface = SurfaceType::torus, t.truth.pair = LowerPair::revolute, t.minor_radius = rho;
    add([=](double a, double ph) { return cyl(rc + rho * std::cos(a), ph, zc + rho * std::sin(a)); }, a0, a1,
        std::max(4, int(std::ceil(std::abs(a1 - a0) / (2 * M_PI) * res.segments_per_turn))), 0, 2 * M_PI, around(), true, t);
  }

  /// The distance from the z axis to a regular n-gon of circumradius R (corners at multiples of
  /// 2π/n) along the ray at angle φ.
  static double polygon(double R, int n, double phi) {
    const double a = 2 * M_PI / n;
    const double sector = std::fmod(std::fmod(phi, a) + a, a);
    return R * std::cos(a / 2) / std::cos(sector - a / 2);
  }
  static double hexagon(double R, double phi) { return polygon(R, 6, phi); }

  /// The flat ring z = const between two n-gons of circumradii R > r (a disk when r = 0).
  void polygon_ring(const std::string& name, double R, double r, int n, double z) {
    PatchTruth t;
    t.name = name;
    t.surface = SurfaceType::plane, t.truth.pair = LowerPair::planar, t.truth.point = Vec3(0, 0, z);
    add(
        [=](double s, double ph) {
          const double ri = polygon(r, n, ph), ro = polygon(R, n, ph);
          return cyl(ri + s * (ro - ri), ph, z);
        },
        0, 1, std::max(2, int(std::ceil((R - r) * res.segments_per_unit))), 0, 2 * M_PI, around(), true, t);
  }

  /// The side planes of an n-gonal prism z0 … z1 on the revolved pieces' angles.
  void polygon_sides(const std::string& name, double R, int n, double z0, double z1) {
    const int per_side = around() / n;
    for (int k = 0; k < n; ++k) {
      const double p0 = k * 2 * M_PI / n, p1 = (k + 1) * 2 * M_PI / n, mid = (p0 + p1) / 2;
      PatchTruth t;
      t.name = name + " " + std::to_string(k + 1);
      t.surface = SurfaceType::plane, t.truth.pair = LowerPair::planar;
      t.truth.normal = Vec3(std::cos(mid), std::sin(mid), 0);
      t.truth.point = R * std::cos(M_PI / n) * t.truth.normal;
      add([=](double z, double ph) { return cyl(polygon(R, n, ph), ph, z); }, z0, z1, std::max(2, int(std::ceil((z1 - z0) * res.segments_per_unit))),
          p0, p1, per_side, false, t);
    }
  }

  /// The six side planes of a hexagonal prism z0 … z1, tessellated on the revolved pieces' angles
  /// so that they weld to the annuli above and below.
  void hex_sides(double R, double z0, double z1) { polygon_sides("hex side", R, 6, z0, z1); }

  /// The flat ring z = const between the hexagon of circumradius R and the circle of radius r
  /// (a disk of the hexagon when r = 0).
  void hex_annulus(const std::string& name, double R, double r, double z) {
    PatchTruth t;
    t.name = name;
    t.surface = SurfaceType::plane, t.truth.pair = LowerPair::planar, t.truth.point = Vec3(0, 0, z);
    add([=](double s, double ph) { return cyl(r + s * (hexagon(R, ph) - r), ph, z); }, 0, 1,
        std::max(2, int(std::ceil((R - r) * res.segments_per_unit))), 0, 2 * M_PI, around(), true, t);
  }

  /// A 60° V-thread between radii r_root and r_root + depth, pitch P (right-handed), `turns`
  /// turns from z = z0: the band (r(t) cos φ, r(t) sin φ, z0 + t + P φ / 2π), t ∈ [0, P], whose
  /// edges meet themselves one turn on. Each flank is one helical piece. The same band is an
  /// external thread or, wound inward (`internal`), a nut's.
  void thread(double r_root, double P, int turns, double z0, bool internal) {
    const double depth = 0.5 * P / std::tan(M_PI / 6);  // flanks at 30° to the radial plane
    const int along = turns * around();
    const int across = std::max(3, res.segments_per_unit / 8);
    for (int side = 0; side < 2; ++side) {
      PatchTruth t;
      t.name = side == 0 ? "lower flank" : "upper flank";
      t.surface = SurfaceType::helical, t.truth.pair = LowerPair::helical, t.truth.pitch = P;
      add(
          [=](double s, double ph) {
            // s ∈ [0, 1] across the flank: root to crest (lower), crest to root (upper).
            const double r = r_root + (side == 0 ? s : 1 - s) * depth;
            return cyl(r, ph, z0 + (side + s) * P / 2 + P * ph / (2 * M_PI));
          },
          0, 1, across, 0, 2 * M_PI * turns, along, false, t, internal);
    }
  }
};

Composite build(const std::string& name, const Resolution& res) {
  Builder b{{}, res};
  b.c.name = name;
  if (name == "stepped_shaft") {
    b.revolve_line("bottom face", 0, 0, 1.5, 0);
    b.revolve_line("large diameter", 1.5, 0, 1.5, 1.8);
    b.revolve_line("chamfer", 1.5, 1.8, 1.3, 2.0);
    b.revolve_line("shoulder", 1.3, 2.0, 0.8, 2.0);
    b.revolve_line("small diameter", 0.8, 2.0, 0.8, 4.0);
    b.revolve_line("end face", 0.8, 4.0, 0, 4.0);
  } else if (name == "hex_bolt") {
    const double R = 1.0, shank = 0.5, P = 0.2;
    b.hex_annulus("head top", R, 0, 0.7);
    b.hex_sides(R, 0, 0.7);
    b.hex_annulus("head underside", R, shank, 0);
    b.revolve_line("shank", shank, 0, shank, -0.8);
    // The thread's crest at the shank's radius, 6 turns below it.
    b.thread(shank - 0.5 * P / std::tan(M_PI / 6), P, 6, -0.8 - 7 * P - 0.05, false);
  } else if (name == "nut") {
    const double R = 1.2, P = 0.24, H = 1.0, r_minor = 0.55;
    b.hex_sides(R, 0, H);
    b.hex_annulus("top face", R, r_minor, H);
    b.hex_annulus("bottom face", R, r_minor, 0);
    b.thread(r_minor, P, 3, 0.02, true);
  } else if (name == "flanged_bushing") {
    b.revolve_line("flange underside", 0.5, 0, 1.2, 0);
    b.revolve_line("flange rim", 1.2, 0, 1.2, 0.3);
    b.revolve_line("flange top", 1.2, 0.3, 0.8, 0.3);
    b.revolve_line("body", 0.8, 0.3, 0.8, 2.0);
    b.revolve_line("end face", 0.8, 2.0, 0.5, 2.0);
    b.revolve_line("bore", 0.5, 2.0, 0.5, 0);
  } else if (name == "box_with_pins") {
    const Vec3 h(1, 0.7, 0.5);
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {-1, 1}) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        PatchTruth t;
        t.name = std::string(sign > 0 ? "+" : "-") + "xyz"[axis] + " face";
        t.surface = SurfaceType::plane, t.truth.pair = LowerPair::planar;
        t.truth.normal = Vec3::Unit(axis), t.truth.point = sign * h(axis) * Vec3::Unit(axis);
        b.add(
            [=](double x, double y) {
              Vec3 p;
              p(axis) = sign * h(axis), p(a1) = x, p(a2) = y;
              return p;
            },
            -h(a1), h(a1), std::max(2, int(std::ceil(2 * h(a1) * res.segments_per_unit))), -h(a2), h(a2),
            std::max(2, int(std::ceil(2 * h(a2) * res.segments_per_unit))), false, t, sign < 0);
      }
    // Pins of radius 0.2 and length 0.4: one on the top face, one on the +x face.
    auto pin = [&](const std::string& name_, const Vec3& base, const Vec3& axis, const Vec3& e1) {
      const Vec3 e2 = axis.cross(e1);
      PatchTruth side;
      side.name = name_;
      side.surface = SurfaceType::cylinder, side.truth.pair = LowerPair::cylindrical, side.truth.radius = 0.2;
      side.truth.axis_point = base, side.truth.axis_direction = axis;
      b.add([=](double s, double ph) { return Vec3(base + s * axis + 0.2 * (std::cos(ph) * e1 + std::sin(ph) * e2)); }, 0, 0.4,
            std::max(2, int(std::ceil(0.4 * res.segments_per_unit))), 0, 2 * M_PI, b.around(), true, side);
      PatchTruth end;
      end.name = name_ + " end";
      end.surface = SurfaceType::plane, end.truth.pair = LowerPair::planar, end.truth.normal = axis, end.truth.point = base + 0.4 * axis;
      b.add([=](double r, double ph) { return Vec3(base + 0.4 * axis + r * (std::cos(ph) * e1 + std::sin(ph) * e2)); }, 0, 0.2, 3, 0, 2 * M_PI,
            b.around(), true, end);
    };
    pin("top pin", Vec3(0.4, 0, 0.5), Vec3::UnitZ(), Vec3::UnitX());
    pin("side pin", Vec3(1, 0.2, 0), Vec3::UnitX(), Vec3::UnitY());
  } else if (name == "pulley") {
    // The groove: the part of the circle about (2.05, 0.7), radius 0.3, inside the rim r = 2, from
    // its lower crossing at angle 2π − α up through angle π to its upper one at α.
    const double rho = 0.3, rc = 2.05, zc = 0.7;
    const double alpha = std::acos((2.0 - rc) / rho);
    const double z_lo = zc - rho * std::sin(alpha), z_hi = zc + rho * std::sin(alpha);
    b.revolve_line("bottom face", 0, 0, 2, 0);
    b.revolve_line("lower rim", 2, 0, 2, z_lo);
    b.revolve_arc("groove", rc, zc, rho, 2 * M_PI - alpha, alpha);
    b.revolve_line("upper rim", 2, z_hi, 2, 1.4);
    b.revolve_line("top face", 2, 1.4, 0, 1.4);
  } else if (name == "capped_extrusion") {
    PatchTruth side;
    side.name = "side";
    side.surface = SurfaceType::extrusion, side.truth.pair = LowerPair::prismatic, side.truth.direction = Vec3::UnitZ();
    const int n = int(std::ceil(1.5 * res.segments_per_turn));
    b.add(
        [](double z, double a) {
          Vec3 p = profile(a);
          p.z() = z;
          return p;
        },
        -1.5, 1.5, int(std::ceil(3 * res.segments_per_unit)), 0, 2 * M_PI, n, true, side);
    for (double z : {-1.5, 1.5}) {
      PatchTruth cap;
      cap.name = z < 0 ? "bottom cap" : "top cap";
      cap.surface = SurfaceType::plane, cap.truth.pair = LowerPair::planar, cap.truth.point = Vec3(0, 0, z);
      b.add(
          [z](double rho, double a) {
            Vec3 p = rho * profile(a);
            p.z() = z;
            return p;
          },
          0, 1, res.segments_per_unit, 0, 2 * M_PI, n, true, cap, z < 0);
    }
  } else if (name == "cone_on_cylinder") {
    b.revolve_line("base", 0, 0, 1, 0);
    b.revolve_line("cylinder", 1, 0, 1, 2);
    b.revolve_line("cone", 1, 2, 0, 3.5);
  } else {
    throw std::invalid_argument("unknown composite '" + name + "'");
  }
  b.c.size = bbox_diagonal(b.c.mesh);
  for (PatchTruth& p : b.c.pieces) p.truth.size = b.c.size;
  return b.c;
}

/// A closed revolved part from a closed profile of straight pieces (r, z), pole to pole or loop.
TriangleMesh revolved(const std::vector<std::array<double, 2>>& profile, const Resolution& res) {
  Builder b{{}, res};
  for (std::size_t i = 0; i + 1 < profile.size(); ++i) b.revolve_line("piece", profile[i][0], profile[i][1], profile[i + 1][0], profile[i + 1][1]);
  return b.c.mesh;
}

Truth truth_of(LowerPair pair, double size) {
  Truth t;
  t.pair = pair;
  t.size = size;
  return t;
}

/// The axis-aligned box [lo, hi].
TriangleMesh block(const Vec3& lo, const Vec3& hi) {
  const Vec3 d = hi - lo;
  return moved(box(d.x(), d.y(), d.z()), Eigen::Matrix3d::Identity(), 0.5 * (lo + hi));
}

/// A prism of a star-shaped profile (x, y; counter-clockwise) from z0 to z1.
TriangleMesh prism(std::vector<Eigen::Vector2d> profile, double z0, double z1) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& q : profile) centre += q / double(profile.size());
  for (auto& q : profile) q -= centre;
  return moved(extruded(profile, z1 - z0), Eigen::Matrix3d::Identity(), Vec3(centre.x(), centre.y(), 0.5 * (z0 + z1)));
}

TriangleMesh shifted(const TriangleMesh& m, double x, double y) { return moved(m, Eigen::Matrix3d::Identity(), Vec3(x, y, 0)); }

Truth revolute_about(double x, double y, double size) {
  Truth t = truth_of(LowerPair::revolute, size);
  t.axis_point = Vec3(x, y, 0);
  return t;
}

Assembly build_assembly(const std::string& name, double c, const Resolution& res) {
  Assembly a;
  a.name = name;
  const double size = 3;
  // A bushing: bore r = 0.3 from z = −0.8 to 1, outer radius 1.
  const std::vector<std::array<double, 2>> bushing = {{0.3, -0.8}, {1, -0.8}, {1, 1}, {0.3, 1}, {0.3, -0.8}};
  if (name == "hinge") {
    a.parts = {revolved(bushing, res), revolved({{0, -1}, {0.3 - c, -1}, {0.3 - c, 1}, {0.6, 1}, {0.6, 1.2}, {0, 1.2}}, res)};
    a.joints = {{0, 1, truth_of(LowerPair::revolute, size)}};
  } else if (name == "sleeve") {
    a.parts = {revolved(bushing, res), revolved({{0, -1.5}, {0.3 - c, -1.5}, {0.3 - c, 1.5}, {0, 1.5}}, res)};
    a.joints = {{0, 1, truth_of(LowerPair::cylindrical, size)}};
  } else if (name == "ball_in_cup") {
    Builder cup{{}, res};
    cup.revolve_line("bottom", 0, -0.3, 1, -0.3);
    cup.revolve_line("outside", 1, -0.3, 1, 0.5);
    cup.revolve_line("rim", 1, 0.5, 0.5, 0.5);
    cup.revolve_arc("cavity", 0, 0.5, 0.5, 0, -M_PI / 2);
    Builder ball{{}, res};
    ball.revolve_arc("ball", 0, 0.5, 0.5 - c, -M_PI / 2, M_PI / 2);
    a.parts = {cup.c.mesh, ball.c.mesh};
    Truth t = truth_of(LowerPair::spherical, size);
    t.center = Vec3(0, 0, 0.5);
    a.joints = {{0, 1, t}};
  } else if (name == "screw_and_nut" || name == "left_screw_and_nut") {
    const double P = 0.2;
    Builder screw{{}, res}, nut{{}, res};
    screw.thread(0.4, P, 5, -0.6, false);
    nut.thread(0.4, P, 5, -0.6 + c, true);
    a.parts = {nut.c.mesh, screw.c.mesh};
    Truth t = truth_of(LowerPair::helical, size);
    t.pitch = P;
    if (name == "left_screw_and_nut") {
      // The mirror image x → −x turns the thread left-handed.
      for (TriangleMesh& m : a.parts) {
        m.vertices.row(0) *= -1;
        m.corner_normals.resize(3, 0);
        for (Eigen::Index f = 0; f < m.faces.cols(); ++f) std::swap(m.faces(1, f), m.faces(2, f));
      }
      t.pitch = -P;
    }
    a.joints = {{0, 1, t}};
  } else if (name == "block_on_plate") {
    Builder plate{{}, res}, block{{}, res};
    plate.polygon_sides("plate", 2.5, 4, -0.5, 0);
    plate.polygon_ring("plate top", 2.5, 0, 4, 0);
    plate.polygon_ring("plate bottom", 2.5, 0, 4, -0.5);
    block.polygon_sides("block", 0.7, 4, c, 1 + c);
    block.polygon_ring("block top", 0.7, 0, 4, 1 + c);
    block.polygon_ring("block bottom", 0.7, 0, 4, c);
    a.parts = {plate.c.mesh, block.c.mesh};
    Truth t = truth_of(LowerPair::planar, size);
    t.normal = Vec3::UnitZ();
    t.point = Vec3::Zero();
    a.joints = {{0, 1, t}};
  } else if (name == "peg_in_hole" || name == "cube_in_pocket") {
    // A square hole through a block (or a pocket with a floor), and a square peg (or cube) in it.
    const bool pocket = name == "cube_in_pocket";
    const double R = 1.4, r = 0.5;  // circumradii of the block's and the hole's squares
    Builder block{{}, res}, peg{{}, res};
    block.polygon_sides("outside", R, 4, -1, 1);
    block.polygon_ring("top", R, r, 4, 1);
    block.polygon_sides("hole", r, 4, pocket ? 0 : -1, 1);
    if (pocket) {
      block.polygon_ring("floor", r, 0, 4, 0);
      block.polygon_ring("bottom", R, 0, 4, -1);
    } else {
      block.polygon_ring("bottom", R, r, 4, -1);
    }
    const double rp = r - c * std::sqrt(2.0), z0 = pocket ? c : -1.5, z1 = pocket ? 0.9 : 1.5;
    peg.polygon_sides("peg", rp, 4, z0, z1);
    peg.polygon_ring("peg top", rp, 0, 4, z1);
    peg.polygon_ring("peg bottom", rp, 0, 4, z0);
    a.parts = {block.c.mesh, peg.c.mesh};
    Truth t = truth_of(pocket ? LowerPair::none : LowerPair::prismatic, size);
    t.direction = Vec3::UnitZ();
    a.joints = {{0, 1, t}};
  } else if (name == "cone_in_seat") {
    a.parts = {revolved({{0, -0.3}, {1, -0.3}, {1, 1}, {0.6, 1}, {0.2, 0}, {0, 0}}, res),
               revolved({{0, c}, {0.2, c}, {0.6, 1 + c}, {0, 1 + c}}, res)};
    a.joints = {{0, 1, truth_of(LowerPair::revolute, size)}};
  } else if (name == "base_pin_arm") {
    // A pin through a base and an arm (a collar 0.1 above the base), its head resting on the
    // arm: the pin slides and turns in the base, and the arm turns on the pin.
    a.parts = {revolved(bushing, res), revolved({{0, -1}, {0.3 - c, -1}, {0.3 - c, 1.6}, {0.6, 1.6}, {0.6, 1.8}, {0, 1.8}}, res),
               revolved({{0.3, 1.1}, {1.5, 1.1}, {1.5, 1.6}, {0.3, 1.6}, {0.3, 1.1}}, res)};
    a.joints = {{0, 1, truth_of(LowerPair::cylindrical, size)}, {1, 2, truth_of(LowerPair::revolute, size)}};
  } else if (name == "key_in_keyway") {
    // A key in the open slot of a hub, along z: it sits on the slot's floor between its walls.
    const TriangleMesh hub = merged({block({-1, -0.6, -1}, {1, 0, 1}), block({-1, 0, -1}, {-0.25, 0.4, 1}), block({0.25, 0, -1}, {1, 0.4, 1})});
    a.parts = {hub, block({-0.25 + c, c, -0.6}, {0.25 - c, 0.6, 0.6})};
    a.joints = {{0, 1, truth_of(LowerPair::prismatic, size)}};
  } else if (name == "dovetail") {
    // A dovetail slide along z: the groove 1.0 wide at its floor, 0.6 at its top (y = 0.4), and
    // a tongue whose floor and flanks stand off by the clearance.
    const Eigen::Vector2d d(-0.2, 0.4), n = Eigen::Vector2d(-0.4, -0.2).normalized();  // the right flank, its normal into the groove
    auto flank_x = [&](double y) {                                                     // the tongue's right flank: the groove's moved by c along n
      const Eigen::Vector2d p = Eigen::Vector2d(0.5, 0) + c * n;
      return p.x() + (y - p.y()) / d.y() * d.x();
    };
    const double xb = flank_x(c), xt = flank_x(0.4);
    const TriangleMesh groove = merged({block({-1.2, -0.6, -1}, {1.2, 0, 1}), prism({{-1.2, 0}, {-0.5, 0}, {-0.3, 0.4}, {-1.2, 0.4}}, -1, 1),
                                        prism({{0.5, 0}, {1.2, 0}, {1.2, 0.4}, {0.3, 0.4}}, -1, 1)});
    a.parts = {groove, prism({{-xb, c}, {xb, c}, {xt, 0.4}, {xt, 0.8}, {-xt, 0.8}, {-xt, 0.4}}, -0.6, 0.6)};
    a.joints = {{0, 1, truth_of(LowerPair::prismatic, size)}};
  } else if (name == "box_in_corner") {
    // A cube on a floor against two walls: three planes, nothing moves.
    const TriangleMesh corner = merged({block({-0.2, -0.2, -0.3}, {2, 2, 0}), block({-0.2, -0.2, 0}, {2, 0, 1.2}), block({-0.2, 0, 0}, {0, 2, 1.2})});
    a.parts = {corner, block({c, c, c}, {1 + c, 1 + c, 1 + c})};
    a.joints = {{0, 1, truth_of(LowerPair::none, size)}};
  } else if (name == "two_pins") {
    // A base of two bushings on a plate, a headed pin in each: a tree of two revolute joints.
    const TriangleMesh pin = revolved({{0, -0.6}, {0.3 - c, -0.6}, {0.3 - c, 1}, {0.6, 1}, {0.6, 1.2}, {0, 1.2}}, res);
    const TriangleMesh b = revolved(bushing, res);
    a.parts = {merged({block({-2.6, -1.1, -1.2}, {2.6, 1.1, -0.8}), shifted(b, -1.5, 0), shifted(b, 1.5, 0)}), shifted(pin, -1.5, 0),
               shifted(pin, 1.5, 0)};
    a.joints = {{0, 1, revolute_about(-1.5, 0, size)}, {0, 2, revolute_about(1.5, 0, size)}};
  } else if (name == "four_bar") {
    // A parallelogram four-bar: the base's and the coupler's bushings (each pair joined by a web),
    // the crank's and the rocker's pins (each pair joined by a bar resting on the bushings' tops).
    // Four revolute joints about z at the square's corners, a loop.
    const TriangleMesh b = revolved(bushing, res), pin = revolved({{0, -1}, {0.3 - c, -1}, {0.3 - c, 1}, {0, 1}}, res);
    auto bushings = [&](double y) { return merged({shifted(b, 0, y), shifted(b, 3, y), block({0.65, y - 0.3, -0.8}, {2.35, y + 0.3, 0.5})}); };
    auto pins = [&](double x) { return merged({shifted(pin, x, 0), shifted(pin, x, 3), block({x - 0.6, -0.6, 1}, {x + 0.6, 3.6, 1.25})}); };
    a.parts = {bushings(0), pins(0), bushings(3), pins(3)};
    a.joints = {{0, 1, revolute_about(0, 0, size)},
                {0, 3, revolute_about(3, 0, size)},
                {1, 2, revolute_about(0, 3, size)},
                {2, 3, revolute_about(3, 3, size)}};
  } else if (name == "apart") {
    Builder s1{{}, res}, s2{{}, res};
    s1.revolve_arc("one", 0, 0, 0.5, -M_PI / 2, M_PI / 2);
    s2.revolve_arc("two", 0, 2, 0.5, -M_PI / 2, M_PI / 2);
    a.parts = {s1.c.mesh, s2.c.mesh};
  } else {
    throw std::invalid_argument("unknown assembly '" + name + "'");
  }
  return a;
}

}  // namespace

const std::vector<std::string>& assembly_names() {
  static const std::vector<std::string> all = {
      "hinge",          "sleeve",       "ball_in_cup",   "screw_and_nut", "left_screw_and_nut", "block_on_plate", "peg_in_hole", "cone_in_seat",
      "cube_in_pocket", "base_pin_arm", "key_in_keyway", "dovetail",      "box_in_corner",      "two_pins",       "four_bar",    "apart"};
  return all;
}

Assembly make_assembly(const std::string& name, double clearance, const Resolution& res) { return build_assembly(name, clearance, res); }

const std::vector<std::string>& composite_names() {
  static const std::vector<std::string> all = {"stepped_shaft",    "hex_bolt",        "nut", "flanged_bushing", "box_with_pins", "pulley",
                                               "capped_extrusion", "cone_on_cylinder"};
  return all;
}

Composite make_composite(const std::string& name, const Resolution& res) { return build(name, res); }

Composite place(const Composite& c, const SE3<double>& g, double scale) {
  Composite out = c;
  Shape whole;
  whole.mesh = c.mesh;
  out.mesh = place(whole, g, scale).mesh;
  for (PatchTruth& p : out.pieces) {
    Shape s;
    s.truth = p.truth;
    p.truth = place(s, g, scale).truth;
  }
  out.size = c.size * scale;
  return out;
}

}  // namespace reuleaux::shapes
