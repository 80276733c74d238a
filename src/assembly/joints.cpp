// Joints from mating surfaces. A lower pair is two surfaces that stay in contact under a subgroup
// of motions: the joint's motions are the twists that annihilate the normal lines of every
// contact sample on both sides, i.e. the null space of the moment matrix of the contact
// surfaces, which the whole-part engine classifies (docs/maths.md §7).
#include <reuleaux/assembly/joints.hpp>

#include <reuleaux/assembly/contact.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/io/write.hpp>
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
#include <unordered_set>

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

/// About n of the samples spread over the whole surface (their indices): the first in each cell
/// of a grid whose cells hold about one n-th of the area each. (Every k-th sample would leave a
/// small feature, an arm that meets a stop, with none.)
std::vector<Eigen::Index> spread(const SurfaceSamples& s, Eigen::Index n) {
  std::vector<Eigen::Index> keep;
  if (s.points.cols() <= n) {
    for (Eigen::Index i = 0; i < s.points.cols(); ++i) keep.push_back(i);
    return keep;
  }
  const double h = std::sqrt(s.areas.sum() / double(n));
  const Vec3 lo = s.points.rowwise().minCoeff();
  std::unordered_set<std::uint64_t> taken;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    const Eigen::Array3d c = ((s.points.col(i) - lo) / h).array().floor();
    const std::uint64_t key = (std::uint64_t(c.x()) << 42) ^ (std::uint64_t(c.y()) << 21) ^ std::uint64_t(c.z());
    if (taken.insert(key).second) keep.push_back(i);
  }
  return keep;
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
  // The inside tests (a ray each) on samples spread over each surface, √(area / 20 000) apart (2.5 %
  // of a sphere's radius): an overlap narrower than that over the surface is missed, a press
  // fit's shell over a whole bore is not.
  const SurfaceSamples ta = sa.select(spread(sa, 20000)), tb = sb.select(spread(sb, 20000));
  const Eigen::VectorXd in_b = depth_b(ta.points), in_a = depth_a(tb.points);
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
  const SurfaceSamples shell = joined(ta.select(ka), tb.select(kb));
  if (shell.size() >= 8 && deepest < 0.05 * radius) {
    const LowerPair p = classify(moment_matrix(shell), classify_options).symmetry.pair;
    f.press_fit = p == LowerPair::cylindrical || p == LowerPair::revolute;
  }
  return f;
}

/// How far one factor of a joint moves the child (`points`) before it sinks deeper than `limit`
/// into the parent, each way from the assembled pose. A rotation is followed over the whole turn:
/// free to half a turn both ways, the circle is free; stopped one way at θ₀, the other way can go
/// on only to θ₀ + 2π, where it meets the same obstacle from the other side.
Range factor_range(const Eigen::Matrix3Xd& points, const Joint& f, double size, double limit, int steps, const Depth& depth) {
  const Twist<double>& s = f.screw;
  if (f.type != JointType::revolute) {
    const double reach = f.type == JointType::prismatic ? size : 8 * M_PI;  // a screw: four turns
    return {free_until(points, s, -1, reach, limit, steps, depth), free_until(points, s, +1, reach, limit, steps, depth)};
  }
  Range r{free_until(points, s, -1, M_PI, limit, steps, depth), free_until(points, s, +1, M_PI, limit, steps, depth)};
  if (std::isinf(r.min) && std::isinf(r.max)) return r;
  if (std::isinf(r.max)) r.max = std::min(free_until(points, s, +1, 2 * M_PI + r.min, limit, 2 * steps, depth), 2 * M_PI + r.min);
  if (std::isinf(r.min)) r.min = std::max(free_until(points, s, -1, 2 * M_PI - r.max, limit, 2 * steps, depth), r.max - 2 * M_PI);
  return r;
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
      if (depth[i] && jf.symmetry.dof() > 0) {
        const Eigen::Matrix3Xd pts = samples[j].select(spread(samples[j], 1000)).points;
        const double limit = opt.penetration > 0 ? opt.penetration : 2 * d;
        const double size = 2 * std::max(radius[i], radius[j]) * 2;
        for (const Joint& f : joint_factors(jf.symmetry, "")) jf.ranges.push_back(factor_range(pts, f, size, limit, opt.range_steps, depth[i]));
      }
      out.push_back(std::move(jf));
    }
  return out;
}

std::vector<Joint> joint_factors(const Symmetry& s, const std::string& name) {
  Chain c;
  switch (s.pair) {
    case LowerPair::revolute: c.joints.push_back(Joint::revolute(name, s.axis_direction, s.axis_point)); break;
    case LowerPair::prismatic: c.joints.push_back(Joint::prismatic(name, s.direction)); break;
    case LowerPair::helical: c.joints.push_back(Joint::helical(name, s.axis_direction, s.axis_point, s.pitch)); break;
    case LowerPair::cylindrical: c.add_cylindrical(name, s.axis_direction, s.axis_point); break;
    case LowerPair::spherical: c.add_spherical(name, s.center); break;
    case LowerPair::planar: c.add_planar(name, s.normal, s.point); break;
    default: break;  // rigid
  }
  return c.joints;
}

namespace {

/// The end of joint `j` other than part `p`; −1 when `p` is neither.
int other_end(const JointFound& j, int p) { return j.parent == p ? j.child : j.child == p ? j.parent : -1; }

/// The factors of joint `j` walked from part `from`, each with its range as the joint variable's
/// limits: the ranges are the child's relative to the parent, so walking from the child reverses
/// them. A revolute factor free both ways is continuous.
std::vector<Joint> walked_factors(const JointFound& j, int from) {
  const bool reversed = j.child == from;
  std::vector<Joint> factors = joint_factors(j.symmetry, "joint_" + std::to_string(from) + "_" + std::to_string(other_end(j, from)));
  for (std::size_t f = 0; f < factors.size() && f < j.ranges.size(); ++f) {
    const Range& r = j.ranges[f];
    factors[f].lower = reversed ? -r.max : r.min, factors[f].upper = reversed ? -r.min : r.max;
  }
  for (Joint& f : factors) f.continuous = f.type == JointType::revolute && std::isinf(f.lower) && std::isinf(f.upper);
  return factors;
}

}  // namespace

JointGraph joint_graph(std::size_t parts, const std::vector<JointFound>& joints, int base) {
  if (base < 0 || std::size_t(base) >= parts)
    throw std::invalid_argument("the base, part " + std::to_string(base) + ", is not one of the " + std::to_string(parts) + " parts");
  JointGraph g;
  g.base = base;
  g.reached_by.assign(parts, -1);
  std::vector<int> up(parts, -1);  // each reached part's neighbour towards the base
  std::vector<bool> reached(parts, false), in_tree(joints.size(), false);
  reached[std::size_t(base)] = true;
  std::function<void(int)> walk = [&](int p) {
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const int q = other_end(joints[k], p);
      if (q < 0 || reached[std::size_t(q)] || joints[k].interference) continue;
      reached[std::size_t(q)] = true, in_tree[k] = true, up[std::size_t(q)] = p;
      g.tree.push_back({k, p, q});
      g.reached_by[std::size_t(q)] = int(k);
      walk(q);
    }
  };
  walk(base);
  for (std::size_t i = 0; i < parts; ++i)
    if (!reached[i]) g.unreached.push_back(int(i));
  // Each other joint between reached parts closes the loop through the tree from one end to the
  // other: up from both ends to where the two paths meet.
  auto to_base = [&](int p) {
    std::vector<int> path{p};
    while (up[std::size_t(path.back())] >= 0) path.push_back(up[std::size_t(path.back())]);
    return path;
  };
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const JointFound& j = joints[k];
    if (in_tree[k] || j.interference || !reached[std::size_t(j.parent)] || !reached[std::size_t(j.child)]) continue;
    std::vector<int> a = to_base(j.parent), b = to_base(j.child);
    while (a.size() > 1 && b.size() > 1 && a[a.size() - 2] == b[b.size() - 2]) a.pop_back(), b.pop_back();
    JointLoop loop{k, a};  // parent … up to the meeting part, then down to the child
    loop.parts.insert(loop.parts.end(), b.rbegin() + 1, b.rend());
    g.loops.push_back(std::move(loop));
  }
  return g;
}

Chain chain_from_joints(const std::vector<Part>& parts, const std::vector<JointFound>& joints, std::vector<std::size_t>* left_out,
                        const ChainPath& path) {
  Chain chain;
  if (parts.empty()) return chain;
  const JointGraph g = joint_graph(parts.size(), joints, path.base);
  // The joints from the base to the tip: up from a given tip, or down each part's first joint.
  std::vector<std::size_t> steps;
  int tip = path.base;
  if (path.tip >= 0) {
    if (std::size_t(path.tip) >= parts.size())
      throw std::invalid_argument("the tip, part " + std::to_string(path.tip) + ", is not one of the " + std::to_string(parts.size()) + " parts");
    if (path.tip != path.base && g.reached_by[std::size_t(path.tip)] < 0)
      throw std::invalid_argument("no joints lead from part " + std::to_string(path.base) + " to part " + std::to_string(path.tip));
    for (int p = path.tip; p != path.base;) {
      const std::size_t k = std::size_t(g.reached_by[std::size_t(p)]);
      steps.push_back(k);
      p = other_end(joints[k], p);
    }
    std::reverse(steps.begin(), steps.end());
    tip = path.tip;
  } else {
    // In the depth-first order each part's first child comes after it: one pass down the tree.
    for (const TreeJoint& t : g.tree)
      if (t.from == tip) steps.push_back(t.joint), tip = t.to;
  }
  int p = path.base;
  for (std::size_t k : steps) {
    for (Joint& f : walked_factors(joints[k], p)) chain.joints.push_back(std::move(f));
    p = other_end(joints[k], p);
  }
  if (left_out)
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (std::find(steps.begin(), steps.end(), k) == steps.end() && !joints[k].interference) left_out->push_back(k);
  const Part& end = parts[std::size_t(tip)];
  const SurfaceSamples s = end.kind == PartKind::mesh ? quadrature_samples(end.mesh) : end.samples;
  chain.home = SE3<double>(Matrix3<double>::Identity(), moment_matrix(s).frame.centroid);
  return chain;
}

std::string joints_chain_json(const std::vector<Part>& parts, const std::vector<JointFound>& joints, std::vector<std::size_t>* left_out,
                              const ChainPath& path) {
  return parsers::chain_json(
      chain_from_joints(parts, joints, left_out, path),
      "written by reuleaux joints: a serial chain from part " + std::to_string(path.base) + ", all in its frame at the assembled pose");
}

std::string joints_urdf(const std::vector<Part>& parts, const std::vector<JointFound>& joints, const std::vector<std::string>& meshes) {
  parsers::UrdfModel model;
  model.name = "assembly";
  model.comment = "written by reuleaux joints: parts as links, joints from their mating surfaces";
  if (parts.empty()) return parsers::urdf_xml(model);
  const JointGraph g = joint_graph(parts.size(), joints);
  auto link_name = [&](std::size_t i) { return "part" + std::to_string(i); };
  // Each part's frame is the common frame shifted to its joint's origin; `origin_of[i]` is where
  // part i's frame sits in the common frame, so that its mesh is drawn at −origin.
  std::vector<Vec3> origin_of(parts.size(), Vec3::Zero());
  for (const TreeJoint& t : g.tree) {
    const JointFound& j = joints[t.joint];
    const std::size_t p = std::size_t(t.from), other = std::size_t(t.to);
    const Symmetry& s = j.symmetry;
    Vec3 origin = s.pair == LowerPair::spherical ? s.center : s.pair == LowerPair::planar ? s.point : s.axis_point;
    if (s.pair == LowerPair::prismatic || s.pair == LowerPair::none) origin = origin_of[p];
    origin_of[other] = origin;
    const std::string name = "joint_" + std::to_string(p) + "_" + std::to_string(other);
    const std::string parent = link_name(p), child = link_name(other);
    const Vec3 at = origin - origin_of[p];
    const std::vector<Joint> factors = walked_factors(j, t.from);
    if (factors.empty()) {
      model.joints.push_back({name, "fixed", parent, child, at, Vec3::UnitZ(), std::nullopt, ""});
      continue;
    }
    std::string comment;
    if (s.pair == LowerPair::helical) {
      std::ostringstream c;
      c << "helical pair of pitch " << s.pitch << " per turn (URDF has none): written as revolute; the JSON chain has it exactly";
      comment = c.str();
    } else if (factors.size() > 1) {
      comment = std::string(to_string(s.pair)) + " pair as " + std::to_string(factors.size()) + " joints through massless links";
    }
    // Every factor's axis passes through the joint's origin (or is a slide): the massless links
    // sit there too.
    std::string from = parent;
    for (std::size_t f = 0; f < factors.size(); ++f) {
      const bool last = f + 1 == factors.size();
      const std::string to = last ? child : name + "_link" + std::to_string(f + 1);
      if (!last) model.links.push_back({to, "", Vec3::Zero()});
      const Joint& jt = factors[f];
      const bool slide = jt.type == JointType::prismatic;
      const Vec3 axis = slide ? Vec3(jt.screw.v()) : Vec3(jt.screw.omega());
      // A helical factor free both ways is written as a continuous revolute joint, as URDF has none.
      const std::string type = slide ? "prismatic" : std::isinf(jt.lower) && std::isinf(jt.upper) ? "continuous" : "revolute";
      const auto limits = type == "continuous" ? std::nullopt : std::make_optional(std::make_pair(jt.lower, jt.upper));
      model.joints.push_back({factors.size() > 1 ? name + "_" + std::to_string(f + 1) : name, type, from, to, f == 0 ? at : Vec3::Zero(), axis,
                              limits, f == 0 ? comment : ""});
      from = to;
    }
  }
  for (const JointLoop& l : g.loops) {
    std::string cycle;
    for (int q : l.parts) cycle += (cycle.empty() ? "" : " ") + link_name(std::size_t(q));
    model.comment += "; URDF holds trees only: left out joint_" + std::to_string(joints[l.closing].parent) + "_" +
                     std::to_string(joints[l.closing].child) + ", which closes the loop " + cycle;
  }
  for (int q : g.unreached) model.comment += "; part" + std::to_string(q) + " is joined to part0 by no joint: left out";
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (i == std::size_t(g.base) || g.reached_by[i] >= 0)
      model.links.push_back({link_name(i), i < meshes.size() ? meshes[i] : std::filesystem::absolute(parts[i].path).string(), -origin_of[i]});
  return parsers::urdf_xml(model);
}

std::vector<std::string> urdf_meshes(const std::vector<Part>& parts, const std::string& urdf_path) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  const fs::path urdf = fs::absolute(urdf_path);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Part& p = parts[i];
    if (p.node.empty() && (p.format == "stl" || p.format == "dae")) {
      out.push_back(fs::absolute(p.path).string());
      continue;
    }
    const fs::path file = urdf.parent_path() / (urdf.stem().string() + "_part" + std::to_string(i) + ".stl");
    try {
      io::write_stl_binary(file.string(), p.mesh);
    } catch (const std::exception& e) {
      throw LoadError(file.string(), std::string("cannot write the part's mesh for the URDF: ") + e.what());
    }
    out.push_back(file.string());
  }
  return out;
}

std::vector<Part> assembly_of(std::vector<Part> loaded, const PartOptions& options, bool split_bodies) {
  std::vector<Part> parts;
  for (Part& p : loaded) {
    if (p.kind != PartKind::mesh) throw LoadError(p.path, "joints need meshes (a point cloud has no inside to test contact against)");
    if (!split_bodies) {
      parts.push_back(std::move(p));
      continue;
    }
    for (Part& b : pipeline::split_bodies(p, options)) parts.push_back(std::move(b));
  }
  if (parts.size() < 2) throw std::invalid_argument("joints need two parts or more (" + std::to_string(parts.size()) + " read)");
  return parts;
}

std::vector<Part> load_assembly(const std::vector<std::string>& files, const PartOptions& options, bool split_bodies) {
  std::vector<Part> parts;
  for (const std::string& f : files)
    for (Part& p : load_parts(f, options)) parts.push_back(std::move(p));
  return assembly_of(std::move(parts), options, split_bodies);
}

}  // namespace reuleaux::assembly
