// Joints from mating surfaces. A lower pair is two surfaces that stay in contact under a subgroup
// of motions: the joint's motions are the twists that annihilate the normal lines of every
// contact sample on both sides, i.e. the null space of the moment matrix of the contact
// surfaces, which the whole-part engine classifies (docs/maths.md §7).
#include <reuleaux/assembly/joints.hpp>

#include <reuleaux/assembly/contact.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/kinematics/parsers/chain_json.hpp>
#include <reuleaux/kinematics/parsers/urdf.hpp>
#include <reuleaux/symmetry/moment_matrix.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

namespace reuleaux::assembly {

using io::LoadError;
using pipeline::Part;
using pipeline::PartKind;
using pipeline::PartOptions;
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Samples of both sides as one surface: w and −w give the same moment matrix, so the two sides'
/// opposite normals need no care.
SurfaceSamples joined(const SurfaceSamples& a, const SurfaceSamples& b) {
  SurfaceSamples s;
  s.points.resize(3, a.points.cols() + b.points.cols());
  s.normals.resize(3, s.points.cols());
  s.areas.resize(s.points.cols());
  s.points << a.points, b.points;
  s.normals << a.normals, b.normals;
  s.areas << a.areas, b.areas;
  return s;
}

/// An area-weighted deterministic subset of at most n points (every k-th).
Eigen::Matrix3Xd thinned(const SurfaceSamples& s, Eigen::Index n) {
  const Eigen::Index step = std::max<Eigen::Index>(1, s.points.cols() / n);
  Eigen::Matrix3Xd out(3, (s.points.cols() + step - 1) / step);
  for (Eigen::Index i = 0, k = 0; i < s.points.cols(); i += step) out.col(k++) = s.points.col(i);
  return out;
}

double rms_radius(const SurfaceSamples& s) { return moment_matrix(s).frame.scale; }

/// Moving the child's points by exp(θ s): the largest depth any of them sinks into the parent.
double depth_at(const Eigen::Matrix3Xd& points, const Twist<double>& s, double theta,
                const std::function<Eigen::VectorXd(const Eigen::Matrix3Xd&)>& depth) {
  const SE3<double> g = exp(s * theta);
  return depth((g.R * points).colwise() + g.t).maxCoeff();
}

/// The first θ along one direction (sign) where the child penetrates deeper than `limit`, refined
/// by bisection; +infinity (signed) when it never does up to `reach`.
double free_until(const Eigen::Matrix3Xd& points, const Twist<double>& s, double sign, double reach, double limit, int steps,
                  const std::function<Eigen::VectorXd(const Eigen::Matrix3Xd&)>& depth) {
  double ok = 0;
  for (int k = 1; k <= steps; ++k) {
    const double theta = sign * reach * k / steps;
    if (depth_at(points, s, theta, depth) <= limit) {
      ok = theta;
      continue;
    }
    double lo = ok, hi = theta;
    for (int it = 0; it < 24; ++it) {
      const double mid = 0.5 * (lo + hi);
      (depth_at(points, s, mid, depth) <= limit ? lo : hi) = mid;
    }
    return lo;
  }
  return sign * kInf;
}

using Depth = std::function<Eigen::VectorXd(const Eigen::Matrix3Xd&)>;

/// The samples of `s` whose gap is at most `d`, their gaps in `kept`: the touching samples at a
/// smaller distance, without asking the other part's tree again.
SurfaceSamples within(const SurfaceSamples& s, const Eigen::VectorXd& gaps, double d, Eigen::VectorXd& kept) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < gaps.size(); ++i)
    if (gaps(i) <= d) keep.push_back(i);
  kept.resize(Eigen::Index(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) kept(Eigen::Index(k)) = gaps(keep[k]);
  return s.select(keep);
}

/// The contact distance a pair's gaps call for: its facing samples' gaps (`gaps`, with `areas`)
/// grouped from the smallest up into levels [g, 1.25 g + touching]; a level holding at least
/// `min_area` is a fit (a large area at a nearly constant gap: surfaces modelled touching at 0, a
/// pin in its bore at the clearance), and the distance reaches the highest fit's level. 0 when no
/// level holds that much (surfaces that only approach each other, as two spheres do).
double fit_distance(const Eigen::VectorXd& gaps, const Eigen::VectorXd& areas, double touching, double min_area) {
  std::vector<Eigen::Index> order(std::size_t(gaps.size()));
  for (Eigen::Index i = 0; i < gaps.size(); ++i) order[std::size_t(i)] = i;
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return gaps(a) < gaps(b); });
  double reach = 0;
  for (std::size_t i = 0; i < order.size();) {
    const double upper = 1.25 * gaps(order[i]) + touching;
    double area = 0;
    std::size_t j = i;
    for (; j < order.size() && gaps(order[j]) <= upper; ++j) area += areas(order[j]);
    if (area >= min_area) reach = upper;
    i = j;
  }
  return reach;
}

/// Whether two closed parts overlap, and how: the deepest point of either inside the other, the
/// overlap's volume by points on a 24³ grid over the boxes' intersection inside both, and whether
/// the overlapping samples form a cylindrical or revolute shell (a press fit).
/// `depth_a` and `depth_b` are the parts' penetration depths (penetration_depth; empty when open).
std::optional<Interference> interference_of(const Part& a, const Part& b, const SurfaceSamples& sa, const SurfaceSamples& sb, const Depth& depth_a,
                                            const Depth& depth_b, double radius, double allowance, const ClassifyOptions& classify_options) {
  if (!depth_a || !depth_b) return std::nullopt;
  const Eigen::VectorXd in_b = depth_b(sa.points), in_a = depth_a(sb.points);
  const double deepest = std::max(in_b.size() ? in_b.maxCoeff() : 0.0, in_a.size() ? in_a.maxCoeff() : 0.0);
  if (!(deepest > allowance)) return std::nullopt;
  Interference f;
  f.depth = deepest;
  const Vec3 lo = a.mesh.vertices.rowwise().minCoeff().cwiseMax(b.mesh.vertices.rowwise().minCoeff());
  const Vec3 hi = a.mesh.vertices.rowwise().maxCoeff().cwiseMin(b.mesh.vertices.rowwise().maxCoeff());
  if ((hi - lo).minCoeff() > 0) {
    constexpr int n = 24;
    Eigen::Matrix3Xd grid(3, n * n * n);
    for (int i = 0, k = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) grid.col(k++) = lo + (hi - lo).cwiseProduct(Vec3(i + 0.5, j + 0.5, l + 0.5) / n);
    const Eigen::VectorXd da = depth_a(grid), db = depth_b(grid);
    int inside = 0;
    for (Eigen::Index k = 0; k < grid.cols(); ++k) inside += da(k) > 0 && db(k) > 0;
    f.volume = (hi - lo).prod() * inside / double(grid.cols());
  }
  // The overlapping samples of both sides as one surface, classified as a contact would be.
  std::vector<Eigen::Index> ka, kb;
  for (Eigen::Index i = 0; i < in_b.size(); ++i)
    if (in_b(i) > allowance) ka.push_back(i);
  for (Eigen::Index i = 0; i < in_a.size(); ++i)
    if (in_a(i) > allowance) kb.push_back(i);
  const SurfaceSamples shell = joined(sa.select(ka), sb.select(kb));
  if (shell.size() >= 8 && deepest < 0.05 * radius) {
    const LowerPair p = classify(moment_matrix(shell), classify_options).symmetry.pair;
    f.press_fit = p == LowerPair::cylindrical || p == LowerPair::revolute;
  }
  return f;
}

}  // namespace

std::vector<JointFound> find_joints(const std::vector<Part>& parts, const ClassifyOptions& classify_options, const JointOptions& opt) {
  // Per part, once: its samples, size, inside test (a closed mesh's AABB tree) and sagitta.
  std::vector<SurfaceSamples> samples;
  std::vector<double> radius, sagitta;
  std::vector<Depth> depth;
  for (const Part& p : parts) {
    const bool mesh = p.kind == PartKind::mesh;
    samples.push_back(mesh ? quadrature_samples(p.mesh) : p.samples);
    radius.push_back(rms_radius(samples.back()));
    sagitta.push_back(mesh ? tessellation_deviation(p.mesh) : 0.0);
    depth.push_back(mesh ? penetration_depth(p.mesh) : Depth());
  }
  std::vector<JointFound> out;
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (std::size_t j = i + 1; j < parts.size(); ++j) {
      if (parts[i].kind != PartKind::mesh || parts[j].kind != PartKind::mesh) continue;
      const double r = std::min(radius[i], radius[j]);
      const double touching = 0.005 * r;
      JointFound jf;
      jf.parent = int(i), jf.child = int(j);
      // Overlapping solids are not a joint, whatever their surfaces would allow. Surfaces modelled
      // coincident overlap by nothing but rounding and, where their facets do not line up, by the
      // tessellations' sagitta; deeper than that (and than 0.1 % of the smaller part's RMS radius)
      // is an overlap of the solids.
      const double allowance = opt.contact_distance > 0 ? opt.contact_distance : std::max(1e-3 * r, 1.5 * std::max(sagitta[i], sagitta[j]));
      if (auto f = interference_of(parts[i], parts[j], samples[i], samples[j], depth[i], depth[j], r, allowance, classify_options)) {
        jf.interference = f;
        out.push_back(std::move(jf));
        continue;
      }
      // The contact distance: given, or found from the gaps of the facing surfaces near the other
      // part, so that a fit with clearance is as much a joint as surfaces modelled touching.
      double d = opt.contact_distance;
      Eigen::VectorXd ga, gb;
      SurfaceSamples a, b;
      bool filtered = false;
      if (!(d > 0)) {
        Eigen::VectorXd wga, wgb;
        const double window = 0.05 * r;
        const SurfaceSamples wa = touching_samples(parts[i].mesh, parts[j].mesh, window, &wga);
        const SurfaceSamples wb = touching_samples(parts[j].mesh, parts[i].mesh, window, &wgb);
        if (std::max(wa.size(), wb.size()) < 3) continue;  // nothing faces the other part closely: apart
        Eigen::VectorXd gaps(wga.size() + wgb.size()), areas(wga.size() + wgb.size());
        gaps << wga, wgb;
        areas << wa.areas, wb.areas;
        d = fit_distance(gaps, areas, touching, 0.01 * std::min(samples[i].areas.sum(), samples[j].areas.sum()));
        if (!(d > 0)) continue;  // facing surfaces, but none at a constant gap over any area: apart
        // A fit's level may reach past the window (1.25 g + touching): only then ask again.
        if (d <= window) a = within(wa, wga, d, ga), b = within(wb, wgb, d, gb), filtered = true;
      }
      jf.contact_distance = d;
      if (!filtered) {
        a = touching_samples(parts[i].mesh, parts[j].mesh, d, &ga);
        b = touching_samples(parts[j].mesh, parts[i].mesh, d, &gb);
      }
      // Touching along a curve or at points leaves no area to constrain anything: not a joint.
      // Either side alone can show the contact (a coarse plate has no sample under the small
      // block standing on it, while the block's whole bottom touches the plate).
      if (std::max(a.size(), b.size()) < 3) continue;
      // The smaller side's: a coarse face's few samples each stand for much more area than touches.
      const bool a_shows = a.size() >= 3, b_shows = b.size() >= 3;
      jf.contact_area = a_shows && b_shows ? std::min(a.areas.sum(), b.areas.sum()) : a_shows ? a.areas.sum() : b.areas.sum();
      {
        Eigen::VectorXd g(ga.size() + gb.size()), w(ga.size() + gb.size());
        g << ga, gb;
        w << a.areas, b.areas;
        jf.clearance = {g.dot(w) / w.sum(), g.minCoeff(), g.maxCoeff()};
      }
      const Classification c = classify(moment_matrix(joined(a, b)), classify_options);
      jf.symmetry = c.symmetry;
      if (jf.symmetry.pair == LowerPair::insufficient) jf.symmetry.pair = LowerPair::none;
      if (jf.symmetry.dof() == 1) {
        if (depth[i]) {
          const Twist<double>& s = jf.symmetry.twists[0];
          const Eigen::Matrix3Xd pts = thinned(samples[j], 1000);
          const double limit = opt.penetration > 0 ? opt.penetration : 2 * d;
          const double size = 2 * std::max(radius[i], radius[j]) * 2;
          const double reach = jf.symmetry.pair == LowerPair::prismatic ? size : jf.symmetry.pair == LowerPair::helical ? 8 * M_PI : M_PI;
          Range range{free_until(pts, s, -1, reach, limit, opt.range_steps, depth[i]),
                      free_until(pts, s, +1, reach, limit, opt.range_steps, depth[i])};
          jf.range = range;
        }
      }
      out.push_back(std::move(jf));
    }
  return out;
}

Chain chain_from_joints(const std::vector<Part>& parts, const std::vector<JointFound>& joints, std::vector<std::size_t>* left_out) {
  Chain chain;
  std::vector<bool> used(joints.size(), false);
  std::vector<bool> reached(parts.size(), false);
  if (parts.empty()) return chain;
  reached[0] = true;
  int last = 0;
  // Depth first from the base: each part joins through the first joint that reaches it.
  std::function<void(int)> walk = [&](int p) {
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const JointFound& j = joints[k];
      const int other = j.parent == p ? j.child : j.child == p ? j.parent : -1;
      if (other < 0 || reached[std::size_t(other)] || j.interference) continue;
      reached[std::size_t(other)] = true;
      used[k] = true;
      const Symmetry& s = j.symmetry;
      const std::string name = "joint_" + std::to_string(p) + "_" + std::to_string(other);
      switch (s.pair) {
        case LowerPair::revolute: chain.joints.push_back(Joint::revolute(name, s.axis_direction, s.axis_point)); break;
        case LowerPair::prismatic: chain.joints.push_back(Joint::prismatic(name, s.direction)); break;
        case LowerPair::helical: chain.joints.push_back(Joint::helical(name, s.axis_direction, s.axis_point, s.pitch)); break;
        case LowerPair::cylindrical: chain.add_cylindrical(name, s.axis_direction, s.axis_point); break;
        case LowerPair::spherical: chain.add_spherical(name, s.center); break;
        case LowerPair::planar: chain.add_planar(name, s.normal, s.point); break;
        default: break;  // rigid: no joint
      }
      if (s.dof() == 1 && j.range) {
        // The range is of the child relative to the parent; walking from the child reverses it.
        Joint& jt = chain.joints.back();
        const bool reversed = j.child == p;
        jt.lower = reversed ? -j.range->max : j.range->min;
        jt.upper = reversed ? -j.range->min : j.range->max;
        if (reversed) jt.lower = -j.range->max, jt.upper = -j.range->min;
        jt.continuous = s.pair == LowerPair::revolute && std::isinf(jt.lower) && std::isinf(jt.upper);
      }
      last = other;
      walk(other);
      return;  // a serial chain: one branch
    }
  };
  walk(0);
  if (left_out)
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (!used[k] && !joints[k].interference) left_out->push_back(k);
  const Part& tip = parts[std::size_t(last)];
  const SurfaceSamples s = tip.kind == PartKind::mesh ? quadrature_samples(tip.mesh) : tip.samples;
  chain.home = SE3<double>(Matrix3<double>::Identity(), moment_matrix(s).frame.centroid);
  return chain;
}

std::string joints_chain_json(const std::vector<Part>& parts, const std::vector<JointFound>& joints, std::vector<std::size_t>* left_out) {
  return parsers::chain_json(chain_from_joints(parts, joints, left_out),
                             "written by reuleaux joints: the first part is the base, all in its frame at the zero configuration");
}

std::string joints_urdf(const std::vector<Part>& parts, const std::vector<JointFound>& joints) {
  parsers::UrdfModel model;
  model.name = "assembly";
  model.comment = "written by reuleaux joints: parts as links, joints from their mating surfaces";
  auto link_name = [&](std::size_t i) { return "part" + std::to_string(i); };
  // Each part's frame is the common frame shifted to its joint's origin; `origin_of[i]` is where
  // part i's frame sits in the common frame, so that its mesh is drawn at −origin.
  std::vector<Vec3> origin_of(parts.size(), Vec3::Zero());
  std::vector<bool> reached(parts.size(), false);
  if (!parts.empty()) reached[0] = true;
  std::function<void(std::size_t)> walk = [&](std::size_t p) {
    for (const JointFound& j : joints) {
      const int other_i = j.parent == int(p) ? j.child : j.child == int(p) ? j.parent : -1;
      if (other_i < 0 || reached[std::size_t(other_i)] || j.interference) continue;
      const std::size_t other = std::size_t(other_i);
      reached[other] = true;
      const Symmetry& s = j.symmetry;
      Vec3 origin = s.pair == LowerPair::spherical ? s.center : s.pair == LowerPair::planar ? s.point : s.axis_point;
      if (s.pair == LowerPair::prismatic || s.pair == LowerPair::none) origin = origin_of[p];
      origin_of[other] = origin;
      const std::string parent = link_name(p), child = link_name(other);
      auto one = [&](const std::string& name, const std::string& type, const std::string& from, const std::string& to, const Vec3& at,
                     const Vec3& axis, std::optional<std::pair<double, double>> limits, const std::string& comment = "") {
        model.joints.push_back({name, type, from, to, at, axis, limits, comment});
      };
      const std::string name = "joint_" + std::to_string(p) + "_" + std::to_string(other);
      const bool reversed = j.child == int(p);
      const double lo = j.range ? (reversed ? -j.range->max : j.range->min) : -kInf, hi = j.range ? (reversed ? -j.range->min : j.range->max) : kInf;
      const Vec3 at = origin - origin_of[p];
      switch (s.pair) {
        case LowerPair::revolute:
        case LowerPair::helical: {
          std::string comment;
          if (s.pair == LowerPair::helical) {
            std::ostringstream c;
            c << "helical pair of pitch " << s.pitch << " per turn (URDF has none): written as revolute; the JSON chain has it exactly";
            comment = c.str();
          }
          if (std::isinf(lo) && std::isinf(hi))
            one(name, "continuous", parent, child, at, s.axis_direction, std::nullopt, comment);
          else
            one(name, "revolute", parent, child, at, s.axis_direction, std::make_pair(lo, hi), comment);
          break;
        }
        case LowerPair::prismatic: one(name, "prismatic", parent, child, at, s.direction, std::make_pair(lo, hi)); break;
        case LowerPair::none: one(name, "fixed", parent, child, at, Vec3::UnitZ(), std::nullopt); break;
        default: {
          // Multi-dof pairs as chains of massless links, one 1-dof joint each.
          std::vector<std::pair<std::string, Vec3>> factors;
          if (s.pair == LowerPair::cylindrical) factors = {{"continuous", s.axis_direction}, {"prismatic", s.axis_direction}};
          // The same factors, in the same order, as Chain::add_spherical and add_planar.
          if (s.pair == LowerPair::spherical) factors = {{"continuous", Vec3::UnitZ()}, {"continuous", Vec3::UnitY()}, {"continuous", Vec3::UnitX()}};
          if (s.pair == LowerPair::planar) {
            const Vec3 n = s.normal.normalized();
            const auto [t1, t2] = perpendicular_basis(n);
            factors = {{"prismatic", t1}, {"prismatic", t2}, {"continuous", n}};
          }
          const std::string comment =
              std::string(to_string(s.pair)) + " pair as " + std::to_string(factors.size()) + " joints through massless links";
          std::string from = parent;
          for (std::size_t k = 0; k < factors.size(); ++k) {
            const bool end = k + 1 == factors.size();
            const std::string to = end ? child : name + "_link" + std::to_string(k + 1);
            if (!end) model.links.push_back({to, "", Vec3::Zero()});
            std::optional<std::pair<double, double>> limits;
            if (factors[k].first == "prismatic") limits = std::make_pair(-kInf, kInf);
            one(name + "_" + std::to_string(k + 1), factors[k].first, from, to, k == 0 ? at : Vec3::Zero(), factors[k].second, limits,
                k == 0 ? comment : "");
            from = to;
          }
        }
      }
      walk(other);
    }
  };
  walk(0);
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (reached[i]) model.links.push_back({link_name(i), std::filesystem::absolute(parts[i].path).string(), -origin_of[i]});
  return parsers::urdf_xml(model);
}

std::vector<Part> load_assembly(const std::vector<std::string>& files, const PartOptions& options, bool split_bodies) {
  std::vector<Part> parts;
  for (const std::string& f : files) {
    for (Part& p : load_parts(f, options)) {
      if (!split_bodies) {
        parts.push_back(std::move(p));
        continue;
      }
      for (Part& b : pipeline::split_bodies(p, options)) parts.push_back(std::move(b));
    }
    if (!parts.empty() && parts.back().kind != PartKind::mesh)
      throw LoadError(f, "joints need meshes (a point cloud has no inside to test contact against)");
  }
  if (parts.size() < 2) throw std::invalid_argument("joints need two parts or more (" + std::to_string(parts.size()) + " read)");
  return parts;
}

}  // namespace reuleaux::assembly
