#include <reuleaux/report/group_report.hpp>
#include <reuleaux/report/format.hpp>
#include <reuleaux/lie/describe.hpp>

#include <cmath>
#include <sstream>

namespace reuleaux::report {
namespace {

using nlohmann::json;

json deviation_json(const Deviation& d) { return {{"rms", d.rms}, {"p99", d.p99}, {"max", d.max}, {"judged", d.judged}}; }

json breaking_json(const std::vector<BreakingRegion>& regions) {
  json a = json::array();
  for (const BreakingRegion& r : regions)
    a.push_back({{"area_fraction", r.area_fraction},
                 {"center", vec(r.center)},
                 {"radius", r.radius},
                 {"deviation", r.deviation},
                 {"patch", r.patch < 0 ? json(nullptr) : json(r.patch)}});
  return a;
}

json transform_json(const Eigen::Matrix4d& m) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(m(r, c));
  return a;
}

json element_json(const SymmetryElement& e) {
  json j = {{"kind", to_string(e.kind)}, {"order", e.order}, {"transform", transform_json(e.transform)}};
  switch (e.kind) {
    case ElementKind::rotation:
    case ElementKind::rotoreflection:
      j["axis"] = {{"point", vec(e.point)}, {"direction", vec(e.direction)}}, j["angle_deg"] = e.angle * 180 / M_PI;
      break;
    case ElementKind::mirror: j["normal"] = vec(e.direction), j["point"] = vec(e.point); break;
    case ElementKind::inversion: j["center"] = vec(e.point); break;
  }
  j["deviation"] = deviation_json(e.deviation);
  j["breaking"] = breaking_json(e.breaking);
  return j;
}

std::string percent(double fraction) { return fmt(fraction < 0.001 ? "%.2g" : "%.2f", 100 * fraction) + " %"; }

/// "broken on 2.8 % of the surface: near (12, 0, 30) (patch 3); …" or empty.
std::string breaking_words(const std::vector<BreakingRegion>& regions) {
  if (regions.empty()) return {};
  double area = 0;
  for (const BreakingRegion& r : regions) area += r.area_fraction;
  std::string s = "broken on " + percent(area) + " of the surface: ";
  for (std::size_t i = 0; i < regions.size() && i < 3; ++i) {
    s += (i ? "; " : "") + percent(regions[i].area_fraction) + " near " + format_vector(regions[i].center, 4);
    if (regions[i].patch >= 0) s += " (patch " + std::to_string(regions[i].patch) + ")";
  }
  if (regions.size() > 3) s += "; …";
  return s;
}

std::string deviation_words(const Deviation& d) {
  return "deviation p99 " + percent(d.p99) + ", RMS " + percent(d.rms) + ", max " + percent(d.max) + " of the diameter";
}

/// A continuous pair with its finite motions' deviation; null for none.
json continuous_json(const ContinuousSymmetry& c) {
  if (c.pair == LowerPair::none) return nullptr;
  json k = {{"class", to_string(c.pair)}, {"exact", c.exact}};
  switch (c.pair) {
    case LowerPair::prismatic: k["direction"] = vec(c.direction); break;
    case LowerPair::spherical: k["center"] = vec(c.point); break;
    case LowerPair::planar: k["normal"] = vec(c.direction), k["point"] = vec(c.point); break;
    default: k["axis"] = {{"point", vec(c.point)}, {"direction", vec(c.direction)}};
  }
  if (c.pair == LowerPair::helical) k["pitch"] = c.pitch;
  k["deviation"] = deviation_json(c.deviation);
  k["breaking"] = breaking_json(c.breaking);
  return k;
}

}  // namespace

json group_json(const SymmetryGroup& g, double max_deviation) {
  json j = {{"name", g.name},   {"order", g.order},        {"diameter", g.diameter},    {"max_deviation", max_deviation},
            {"bound", g.bound}, {"center", vec(g.center)}, {"candidates", g.candidates}};
  j["continuous"] = continuous_json(g.continuous);
  j["continuous_rejected"] = continuous_json(g.rejected);
  json gens = json::array(), elements = json::array(), improper = json::array();
  for (const GroupGenerator& q : g.generators)
    gens.push_back({{"axis", {{"point", vec(q.point)}, {"direction", vec(q.direction)}}}, {"order", q.order}});
  for (const SymmetryElement& e : g.elements) elements.push_back(element_json(e));
  for (const SymmetryElement& e : g.improper) improper.push_back(element_json(e));
  j["generators"] = gens, j["elements"] = elements, j["improper"] = improper;
  return j;
}

std::string group_text(const SymmetryGroup& g, const std::string& unit) {
  std::ostringstream o;
  o << "  group:     " << g.name;
  if (g.continuous.pair == LowerPair::none) o << " (" << g.order << (g.order == 1 ? " element" : " rotations") << ")";
  o << " up to " << percent(g.bound) << " of the diameter " << fmt("%.5g", g.diameter) << " " << unit << " (99 % of the surface within)\n";
  const std::string pad = "             ";
  const ContinuousSymmetry& c = g.continuous;
  if (c.pair != LowerPair::none) {
    o << pad << to_string(c.pair);
    if (c.pair == LowerPair::prismatic)
      o << " along " << format_vector(c.direction, 4);
    else if (c.pair == LowerPair::spherical)
      o << " about " << format_vector(c.point, 4);
    else
      o << " about the axis through " << format_vector(c.point, 4) << " along " << format_vector(c.direction, 4);
    if (c.pair == LowerPair::helical) o << ", pitch " << fmt("%.5g", c.pitch) << " " << unit;
    o << (c.exact ? "" : " (up to details; the decision's tolerance rejects it)") << ": " << deviation_words(c.deviation) << "\n";
    if (const std::string b = breaking_words(c.breaking); !b.empty()) o << pad << "  " << b << "\n";
  }
  if (const ContinuousSymmetry& r = g.rejected; r.pair != LowerPair::none) {
    if (r.deviation.judged < 0.5)
      o << pad << "the decision's " << to_string(r.pair) << " cannot be confirmed at finite motions: only " << percent(r.deviation.judged)
        << " of the moved surface lands where the surface was sampled\n";
    else
      o << pad << "the decision's " << to_string(r.pair) << " does not hold at finite motions (" << deviation_words(r.deviation)
        << "): a symmetry of small motions only\n";
  }
  for (const GroupGenerator& q : g.generators) {
    // The generator's element: the rotation by 2π / order about its axis, measured on the full measure.
    o << pad << (q.order == 2 ? std::string("half-turn") : "C" + std::to_string(q.order) + " rotation") << " about the axis through "
      << format_vector(q.point, 4) << " along " << format_vector(q.direction, 4) << "\n";
  }
  if (!g.elements.empty()) {
    const auto worst =
        std::max_element(g.elements.begin(), g.elements.end(), [](const auto& a, const auto& b) { return a.deviation.p99 < b.deviation.p99; });
    o << pad << g.elements.size() << (g.elements.size() == 1 ? " element" : " elements") << " besides the identity, worst "
      << deviation_words(worst->deviation) << "\n";
    if (const std::string b = breaking_words(worst->breaking); !b.empty()) o << pad << "  worst " << b << "\n";
  }
  if (!g.improper.empty()) {
    int mirrors = 0, rotoreflections = 0, inversions = 0;
    for (const SymmetryElement& e : g.improper)
      mirrors += e.kind == ElementKind::mirror, rotoreflections += e.kind == ElementKind::rotoreflection,
          inversions += e.kind == ElementKind::inversion;
    o << pad << "improper: ";
    std::string sep;
    if (mirrors) o << mirrors << (mirrors == 1 ? " mirror plane" : " mirror planes"), sep = ", ";
    if (rotoreflections) o << sep << rotoreflections << (rotoreflections == 1 ? " rotoreflection" : " rotoreflections"), sep = ", ";
    if (inversions) o << sep << "the inversion through " << format_vector(g.center, 4);
    o << " (the part is achiral)\n";
  } else if (g.continuous.pair != LowerPair::spherical) {
    o << pad << "improper: none found (the part is chiral up to details)\n";
  }
  return o.str();
}

json symmetries_json(const pipeline::Result& r) {
  json j = {{"schema", "reuleaux/symmetries-1"}, {"ok", r.ok()}, {"error", r.ok() ? json(nullptr) : json(r.error)}};
  set_file_fields(j, r.file, file_identity(r.file));
  if (!r.ok() || !r.group || !r.analysis || !r.part) return j;
  j["unit"] = r.part->unit_in_metres ? json(unit_name(r.part->unit_in_metres)) : json(nullptr);
  j["class"] = to_string(r.analysis->symmetry().pair);
  j["group"] = group_json(*r.group, r.options.group_options.max_deviation);
  j["timing_ms"] = {{"load", r.timing.load}, {"normals", r.timing.normals}, {"analysis", r.timing.analysis}, {"group", r.timing.group}};
  return j;
}

std::string symmetries_text(const pipeline::Result& r) {
  std::ostringstream o;
  o << r.file << "\n";
  if (!r.ok() || !r.group) {
    o << "  error: " << r.error << "\n";
    return o.str();
  }
  o << group_text(*r.group, unit_name(r.part->unit_in_metres));
  o << "  time:      " << fmt("%.1f", r.timing.load + r.timing.normals + r.timing.analysis) << " ms to analyse, " << fmt("%.1f", r.timing.group)
    << " ms for the group (" << r.group->candidates << " maps screened)\n";
  return o.str();
}

json bop_model_info(const pipeline::Result& r) {
  if (!r.ok() || !r.part || !r.group) return {{"error", r.error.empty() ? std::string("no group") : r.error}};
  const pipeline::Part& p = *r.part;
  const Eigen::Matrix3Xd& v = p.kind == pipeline::PartKind::mesh ? p.mesh.vertices : p.samples.points;
  const Eigen::Vector3d lo = v.rowwise().minCoeff(), hi = v.rowwise().maxCoeff();
  const SymmetryGroup& g = *r.group;
  json j = {{"diameter", g.diameter},    {"min_x", lo.x()},           {"min_y", lo.y()},          {"min_z", lo.z()},
            {"size_x", hi.x() - lo.x()}, {"size_y", hi.y() - lo.y()}, {"size_z", hi.z() - lo.z()}};
  const ContinuousSymmetry& c = g.continuous;
  if (c.pair == LowerPair::revolute || c.pair == LowerPair::cylindrical) {
    j["symmetries_continuous"] = json::array({{{"axis", vec(c.direction)}, {"offset", vec(c.point)}}});
  } else if (c.pair == LowerPair::spherical) {
    json axes = json::array();
    for (int k = 0; k < 3; ++k) axes.push_back({{"axis", vec(Eigen::Vector3d::Unit(k))}, {"offset", vec(c.point)}});
    j["symmetries_continuous"] = axes;
  }
  if (!g.elements.empty()) {
    json d = json::array();
    for (const SymmetryElement& e : g.elements) d.push_back(transform_json(e.transform));
    j["symmetries_discrete"] = d;
  }
  return j;
}

}  // namespace reuleaux::report
