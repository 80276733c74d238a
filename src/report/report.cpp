#include <reuleaux/report/report.hpp>
#include <reuleaux/lie/describe.hpp>

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/group_report.hpp>

#include <reuleaux/lie/screw.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace reuleaux::report {
namespace {

using nlohmann::json;

const char* pair_in_words(LowerPair p) {
  switch (p) {
    case LowerPair::none: return "no continuous symmetry";
    case LowerPair::revolute: return "surface of revolution (revolute pair)";
    case LowerPair::prismatic: return "extrusion (prismatic pair)";
    case LowerPair::helical: return "helical surface (helical pair)";
    case LowerPair::cylindrical: return "circular cylinder (cylindrical pair)";
    case LowerPair::spherical: return "sphere (spherical pair)";
    case LowerPair::planar: return "plane (planar pair)";
    case LowerPair::insufficient: return "cannot decide (insufficient data)";
  }
  return "?";
}

std::string unit_name(const pipeline::Part& p) { return report::unit_name(p.unit_in_metres); }

json patch_json(const Patch& p) {
  json j = {{"id", p.id},
            {"class", to_string(p.symmetry.pair)},
            {"surface", to_string(p.surface)},
            {"area", p.area},
            {"area_fraction", p.area_fraction},
            {"count", p.count},
            {"rms_angle", p.rms_angle}};
  put_pair_parameters(j, p.symmetry.pair, p.symmetry);
  if (p.symmetry.pair == LowerPair::revolute) j["axis"] = {{"point", vec(p.symmetry.axis_point)}, {"direction", vec(p.symmetry.axis_direction)}};
  if (p.surface == SurfaceType::cone) j["half_angle"] = p.half_angle;
  if (p.surface == SurfaceType::torus) j["minor_radius"] = p.minor_radius, j["major_radius"] = p.major_radius;
  j["centroid"] = vec(p.centroid);
  j["neighbors"] = p.neighbors;
  if (!p.cad_type.empty()) j["cad_type"] = p.cad_type, j["cad_faces"] = p.cad_faces;
  return j;
}

json feature_json(const Feature& f) {
  json j = {{"relation", f.relation}, {"class", to_string(f.symmetry.pair)}, {"patches", f.patches}};
  put_pair_parameters(j, f.symmetry.pair, f.symmetry);
  j["rotational_order"] = f.rotational_order;
  if (f.rotational_order > 1) j["rotation_axis"] = {{"point", vec(f.order_axis_point)}, {"direction", vec(f.order_axis_direction)}};
  return j;
}

/// "cylinder r 1.5 about (0, 0, 1) through (0, 0, 0)", the parameters of a patch in a few words.
std::string patch_in_words(const Patch& p, const std::string& u) {
  const Symmetry& s = p.symmetry;
  std::string out = to_string(p.surface);
  const std::string axis = " about the axis through " + format_vector(s.axis_point, 4) + " along " + format_vector(s.axis_direction, 4);
  switch (p.surface) {
    case SurfaceType::plane: return out + ", normal " + format_vector(s.normal, 4) + " through " + format_vector(s.point, 4);
    case SurfaceType::sphere: return out + " of radius " + fmt("%.4g", s.radius) + " " + u + " centred at " + format_vector(s.center, 4);
    case SurfaceType::cylinder: return out + " of radius " + fmt("%.4g", s.radius) + " " + u + axis;
    case SurfaceType::cone: return out + " of half-angle " + fmt("%.3g", p.half_angle * 180 / M_PI) + "°" + axis;
    case SurfaceType::torus: return out + " of tube radius " + fmt("%.4g", p.minor_radius) + " " + u + axis;
    case SurfaceType::revolution: return "surface of revolution" + axis;
    case SurfaceType::extrusion: return out + " along " + format_vector(s.direction, 4);
    case SurfaceType::helical: return out + " surface of pitch " + fmt("%.5g", s.pitch) + " " + u + " per turn" + axis;
    case SurfaceType::free: return "free-form (no continuous symmetry)";
  }
  return out;
}

}  // namespace

namespace {

/// The analysis fields of schema reuleaux/analysis-1, from `frame` to `check`.
json analysis_json(const Analysis& a, double tolerance) {
  json j;
  const Symmetry& s = a.symmetry();
  j["frame"] = {{"centroid", vec(a.moments.frame.centroid)}, {"scale", a.moments.frame.scale}, {"area", a.moments.frame.area}};
  j["tolerance"] = tolerance;
  j["tolerance_effective"] = a.classification.tolerance;
  json spec = json::array(), corr = json::array();
  for (int i = 0; i < 6; ++i) {
    spec.push_back(a.classification.spectrum.rms_angle()(i));
    corr.push_back(a.classification.corrected_rms_angle(i));
  }
  j["spectrum"] = spec;
  j["spectrum_corrected"] = corr;
  j["noise_rms_angle"] = a.classification.noise_rms_angle;
  json sym = {{"class", to_string(s.pair)}, {"dof", s.dof()}, {"margin", s.margin}, {"residual", s.residual}};
  if (!s.reason.empty()) sym["reason"] = s.reason;
  put_pair_parameters(sym, s.pair, s);
  json tw = json::array();
  for (const auto& t : s.twists) tw.push_back(vec6(t));
  sym["twists"] = tw;
  j["symmetry"] = sym;
  j["grippable"] = s.pair == LowerPair::insufficient ? json(nullptr) : json(a.grippable());
  json inv = json::array();
  for (std::size_t i = 0; i < s.twists.size(); ++i)
    inv.push_back({{"kind", motion_kind(s.twists[i])},
                   {"twist", vec6(s.twists[i])},
                   {"rms_angle", s.twist_rms_angle[i]},
                   {"rms_angle_corrected", s.twist_rms_angle[i]},
                   {"rms_angle_measured", a.moments.rms_angle(s.twists[i])},
                   {"description", describe(s.twists[i], 4, a.moments.frame.centroid)}});
  j["invisible_motions"] = inv;
  json weak = json::array();
  for (std::size_t i = std::size_t(s.dof()); i < a.classification.weak_motions.size(); ++i) {
    const WeakMotion& w = a.classification.weak_motions[i];
    weak.push_back({{"kind", motion_kind(w.twist)},
                    {"twist", vec6(w.twist)},
                    {"rms_angle", w.rms_angle},
                    {"rms_angle_corrected", w.corrected},
                    {"description", describe(w.twist, 4, a.moments.frame.centroid, a.moments.frame.scale)}});
  }
  j["weak_motions"] = weak;
  json checks = json::array();
  for (const auto& c : a.checks)
    checks.push_back({{"twist", vec6(c.twist)},
                      {"steps", c.steps},
                      {"distance", c.distance},
                      {"inside", c.inside},
                      {"floor_ratio", c.floor_ratio},
                      {"passed", c.passed}});
  j["check"] = {{"ran", a.checked}, {"motions", checks}, {"demoted_from", a.demoted_from.empty() ? json(nullptr) : json(a.demoted_from)}};
  return j;
}

}  // namespace

json to_json(const pipeline::Result& r) {
  const pipeline::PipelineOptions& options = r.options;
  json j;
  j["schema"] = "reuleaux/analysis-1";
  j["ok"] = r.ok();
  j["error"] = r.ok() ? json(nullptr) : json(r.error);
  set_file_fields(j, r.file, file_identity(r.file));
  j["timing_ms"] = {{"load", r.timing.load}, {"normals", r.timing.normals}, {"analysis", r.timing.analysis}};
  if (!r.part || !r.analysis) return j;
  const pipeline::Part& p = *r.part;
  const Analysis& a = *r.analysis;
  j["input"] = {{"kind", pipeline::to_string(p.kind)},
                {"format", p.format},
                {"vertices", p.vertices},
                {"faces", p.faces},
                {"points", p.points},
                {"normals", pipeline::to_string(p.normals)},
                {"degenerate_faces", p.degenerate_faces},
                {"dropped_points", p.dropped_points},
                {"repaired", {{"faces_flipped", p.faces_flipped}, {"t_junctions_split", p.t_junctions_split}}},
                {"boundary_edges", p.kind == pipeline::PartKind::mesh ? json(p.boundary_edges) : json(nullptr)},
                {"closed", p.kind == pipeline::PartKind::mesh ? json(p.closed) : json(nullptr)},
                {"unit", p.unit_in_metres ? json(unit_name(p)) : json(nullptr)}};
  if (p.kind == pipeline::PartKind::points && p.normals == pipeline::NormalSource::estimated)
    j["input"]["noise"] = {{"model", p.viewpoint ? "depth camera" : "independent"},
                           {"viewpoint", p.viewpoint ? vec(*p.viewpoint) : json(nullptr)},
                           {"normal_error_over_model", p.samples.structured_noise},
                           {"position_noise", p.samples.position_noise}};
  if (p.cad) {
    // What the B-rep holds, beside the tessellation counted above: its faces by CAD type.
    std::map<std::string, int> types;
    for (const io::CadFace& f : p.cad->faces) ++types[io::to_string(f.type)];
    j["input"]["cad"] = {{"faces", p.cad->faces.size()},    {"face_types", types},           {"samples", p.cad->samples.size()},
                         {"deflection", p.cad->deflection}, {"file_unit", p.cad->file_unit}, {"instances", p.cad->parts.size()}};
  }
  j.update(analysis_json(a, options.analysis.classify.tolerance));
  if (r.segmentation) {
    json patches = json::array(), features = json::array();
    for (const Patch& q : r.segmentation->patches) patches.push_back(patch_json(q));
    for (const Feature& f : r.segmentation->features) features.push_back(feature_json(f));
    j["patches"] = patches;
    j["features"] = features;
    j["timing_ms"]["patches"] = r.timing.patches;
  }
  if (r.group) {
    j["group"] = group_json(*r.group, options.group_options.max_deviation);
    j["timing_ms"]["group"] = r.timing.group;
  }
  return j;
}

namespace {

/// For a rotation about an axis far from the part (over 3 RMS radii from the centroid), what the
/// motion is over the part: the velocity ω × (c − u) at the centroid, nearly the same everywhere
/// on it, so the data tells it from a slide only by the path's curvature. Empty for a near axis.
std::string far_axis_words(const Symmetry& s, const Frame& frame) {
  const Eigen::Vector3d d = s.axis_direction.normalized(), r = frame.centroid - s.axis_point;
  const double distance = (r - r.dot(d) * d).norm();
  if (!(frame.scale > 0) || distance <= 3 * frame.scale) return "";
  return "(the axis is " + fmt("%.3g", distance / frame.scale) + " RMS radii from the centroid: over the part the motion is nearly a slide along " +
         format_vector(d.cross(r).normalized(), 4) + ")";
}

/// The analysis lines of the text report, from the symmetry to the check.
/// `tolerance`: the one asked for (the options'), said when no decision was made.
void put_analysis_text(std::ostream& o, const Analysis& a, const std::string& u, double tolerance, bool whole_part = true) {
  const Symmetry& s = a.symmetry();
  o << "  symmetry:  " << pair_in_words(s.pair);
  if (!s.reason.empty()) o << " — " << s.reason;
  o << "\n";
  switch (s.pair) {
    case LowerPair::revolute:
    case LowerPair::helical:
    case LowerPair::cylindrical:
      o << "  axis:      through " << format_vector(s.axis_point) << " along " << format_vector(s.axis_direction) << "\n";
      if (const std::string far = far_axis_words(s, a.moments.frame); !far.empty()) o << "             " << far << "\n";
      if (s.pair == LowerPair::helical)
        o << "  pitch:     " << fmt("%.6g", s.pitch) << " " << u << " per turn, " << (s.pitch > 0 ? "right" : "left") << "-handed\n";
      if (s.pair == LowerPair::cylindrical) o << "  radius:    " << fmt("%.6g", s.radius) << " " << u << "\n";
      break;
    case LowerPair::prismatic: o << "  direction: " << format_vector(s.direction) << "\n"; break;
    case LowerPair::spherical: o << "  centre:    " << format_vector(s.center) << ", radius " << fmt("%.6g", s.radius) << " " << u << "\n"; break;
    case LowerPair::planar: o << "  plane:     normal " << format_vector(s.normal) << " through " << format_vector(s.point) << "\n"; break;
    default: break;
  }
  if (!whole_part) {
    // A view's symmetry says what the camera cannot see, not what fingers can hold.
  } else if (s.pair == LowerPair::insufficient) {
    o << "  grippable: unknown\n";
  } else if (a.grippable()) {
    o << "  grippable: yes — no motion slides the surface along itself, so frictionless fingers can hold it (first order)\n";
  } else {
    o << "  grippable: no — frictionless fingers cannot stop the motion" << (s.dof() > 1 ? "s" : "") << " below, and a camera cannot see "
      << (s.dof() > 1 ? "them" : "it") << "\n";
  }
  const double noise = a.classification.noise_rms_angle;
  for (std::size_t i = 0; i < s.twists.size(); ++i) {
    o << "  invisible: " << describe(s.twists[i], 4, a.moments.frame.centroid) << "  [" << fmt("%.2g", s.twist_rms_angle[i]) << " rad";
    // A motion is free when its corrected value is; when what was measured is under the noise
    // itself, the data cannot tell it from a weakly resisted one, and the reader should know.
    if (noise > 0) {
      const double measured = a.moments.rms_angle(s.twists[i]);
      o << "; measured " << fmt("%.2g", measured)
        << (measured < noise ? ", under the normal noise " + fmt("%.2g", noise) + ": within the noise" : "");
    }
    o << "]\n";
  }
  // The values the decision compares with the tolerance, as the JSON's spectrum_corrected and
  // the HTML page show them; the measured ones beside when noise was subtracted.
  const Classification& k = a.classification;
  const bool corrected = noise > 0;
  o << "  spectrum:  sqrt(λ) =";
  for (int i = 0; i < 6; ++i) o << " " << fmt("%.3g", corrected ? k.corrected_rms_angle(i) : k.spectrum.rms_angle()(i));
  o << " rad";
  if (corrected) {
    o << " after subtracting the normal noise " << fmt("%.3g", k.noise_rms_angle) << " rad (measured:";
    for (int i = 0; i < 6; ++i) o << " " << fmt("%.3g", k.spectrum.rms_angle()(i));
    o << ")";
  }
  if (s.pair == LowerPair::insufficient)
    o << "\n             (tolerance " << fmt("%.3g", tolerance) << "; no decision, so no margin: " << s.reason << ")\n";
  else
    o << "\n             (tolerance " << fmt("%.3g", k.tolerance) << ", margin " << fmt("%.3g", s.margin) << ")\n";
  const auto& weak = a.classification.weak_motions;
  if (std::size_t(s.dof()) < weak.size()) {
    const WeakMotion& w = weak[std::size_t(s.dof())];
    o << "  weakest constrained: " << describe(w.twist, 4, a.moments.frame.centroid, a.moments.frame.scale) << "  [" << fmt("%.3g", w.corrected)
      << " rad]\n";
  }
  if (a.checked) {
    // One line per motion moved, named as the invisible motions are.
    for (const auto& c : a.checks)
      o << "  check:     " << (c.passed ? "pass" : "FAIL") << ", " << describe(c.twist, 4, a.moments.frame.centroid) << " moves the surface "
        << fmt("%.2g", c.distance) << " of the RMS radius off itself"
        << (c.floor_ratio > 0 ? "; turned wide, " + fmt("%.3g", c.floor_ratio) + " × the noise floor's mean square" : std::string()) << "\n";
    if (!a.demoted_from.empty()) o << "  check:     demoted from " << a.demoted_from << "\n";
  }
}

}  // namespace

std::string to_text(const pipeline::Result& r) {
  std::ostringstream o;
  o << r.file << "\n";
  if (!r.ok()) {
    o << "  error: " << r.error << "\n";
    return o.str();
  }
  const pipeline::Part& p = *r.part;
  const Analysis& a = *r.analysis;
  const std::string u = unit_name(p);
  o << "  input:     " << pipeline::to_string(p.kind) << " (" << p.format << "), ";
  if (p.cad)
    o << p.cad->faces.size() << " B-rep faces sampled exactly (" << p.cad->samples.size() << " samples), tessellated into " << p.faces
      << " triangles at deflection " << fmt("%.3g", p.cad->deflection) << " " << u << (p.closed ? ", closed" : ", open")
      << (p.cad->file_unit.empty() ? "" : ", file unit " + p.cad->file_unit);
  else if (p.kind == pipeline::PartKind::mesh)
    o << p.faces << " faces, " << p.vertices << " vertices" << (p.closed ? ", closed" : ", open");
  else
    o << p.points << " points";
  o << ", normals " << pipeline::to_string(p.normals);
  if (p.degenerate_faces) o << ", " << p.degenerate_faces << (p.cad ? " degenerate triangles" : " degenerate faces") << " dropped";
  if (p.dropped_points) o << ", " << p.dropped_points << " points dropped";
  if (p.faces_flipped) o << ", " << p.faces_flipped << " faces re-wound outward";
  if (p.t_junctions_split) o << ", " << p.t_junctions_split << " T-junctions closed";
  if (p.kind == pipeline::PartKind::points && p.normals == pipeline::NormalSource::estimated) {
    o << "\n  noise:     position " << fmt("%.3g", p.samples.position_noise) << " " << u;
    if (p.viewpoint)
      o << "; a depth camera at " << format_vector(*p.viewpoint) << ": its normals' error measured on its smooth regions, "
        << fmt("%.3g", p.samples.structured_noise) << " × the variance independent noise would give";
    else
      o << " (independent noise assumed; --sensor depth for a depth camera's cloud)";
  }
  o << "\n  frame:     centroid " << format_vector(a.moments.frame.centroid) << ", RMS radius " << fmt("%.6g", a.moments.frame.scale) << " " << u
    << "\n";
  put_analysis_text(o, a, u, r.options.analysis.classify.tolerance);
  if (r.segmentation) {
    const Segmentation& g = *r.segmentation;
    o << "  patches:   " << g.patches.size() << ", " << g.features.size() << " features\n";
    for (const Feature& f : g.features) {
      o << "  feature:   " << f.relation << " (" << f.patches.size() << " patches: ";
      for (std::size_t i = 0; i < f.patches.size(); ++i) o << (i ? ", " : "") << f.patches[i];
      o << ") — " << pair_in_words(f.symmetry.pair);
      if (f.symmetry.pair == LowerPair::helical) o << ", pitch " << fmt("%.5g", f.symmetry.pitch) << " " << u;
      if (f.rotational_order > 1)
        o << "; repeats " << f.rotational_order << " times about the axis through " << format_vector(f.order_axis_point, 4) << " along "
          << format_vector(f.order_axis_direction, 4);
      o << "\n";
    }
    const std::size_t shown = std::min<std::size_t>(g.patches.size(), 12);
    for (std::size_t i = 0; i < shown; ++i) {
      const Patch& q = g.patches[i];
      o << "  patch " << q.id << ":" << std::string(q.id < 10 ? 4 : 3, ' ') << fmt("%.1f", 100 * q.area_fraction) << " % of the area, "
        << patch_in_words(q, u) << "  [" << fmt("%.2g", q.rms_angle) << " rad]";
      if (!q.cad_type.empty()) o << "  CAD: " << q.cad_faces.size() << (q.cad_faces.size() == 1 ? " face, " : " faces, ") << q.cad_type;
      o << "\n";
    }
    if (shown < g.patches.size()) o << "  …          " << g.patches.size() - shown << " smaller patches in the JSON output\n";
  }
  if (r.group) o << group_text(*r.group, u);
  o << "  time:      load " << fmt("%.1f", r.timing.load) << " ms, normals " << fmt("%.1f", r.timing.normals) << " ms, analysis "
    << fmt("%.1f", r.timing.analysis) << " ms";
  if (r.segmentation) o << ", patches " << fmt("%.1f", r.timing.patches) << " ms";
  if (r.group) o << ", group " << fmt("%.1f", r.timing.group) << " ms";
  o << "\n";
  return o.str();
}

std::string write_patch_labels(const std::string& path, const pipeline::Result& r) {
  if (!r.segmentation || !r.part) return path + ": no segmentation to write (option patches)";
  std::ofstream out(path);
  if (!out) return path + ": cannot write the patch labels";
  const auto& labels = r.segmentation->labels;
  out << "# reuleaux patch labels for " << r.file << ": " << r.segmentation->patches.size() << " patches (ids as in the JSON's patches[])\n";
  if (r.part->kind == pipeline::PartKind::mesh) {
    out << "# one patch id per face, in the order of the faces as analysed (" << labels.size() << ")\n";
    for (int l : labels) out << l << "\n";
  } else if (r.part->source_index.size() == labels.size()) {
    // Per point of the file, in its order: a scalar field for the file as it is.
    std::vector<int> per_point(r.part->points + r.part->dropped_points, -1);
    for (std::size_t i = 0; i < labels.size(); ++i) per_point[std::size_t(r.part->source_index[i])] = labels[i];
    out << "# one patch id per point of the file, in its order (" << per_point.size() << "); -1: no patch, or dropped at load\n";
    for (int l : per_point) out << l << "\n";
  } else {
    out << "# x y z patch_id per point as analysed (" << labels.size() << "); -1: no patch\n";
    const Eigen::Matrix3Xd& p = r.part->samples.points;
    char buf[128];
    for (std::size_t i = 0; i < labels.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %d\n", p(0, Eigen::Index(i)), p(1, Eigen::Index(i)), p(2, Eigen::Index(i)), labels[i]);
      out << buf;
    }
  }
  out.close();
  return out ? "" : path + ": writing the patch labels failed";
}

namespace {
/// A patch's colour: hues a golden angle apart, so that neighbouring ids differ; grey for none.
std::array<unsigned char, 3> patch_colour(int id) {
  if (id < 0) return {160, 160, 160};
  const double h = std::fmod(id * 0.618033988749895, 1.0) * 6, v = 0.92, sat = 0.65;
  const int k = int(h);
  const double f = h - k, p = v * (1 - sat), q = v * (1 - sat * f), t = v * (1 - sat * (1 - f));
  const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  return {(unsigned char)(255 * rgb[k % 6][0]), (unsigned char)(255 * rgb[k % 6][1]), (unsigned char)(255 * rgb[k % 6][2])};
}
}  // namespace

std::string write_patch_mesh(const std::string& path, const pipeline::Result& r) {
  if (!r.segmentation || !r.part) return path + ": no segmentation to write (option patches)";
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".ply" && ext != ".obj") return path + ": the patch mesh is written as .ply or .obj";
  const pipeline::Part& part = *r.part;
  const std::vector<int>& labels = r.segmentation->labels;
  const bool mesh = part.kind == pipeline::PartKind::mesh;
  if (ext == ".obj") {
    if (!mesh) return path + ": a point cloud's patches are written as .ply";
    const std::filesystem::path mtl = std::filesystem::path(path).replace_extension(".mtl");
    std::ofstream m(mtl), o(path);
    if (!m || !o) return path + ": cannot write the patch mesh";
    o << "# reuleaux patches of " << r.file << "\nmtllib " << mtl.filename().string() << "\n";
    for (Eigen::Index v = 0; v < part.mesh.vertices.cols(); ++v)
      o << "v " << fmt("%.9g", part.mesh.vertices(0, v)) << " " << fmt("%.9g", part.mesh.vertices(1, v)) << " "
        << fmt("%.9g", part.mesh.vertices(2, v)) << "\n";
    std::map<int, std::vector<Eigen::Index>> faces;
    for (Eigen::Index f = 0; f < part.mesh.faces.cols(); ++f) faces[labels[std::size_t(f)]].push_back(f);
    for (const auto& [id, list] : faces) {
      const auto c = patch_colour(id);
      const std::string name = id < 0 ? "no_patch" : "patch_" + std::to_string(id);
      m << "newmtl " << name << "\nKd " << c[0] / 255.0 << " " << c[1] / 255.0 << " " << c[2] / 255.0 << "\n";
      o << "g " << name << "\nusemtl " << name << "\n";
      for (Eigen::Index f : list)
        o << "f " << part.mesh.faces(0, f) + 1 << " " << part.mesh.faces(1, f) + 1 << " " << part.mesh.faces(2, f) + 1 << "\n";
    }
    return m && o ? "" : path + ": writing the patch mesh failed";
  }
  std::ofstream o(path, std::ios::binary);
  if (!o) return path + ": cannot write the patch mesh";
  auto put = [&](auto x) { o.write(reinterpret_cast<const char*>(&x), sizeof x); };
  const Eigen::Matrix3Xd& points = mesh ? part.mesh.vertices : part.samples.points;
  o << "ply\nformat binary_little_endian 1.0\ncomment reuleaux patches; patch -1: none\nelement vertex " << points.cols()
    << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (!mesh) o << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int patch\n";
  if (mesh)
    o << "element face " << part.mesh.faces.cols()
      << "\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty int patch\n";
  o << "end_header\n";
  for (Eigen::Index v = 0; v < points.cols(); ++v) {
    put(points(0, v)), put(points(1, v)), put(points(2, v));
    if (!mesh) {
      const int id = std::size_t(v) < labels.size() ? labels[std::size_t(v)] : -1;
      const auto c = patch_colour(id);
      put(c[0]), put(c[1]), put(c[2]), put(std::int32_t(id));
    }
  }
  if (mesh)
    for (Eigen::Index f = 0; f < part.mesh.faces.cols(); ++f) {
      const int id = labels[std::size_t(f)];
      const auto c = patch_colour(id);
      put((unsigned char)3), put(std::int32_t(part.mesh.faces(0, f))), put(std::int32_t(part.mesh.faces(1, f))),
          put(std::int32_t(part.mesh.faces(2, f)));
      put(c[0]), put(c[1]), put(c[2]), put(std::int32_t(id));
    }
  o.close();
  return o ? "" : path + ": writing the patch mesh failed";
}

std::string labels_path(const std::string& folder, const std::string& file, const std::string& suffix) {
  std::filesystem::create_directories(folder);
  return (std::filesystem::path(folder) / (std::filesystem::path(file).filename().string() + suffix)).string();
}

namespace {

/// A joint factor's name without the joint's: "rotation", "translation", "x", …; "" for a 1-dof pair.
std::string factor_name(const Joint& f) { return f.name.empty() ? f.name : f.name.substr(1); }

}  // namespace

json joints_json(const std::vector<pipeline::Part>& parts, const std::vector<assembly::JointFound>& joints) {
  json j = {{"schema", "reuleaux/joints-1"}, {"ok", true}};
  json ps = json::array();
  for (const pipeline::Part& p : parts) ps.push_back({{"file", p.path}, {"node", p.node.empty() ? json(nullptr) : json(p.node)}});
  j["parts"] = ps;
  json js = json::array();
  for (const assembly::JointFound& f : joints) {
    const Symmetry& s = f.symmetry;
    json e = {{"parts", {f.parent, f.child}}, {"class", f.joint_class()}, {"dof", s.dof()}, {"contact_area", f.contact_area}, {"margin", s.margin}};
    e["contact_distance"] = f.contact_distance;
    e["clearance"] = {{"mean", f.clearance.mean}, {"min", f.clearance.min}, {"max", f.clearance.max}};
    e["interference"] = f.interference
                            ? json{{"depth", f.interference->depth}, {"volume", f.interference->volume}, {"press_fit", f.interference->press_fit}}
                            : json(nullptr);
    put_pair_parameters(e, s.pair, s);
    json tw = json::array();
    for (const auto& t : s.twists) tw.push_back(vec6(t));
    e["twists"] = tw;
    auto end = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    auto range = [&](const assembly::Range& r) { return json{{"min", end(r.min)}, {"max", end(r.max)}}; };
    e["range"] = s.dof() == 1 && !f.ranges.empty() ? range(f.ranges[0]) : json(nullptr);
    json fs = json::array();
    const std::vector<Joint> factors = assembly::joint_factors(s, "");
    for (std::size_t k = 0; k < factors.size(); ++k)
      fs.push_back({{"name", factor_name(factors[k])},
                    {"type", to_string(factors[k].type)},
                    {"screw", vec6(factors[k].screw)},
                    {"range", k < f.ranges.size() ? range(f.ranges[k]) : json(nullptr)}});
    e["factors"] = fs;
    js.push_back(e);
  }
  j["joints"] = js;
  const assembly::JointGraph g = assembly::joint_graph(parts.size(), joints);
  json loops = json::array();
  for (const assembly::JointLoop& l : g.loops) loops.push_back({{"closing_joint", l.closing}, {"parts", l.parts}});
  json tree = json::array();
  for (const assembly::TreeJoint& t : g.tree) tree.push_back(t.joint);
  j["tree"] = tree;
  j["loops"] = loops;
  j["unreached"] = g.unreached;
  return j;
}

std::string joints_text(const std::vector<pipeline::Part>& parts, const std::vector<assembly::JointFound>& joints) {
  std::ostringstream o;
  for (std::size_t i = 0; i < parts.size(); ++i)
    o << "part " << i << ": " << parts[i].path << (parts[i].node.empty() ? "" : " (node '" + parts[i].node + "')") << "\n";
  if (joints.empty()) o << "no two parts touch or fit with a clearance (option contact_distance)\n";
  for (const assembly::JointFound& f : joints) {
    const Symmetry& s = f.symmetry;
    if (f.interference) {
      o << "parts " << f.parent << " and " << f.child << (f.interference->press_fit ? " are a press fit (rigid): " : " interfere: ")
        << "their solids overlap by up to " << fmt("%.4g", f.interference->depth) << ", about " << fmt("%.3g", f.interference->volume)
        << " cubed units of volume; not a joint\n";
      continue;
    }
    o << "joint " << f.parent << "–" << f.child << ": " << f.joint_class();
    switch (s.pair) {
      case LowerPair::revolute:
      case LowerPair::cylindrical:
      case LowerPair::helical:
        o << " about the axis through " << format_vector(s.axis_point, 5) << " along " << format_vector(s.axis_direction, 5);
        if (s.pair == LowerPair::helical) o << ", pitch " << fmt("%.6g", s.pitch) << " per turn";
        break;
      case LowerPair::prismatic: o << " along " << format_vector(s.direction, 5); break;
      case LowerPair::spherical: o << " about " << format_vector(s.center, 5); break;
      case LowerPair::planar: o << " in the plane through " << format_vector(s.point, 5) << " with normal " << format_vector(s.normal, 5); break;
      default: break;
    }
    o << "; contact area " << fmt("%.4g", f.contact_area) << ", clearance " << fmt("%.3g", f.clearance.mean) << " (" << fmt("%.3g", f.clearance.min)
      << " to " << fmt("%.3g", f.clearance.max) << ")";
    const std::vector<Joint> factors = assembly::joint_factors(s, "");
    for (std::size_t k = 0; k < factors.size() && k < f.ranges.size(); ++k) {
      const char* unit = factors[k].type == JointType::prismatic ? "" : " rad";
      auto end = [&](double x) { return std::isfinite(x) ? fmt("%.4g", x) + unit : std::string(x < 0 ? "−∞" : "+∞"); };
      o << (k == 0 ? "; range " : ", ") << (factors.size() > 1 ? factor_name(factors[k]) + " " : "") << end(f.ranges[k].min) << " to "
        << end(f.ranges[k].max);
    }
    o << "\n";
  }
  const assembly::JointGraph g = assembly::joint_graph(parts.size(), joints);
  for (const assembly::JointLoop& l : g.loops) {
    o << "loop: parts";
    for (std::size_t k = 0; k < l.parts.size(); ++k) o << (k ? "–" : " ") << l.parts[k];
    o << ", closed by joint " << joints[l.closing].parent << "–" << joints[l.closing].child
      << " (a serial chain or a URDF, which hold trees, leave it out)\n";
  }
  for (int q : g.unreached) o << "part " << q << " is joined to part 0 by no chain of joints\n";
  return o.str();
}

namespace {

json camera_json(const visibility::Camera& c) {
  json j = {{"eye", vec(c.eye)},
            {"target", c.orientation || !c.target ? json(nullptr) : vec(*c.target)},
            {"fov_deg", c.fov_deg > 0 ? json(c.fov_deg) : json(nullptr)}};
  if (c.orientation) {
    const Eigen::Quaterniond q = c.orientation->normalized();
    j["orientation"] = {q.w(), q.x(), q.y(), q.z()};
  }
  return j;
}

json view_json(const visibility::ViewAnalysis& v, double tolerance, double registration_threshold) {
  json j;
  if (v.cameras.size() == 1)
    j = camera_json(v.cameras.front());
  else if (v.cameras.empty())
    j = {{"eye", nullptr}, {"target", nullptr}};
  json eyes = json::array();
  for (const visibility::Camera& c : v.cameras) eyes.push_back(camera_json(c));
  j["eyes"] = eyes;
  j["visible_area"] = v.visible_area;
  j["visible_area_fraction"] = v.visible_area_fraction;
  j["visible_samples"] = v.visible_samples;
  j.update(analysis_json(v.analysis, tolerance));
  j.erase("grippable");  // a view's symmetry is what the camera cannot see, not what fingers cannot hold
  json degenerate = json::array();
  const Eigen::Vector3d near = v.analysis.moments.frame.centroid;
  for (const WeakMotion& w : v.degenerate)
    degenerate.push_back({{"kind", motion_kind(w.twist)},
                          {"twist", vec6(w.twist)},
                          {"rms_angle", w.rms_angle},
                          {"rms_angle_corrected", w.corrected},
                          {"description", describe(w.twist, 4, near, v.analysis.moments.frame.scale)}});
  const bool decided = v.analysis.symmetry().pair != LowerPair::insufficient;
  j["registration"] = {{"verdict", !decided                      ? "unknown"
                                   : v.degenerate_registration() ? "degenerate"
                                                                 : "well-conditioned"},
                       {"threshold", registration_threshold},
                       {"degenerate_motions", degenerate}};
  return j;
}

void put_view_text(std::ostream& o, const visibility::ViewAnalysis& v, const std::string& u, double tolerance, double registration_threshold) {
  o << "  visible:   " << fmt("%.1f", 100 * v.visible_area_fraction) << " % of the surface (" << fmt("%.4g", v.visible_area) << " " << u << "², "
    << v.visible_samples << " samples)\n";
  if (v.visible_samples == 0) {
    o << "  symmetry:  " << v.analysis.symmetry().reason << "\n";
    return;
  }
  put_analysis_text(o, v.analysis, u, tolerance, /*whole_part=*/false);
  if (v.analysis.symmetry().pair == LowerPair::insufficient) return;
  if (!v.degenerate_registration()) {
    o << "  registration: well-conditioned (every motion's sqrt(λ) ≥ " << fmt("%.3g", registration_threshold) << " rad)\n";
    return;
  }
  o << "  registration: degenerate along " << v.degenerate.size() << " motion" << (v.degenerate.size() > 1 ? "s" : "") << " (sqrt(λ) < "
    << fmt("%.3g", registration_threshold) << " rad):\n";
  for (const WeakMotion& w : v.degenerate)
    o << "    " << describe(w.twist, 4, v.analysis.moments.frame.centroid, v.analysis.moments.frame.scale) << "  [" << fmt("%.3g", w.corrected)
      << " rad]\n";
}

std::string eye_in_words(const visibility::Camera& c) {
  std::string s = "eye " + format_vector(c.eye, 4);
  if (c.orientation)
    s += ", optical axis " + format_vector(c.optical_axis(c.eye), 4);
  else if (c.target)
    s += " looking at " + format_vector(*c.target, 4);
  if (c.fov_deg > 0 && c.fov_deg < 360) s += ", field of view " + fmt("%.4g", c.fov_deg) + "°";
  return s;
}

}  // namespace

json visibility_json(const pipeline::Part& part, const visibility::VisibilityReport& v, const visibility::VisibilityRequest& request) {
  const double tol = v.analysis.classify.tolerance, reg = request.options.registration_threshold;
  json j = {{"schema", "reuleaux/visibility-1"}, {"ok", true}, {"error", nullptr}};
  set_file_fields(j, part.path, FileIdentity{});  // names the part; no size or time
  j["input"] = {{"kind", pipeline::to_string(part.kind)},
                {"format", part.format},
                {"faces", part.faces},
                {"points", part.points},
                {"closed", part.kind == pipeline::PartKind::mesh ? json(part.closed) : json(nullptr)},
                {"unit", part.unit_in_metres ? json(unit_name(part)) : json(nullptr)}};
  j["surface_area"] = v.total_area;
  json views = json::array();
  for (const visibility::ViewAnalysis& w : v.views) views.push_back(view_json(w, tol, reg));
  j["views"] = views;
  j["combined"] = v.views.empty() ? json(nullptr) : view_json(v.combined, tol, reg);
  if (v.plan) {
    json eyes = json::array();
    for (const visibility::Camera& c : v.plan->cameras) eyes.push_back(camera_json(c));
    const Symmetry& un = v.plan->unrevealable;
    json motions = json::array();
    for (const auto& t : un.twists)
      motions.push_back({{"kind", motion_kind(t)}, {"twist", vec6(t)}, {"description", describe(t, 4, v.planned->analysis.moments.frame.centroid)}});
    json plan = {{"eyes", eyes},
                 {"candidates", request.candidates},
                 {"smallest", v.plan->smallest},
                 {"all_candidates", v.plan->all_candidates},
                 {"whole_surface", v.plan->whole_surface},
                 {"unrevealable", {{"class", to_string(un.pair)}, {"dof", un.dof()}, {"motions", motions}}}};
    plan["combined"] = view_json(*v.planned, tol, reg);
    j["plan"] = plan;
  } else {
    j["plan"] = nullptr;
  }
  j["timing_ms"] = v.ms;
  return j;
}

std::string visibility_text(const pipeline::Part& part, const visibility::VisibilityReport& v, const visibility::VisibilityRequest& request) {
  std::ostringstream o;
  const std::string u = unit_name(part);
  const double reg = request.options.registration_threshold;
  o << part.path << "\n";
  for (std::size_t i = 0; i < v.views.size(); ++i) {
    const visibility::ViewAnalysis& w = v.views[i];
    o << "view " << i + 1 << ": " << (w.cameras.empty() ? std::string("the scan as its points show it") : eye_in_words(w.cameras.front())) << "\n";
    put_view_text(o, w, u, v.analysis.classify.tolerance, reg);
  }
  if (v.views.size() > 1) {
    o << "all " << v.views.size() << " views together:\n";
    put_view_text(o, v.combined, u, v.analysis.classify.tolerance, reg);
  }
  if (v.plan) {
    o << "plan: " << v.plan->cameras.size() << " views of " << request.candidates << " candidates\n";
    for (const visibility::Camera& c : v.plan->cameras) o << "  " << eye_in_words(c) << "\n";
    const Symmetry& un = v.plan->unrevealable;
    o << "  weakest revealed motion: sqrt(λ) " << fmt("%.3g", v.plan->smallest) << " rad; all candidates together "
      << fmt("%.3g", v.plan->all_candidates) << ", the whole surface " << fmt("%.3g", v.plan->whole_surface) << "\n";
    if (un.dof() > 0) {
      o << "  no view reveals (the part's own symmetry, " << pair_in_words(un.pair) << "):\n";
      for (const auto& t : un.twists) o << "    " << describe(t, 4, v.planned->analysis.moments.frame.centroid) << "\n";
    }
    o << "the planned views together:\n";
    put_view_text(o, *v.planned, u, v.analysis.classify.tolerance, reg);
  }
  o << "time: " << fmt("%.1f", v.ms) << " ms\n";
  return o.str();
}

}  // namespace reuleaux::report
