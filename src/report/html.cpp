#include <reuleaux/report/html.hpp>

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/report.hpp>
#include <reuleaux/report/thumbnail.hpp>
#include <reuleaux/spatial/point_tree.hpp>
#include <reuleaux/visibility/visibility.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <unordered_map>

namespace reuleaux::report {

// The embedded scripts (generated at build time from src/report/three/*.js and viewer.js, index.js
// by cmake/embed.cmake).
extern const char* const kThreeJs;
extern const char* const kOrbitControlsJs;
extern const char* const kCommonJs;
extern const char* const kViewerJs;
extern const char* const kJointsJs;
extern const char* const kVisibilityJs;
extern const char* const kIndexJs;

namespace {

using nlohmann::json;

std::string base64(const void* data, std::size_t bytes) {
  static const char* const k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes; i += 3) {
    const unsigned v = unsigned(p[i]) << 16 | unsigned(p[i + 1]) << 8 | p[i + 2];
    out += k[v >> 18], out += k[v >> 12 & 63], out += k[v >> 6 & 63], out += k[v & 63];
  }
  if (i < bytes) {
    const unsigned v = unsigned(p[i]) << 16 | (i + 1 < bytes ? unsigned(p[i + 1]) << 8 : 0u);
    out += k[v >> 18], out += k[v >> 12 & 63];
    out += i + 1 < bytes ? k[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

/// Text safe inside HTML elements.
std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// JSON safe inside <script type="application/json">: "</" cannot end the element early.
std::string script_json(const json& j) {
  std::string s = json_line(j);
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && (s[i + 1] == '/' || s[i + 1] == '!'))
      out += "\\u003c";
    else
      out += s[i];
  }
  return out;
}

/// Vertex clustering: vertices snapped to a grid of `cell`, faces kept when their three corners
/// fall in three different cells (Rossignac & Borrel 1993).
DisplayGeometry cluster(const TriangleMesh& mesh, const std::vector<int>& labels, double cell) {
  DisplayGeometry g;
  const Eigen::Vector3d lo = mesh.vertices.rowwise().minCoeff();
  std::unordered_map<std::uint64_t, int> index;
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count, of_vertex(std::size_t(mesh.vertices.cols()));
  for (Eigen::Index v = 0; v < mesh.vertices.cols(); ++v) {
    const Eigen::Vector3d q = ((mesh.vertices.col(v) - lo) / cell).array().floor();
    const std::uint64_t key = std::uint64_t(q.x()) | std::uint64_t(q.y()) << 21 | std::uint64_t(q.z()) << 42;
    const auto [it, fresh] = index.emplace(key, int(sum.size()));
    if (fresh) sum.emplace_back(Eigen::Vector3d::Zero()), count.push_back(0);
    sum[std::size_t(it->second)] += mesh.vertices.col(v), ++count[std::size_t(it->second)];
    of_vertex[std::size_t(v)] = it->second;
  }
  g.positions.resize(3, Eigen::Index(sum.size()));
  for (std::size_t c = 0; c < sum.size(); ++c) g.positions.col(Eigen::Index(c)) = (sum[c] / count[c]).cast<float>();
  std::vector<Eigen::Vector3i> faces;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Eigen::Vector3i t(of_vertex[std::size_t(mesh.faces(0, f))], of_vertex[std::size_t(mesh.faces(1, f))],
                            of_vertex[std::size_t(mesh.faces(2, f))]);
    if (t(0) == t(1) || t(1) == t(2) || t(0) == t(2)) continue;
    faces.push_back(t);
    if (!labels.empty()) g.labels.push_back(labels[std::size_t(f)]);
  }
  g.faces.resize(3, Eigen::Index(faces.size()));
  for (std::size_t f = 0; f < faces.size(); ++f) g.faces.col(Eigen::Index(f)) = faces[f];
  return g;
}

}  // namespace

DisplayGeometry display_geometry(const pipeline::Part& part, const Segmentation* segmentation, std::size_t max_elements) {
  const std::vector<int> no_labels;
  const std::vector<int>& labels = segmentation ? segmentation->labels : no_labels;
  DisplayGeometry g;
  if (part.kind == pipeline::PartKind::mesh) {
    const TriangleMesh& m = part.mesh;
    const std::size_t faces = std::size_t(m.faces.cols());
    const bool labelled = labels.size() == faces;
    if (faces <= max_elements || m.vertices.cols() == 0) {
      g.positions = m.vertices.cast<float>();
      g.faces = m.faces;
      if (labelled) g.labels = labels;
    } else {
      // A cell that leaves about max_elements faces on a surface: faces ∝ (size / cell)².
      const double diagonal = (m.vertices.rowwise().maxCoeff() - m.vertices.rowwise().minCoeff()).norm();
      double cell = diagonal / std::sqrt(double(max_elements) / 2);
      do {
        g = cluster(m, labelled ? labels : no_labels, cell);
        cell *= 1.5;
      } while (std::size_t(g.faces.cols()) > max_elements);
    }
    g.elements = faces;
    return g;
  }
  const SurfaceSamples& s = part.samples;
  const std::size_t n = s.size();
  const std::size_t stride = n > max_elements ? (n + max_elements - 1) / max_elements : 1;
  const Eigen::Index kept = Eigen::Index((n + stride - 1) / stride);
  g.positions.resize(3, kept), g.normals.resize(3, kept);
  const bool labelled = labels.size() == n;
  for (Eigen::Index j = 0; j < kept; ++j) {
    const Eigen::Index i = j * Eigen::Index(stride);
    g.positions.col(j) = s.points.col(i).cast<float>(), g.normals.col(j) = s.normals.col(i).cast<float>();
    if (labelled) g.labels.push_back(labels[std::size_t(i)]);
  }
  g.elements = n;
  return g;
}

std::string viewer_scripts() { return std::string(kThreeJs) + "\n;\n" + kOrbitControlsJs + "\n;\n" + kCommonJs + "\n;\n" + kViewerJs + "\n"; }

namespace {

/// Inline <script> elements, one per source.
std::string inline_scripts(std::initializer_list<const char*> sources) {
  std::string out;
  for (const char* s : sources) out += "<script>\n" + std::string(s) + "\n</script>\n";
  return out;
}

/// A mesh's display geometry as the pages' JSON holds it (base64 arrays).
json geometry_json(const DisplayGeometry& g) {
  json geometry = {{"kind", g.faces.cols() > 0 ? "mesh" : "points"},
                   {"positions", base64(g.positions.data(), sizeof(float) * std::size_t(g.positions.size()))},
                   {"count", g.positions.cols()},
                   {"elements", g.elements}};
  if (g.faces.cols() > 0) {
    const Eigen::Matrix<std::uint32_t, 3, Eigen::Dynamic> f = g.faces.cast<std::uint32_t>();
    geometry["faces"] = base64(f.data(), sizeof(std::uint32_t) * std::size_t(f.size()));
    geometry["face_count"] = f.cols();
  }
  if (g.normals.cols() > 0) geometry["normals"] = base64(g.normals.data(), sizeof(float) * std::size_t(g.normals.size()));
  if (!g.labels.empty()) geometry["labels"] = base64(g.labels.data(), sizeof(int) * g.labels.size());
  return geometry;
}

}  // namespace

namespace {

/// The line the first view must not look down (default_view's `avoid`), from the analysis JSON:
/// the symmetry's axis or slide direction, else the symmetry group's first generator.
std::optional<Eigen::Vector3d> view_axis(const json& analysis) {
  const auto direction = [](const json& d) -> std::optional<Eigen::Vector3d> {
    if (!d.is_array() || d.size() != 3) return std::nullopt;
    return Eigen::Vector3d(d[0].get<double>(), d[1].get<double>(), d[2].get<double>());
  };
  const json none;
  const json& s = analysis.contains("symmetry") ? analysis["symmetry"] : none;
  if (s.contains("axis")) return direction(s["axis"]["direction"]);
  if (s.contains("direction")) return direction(s["direction"]);
  const json& g = analysis.contains("group") ? analysis["group"] : none;
  if (g.is_object() && g.contains("generators") && !g["generators"].empty()) return direction(g["generators"][0]["axis"]["direction"]);
  return std::nullopt;
}

}  // namespace

std::string part_page(const json& analysis, const std::string& text, const DisplayGeometry& g, const json* grasp, const std::string& scripts,
                      const std::string& index) {
  // The first view's direction (towards the eye) is the thumbnail's: one rule, default_view.
  const json data = {{"analysis", analysis},
                     {"geometry", geometry_json(g)},
                     {"grasp", grasp ? *grasp : json(nullptr)},
                     {"view", vec(default_view(view_axis(analysis)))}};
  const std::string title = analysis.value("file", std::string("part"));
  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Reuleaux: " + escaped(title) + "</title>\n";
  page += R"css(<style>
body { margin: 0; font: 14px/1.4 system-ui, sans-serif; color: #222; display: flex; height: 100vh; }
#view { flex: 1 1 auto; position: relative; min-width: 0; background: #f4f5f7; }
#view canvas { display: block; }
#side { flex: 0 0 430px; overflow: auto; padding: 12px 16px; border-left: 1px solid #ccd; background: #fff; }
h1 { font-size: 16px; margin: 0 0 6px; word-break: break-all; }
h2 { font-size: 14px; margin: 14px 0 4px; }
table { border-collapse: collapse; } td { padding: 1px 8px 1px 0; vertical-align: top; }
button { margin: 2px 4px 2px 0; padding: 3px 8px; }
button.on { background: #246; color: #fff; }
pre { font-size: 12px; white-space: pre-wrap; background: #f7f7f9; padding: 6px; }
#legend { position: absolute; left: 10px; bottom: 10px; background: rgba(255,255,255,.85); padding: 6px 8px; font-size: 12px; }
#status { position: absolute; right: 10px; top: 10px; font-size: 12px; color: #666; }
.swatch { display: inline-block; width: 80px; height: 10px; vertical-align: middle; }
</style>
)css";
  page += "</head><body>\n<div id=\"view\"><div id=\"legend\"></div><div id=\"status\" data-ready=\"0\">loading…</div></div>\n";
  page += "<div id=\"side\">";
  if (!index.empty()) page += "<a id=\"index-link\" href=\"" + escaped(index) + "\">← all files</a>\n";
  page += "<h1>" + escaped(title) +
          "</h1>\n<table id=\"summary\"></table>\n<h2>Motions</h2><div id=\"motions\"></div>\n"
          "<h2>Spectrum: sqrt(λ) of the six eigen-motions</h2><svg id=\"spectrum\" width=\"400\" height=\"150\"></svg>\n"
          "<h2>Grasp</h2><div id=\"grasp\">none in this report (reuleaux grasp FILE --html OUT)</div>\n"
          "<h2>Report</h2><pre id=\"report\">" +
          escaped(text) + "</pre></div>\n";
  page += "<script type=\"application/json\" id=\"reuleaux-data\">" + script_json(data) + "</script>\n";
  if (scripts.empty())
    page += inline_scripts({kThreeJs, kOrbitControlsJs, kCommonJs, kViewerJs});
  else
    page += "<script src=\"" + escaped(scripts) + "\"></script>\n";
  page += "</body></html>\n";
  return page;
}

std::string index_page(const std::vector<json>& results, const std::vector<std::string>& pages) {
  json rows = json::array();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const AnalysisSummary s = summary_of(results[i]);
    const auto or_null = [](const auto& x) { return x ? json(*x) : json(nullptr); };
    rows.push_back({{"file", s.file},
                    {"page", i < pages.size() ? pages[i] : std::string()},
                    {"thumbnail", i < pages.size() && !pages[i].empty() ? thumbnail_of(pages[i]) : std::string()},
                    {"ok", s.ok},
                    {"class", s.pair_class.empty() && !s.ok ? std::string("error") : s.pair_class},
                    {"dof", or_null(s.dof)},
                    {"grippable", or_null(s.grippable)},
                    {"margin", or_null(s.margin)},
                    {"pitch", or_null(s.pitch)},
                    {"error", s.error.empty() && s.ok ? json(nullptr) : json(s.error)}});
  }
  std::string page = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Reuleaux batch: " + std::to_string(results.size()) +
                     " files</title>\n";
  page += R"css(<style>
body { font: 14px/1.4 system-ui, sans-serif; margin: 16px; color: #222; }
table { border-collapse: collapse; } th, td { padding: 3px 10px 3px 0; text-align: left; border-bottom: 1px solid #e4e4ea; }
th { cursor: pointer; user-select: none; } th.sorted::after { content: " ▾"; } th.sorted.up::after { content: " ▴"; }
td.num { font-variant-numeric: tabular-nums; } tr.error td { color: #a22; }
img.thumb { vertical-align: middle; margin-right: 8px; border: 1px solid #e4e4ea; }
#filters { margin: 8px 0 12px; } #filters label { margin-right: 14px; }
</style>
)css";
  page += "</head><body>\n<h1>Reuleaux batch: <span id=\"count\">" + std::to_string(results.size()) + "</span> files</h1>\n";
  page +=
      "<div id=\"filters\"><label>class <select id=\"class\"><option value=\"\">all</option></select></label>"
      "<label>grippable <select id=\"grippable\"><option value=\"\">all</option><option>yes</option><option>no</option></select></label>"
      "<label>margin below <input id=\"margin\" type=\"number\" step=\"any\" style=\"width:6em\"> rad</label>"
      "<label>|pitch| from <input id=\"pitch-min\" type=\"number\" step=\"any\" style=\"width:6em\"> to "
      "<input id=\"pitch-max\" type=\"number\" step=\"any\" style=\"width:6em\"></label>"
      "<label>name <input id=\"name\" type=\"search\" placeholder=\"part of the path\"></label> <span id=\"shown\"></span></div>\n";
  page +=
      "<table id=\"results\"><thead><tr><th data-key=\"file\">file</th><th data-key=\"class\">class</th><th data-key=\"dof\">dof</th>"
      "<th data-key=\"grippable\">grippable</th><th data-key=\"margin\">margin (rad)</th><th data-key=\"pitch\">pitch (per turn)</th>"
      "<th data-key=\"error\">error</th></tr></thead><tbody></tbody></table>\n";
  page += "<script type=\"application/json\" id=\"reuleaux-rows\">" + script_json(rows) + "</script>\n";
  page += "<script>\n" + std::string(kIndexJs) + "\n</script>\n</body></html>\n";
  return page;
}

std::string write_file(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return path + ": cannot write the page";
  out << content;
  out.close();
  return out ? "" : path + ": writing the page failed";
}

std::string write_part_page(const std::string& path, const pipeline::Result& r, const json* grasp, const std::string* text,
                            const std::string& scripts, const std::string& index) {
  if (!r.part) return path + ": no part to draw (" + r.error + ")";
  const DisplayGeometry g = display_geometry(*r.part, r.segmentation ? &*r.segmentation : nullptr);
  const json analysis = to_json(r);
  if (std::string err = write_file(path, part_page(analysis, text ? *text : to_text(r), g, grasp, scripts, index)); !err.empty()) return err;
  if (index.empty()) return "";
  // A listed page's thumbnail beside it, for the index (index_page's `thumbnail_of`), seen as the
  // page first shows the part.
  return write_file(thumbnail_of(path), png(thumbnail(*r.part, 96, view_axis(analysis))));
}

std::string thumbnail_of(const std::string& page) { return page + ".png"; }

namespace {

/// The head of a page with a 3D view and a side panel `side_width` px wide.
std::string view_page_head(const std::string& title, int side_width) {
  std::string page = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + escaped(title) + "</title>\n<style>\n";
  page += "#side { flex: 0 0 " + std::to_string(side_width) +
          "px; overflow: auto; padding: 12px 16px; border-left: 1px solid #ccd; background: #fff; }\n";
  page += R"css(body { margin: 0; font: 14px/1.4 system-ui, sans-serif; color: #222; display: flex; height: 100vh; }
#view { flex: 1 1 auto; position: relative; min-width: 0; background: #f4f5f7; }
#view canvas { display: block; }
h1 { font-size: 16px; margin: 0 0 6px; } h3 { font-size: 13px; margin: 12px 0 4px; } table { border-collapse: collapse; }
th, td { padding: 2px 8px 2px 0; text-align: left; vertical-align: top; border-bottom: 1px solid #e4e4ea; }
button { margin: 2px 4px 2px 0; padding: 3px 8px; } button.on { background: #246; color: #fff; }
#status { position: absolute; right: 10px; bottom: 10px; font-size: 12px; color: #666; }
#legend { position: absolute; left: 10px; bottom: 10px; background: rgba(255,255,255,.85); padding: 6px 8px; font-size: 12px; }
.swatch { display: inline-block; width: 14px; height: 10px; vertical-align: middle; }
</style>
)css";
  return page + "</head><body>\n";
}

}  // namespace

std::string visibility_page(const pipeline::Part& part, const visibility::VisibilityReport& r, const visibility::VisibilityRequest& request) {
  const DisplayGeometry g = display_geometry(part, nullptr);
  // The cameras: each view's, then the plan's; at most 32 (one bit each).
  std::vector<visibility::Camera> cameras;
  for (const visibility::ViewAnalysis& v : r.views)
    if (!v.cameras.empty()) cameras.push_back(v.cameras.front());
  if (r.plan) cameras.insert(cameras.end(), r.plan->cameras.begin(), r.plan->cameras.end());
  if (cameras.size() > 32) cameras.resize(32);
  const Eigen::Index elements = g.faces.cols() > 0 ? g.faces.cols() : g.positions.cols();
  std::vector<std::uint32_t> seen(std::size_t(elements), 1u);  // a scan: every point is what the one view saw
  json cams = json::array();
  if (part.kind == pipeline::PartKind::mesh && !cameras.empty()) {
    // Each drawn face takes the flags of the ray-cast sample nearest its centroid.
    const visibility::ViewSampler sampler(part.mesh, part.closed, request.options.samples);
    const spatial::PointTree tree(sampler.samples().points);
    std::vector<Eigen::Index> nearest(static_cast<std::size_t>(elements));
    for (Eigen::Index f = 0; f < elements; ++f) {
      const Eigen::Vector3d c =
          ((g.positions.col(g.faces(0, f)) + g.positions.col(g.faces(1, f)) + g.positions.col(g.faces(2, f))) / 3).cast<double>();
      nearest[std::size_t(f)] = tree.nearest(c);
    }
    std::fill(seen.begin(), seen.end(), 0u);
    for (std::size_t k = 0; k < cameras.size(); ++k) {
      const std::vector<char> visible = sampler.visible(cameras[k]);
      for (std::size_t f = 0; f < seen.size(); ++f)
        if (nearest[f] >= 0 && visible[std::size_t(nearest[f])]) seen[f] |= 1u << k;
      cams.push_back({{"eye", vec(cameras[k].eye)},
                      {"target", vec(cameras[k].target.value_or(sampler.centroid()))},
                      {"fov_deg", cameras[k].fov_deg > 0 ? json(cameras[k].fov_deg) : json(nullptr)}});
    }
  }
  const json data = {{"visibility", visibility_json(part, r, request)},
                     {"geometry", geometry_json(g)},
                     {"seen", base64(seen.data(), sizeof(std::uint32_t) * seen.size())},
                     {"cameras", cams}};
  std::string page = view_page_head("Reuleaux visibility: " + part.path, 460);
  page += "<div id=\"view\"><div id=\"legend\"></div><div id=\"status\" data-ready=\"0\">loading…</div></div>\n<div id=\"side\"><h1>" +
          escaped(part.path) + "</h1>\n<div id=\"motions\"></div></div>\n";
  page += "<script type=\"application/json\" id=\"reuleaux-data\">" + script_json(data) + "</script>\n";
  page += inline_scripts({kThreeJs, kOrbitControlsJs, kCommonJs, kVisibilityJs});
  return page + "</body></html>\n";
}

std::string joints_page(const std::vector<pipeline::Part>& parts, const json& joints) {
  json geometry = json::array();
  // The parts share the page's budget of faces.
  const std::size_t budget = std::max<std::size_t>(20000, 500000 / std::max<std::size_t>(1, parts.size()));
  for (const pipeline::Part& p : parts) geometry.push_back(geometry_json(display_geometry(p, nullptr, budget)));
  const json data = {{"joints", joints}, {"geometry", geometry}};
  std::string page = view_page_head("Reuleaux joints: " + std::to_string(parts.size()) + " parts", 520);
  page += "<div id=\"view\"><div id=\"status\" data-ready=\"0\">loading…</div></div>\n<div id=\"side\"><h1>Joints of " +
          std::to_string(parts.size()) + " parts</h1>\n<ol id=\"parts\">";
  for (const pipeline::Part& p : parts) page += "<li>" + escaped(p.path) + (p.node.empty() ? "" : " (" + escaped(p.node) + ")") + "</li>";
  page += "</ol>\n<table id=\"joints\"></table></div>\n";
  page += "<script type=\"application/json\" id=\"reuleaux-data\">" + script_json(data) + "</script>\n";
  page += inline_scripts({kThreeJs, kOrbitControlsJs, kCommonJs, kJointsJs});
  page += "</body></html>\n";
  return page;
}

std::string page_name(const std::string& file) {
  std::string name;
  for (unsigned char c : file) name += std::isalnum(c) || c == '-' || c == '.' ? char(c) : '_';
  while (!name.empty() && (name[0] == '.' || name[0] == '_')) name.erase(0, 1);
  if (name.size() > 120) name = name.substr(name.size() - 120);  // keeps the distinguishing end
  // The path's FNV-1a hash tells apart paths that differ only in replaced characters.
  std::uint32_t h = 2166136261u;
  for (unsigned char c : file) h = (h ^ c) * 16777619u;
  char tag[16];
  std::snprintf(tag, sizeof tag, "-%08x", h);
  return name + tag + ".html";
}

}  // namespace reuleaux::report
