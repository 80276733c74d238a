// The HTML report's C++ side: display geometry (decimation keeps the surface), the data the page
// embeds (it parses back to what was given), page names. tests/browser/check_pages.py opens the
// pages in a browser.
#include <catch2/catch.hpp>

#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/report/html.hpp>
#include <reuleaux/report/report.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <set>

using namespace reuleaux;
using nlohmann::json;

namespace {

/// The JSON inside <script type="application/json" id="...">…</script>, unescaped.
json embedded(const std::string& page, const std::string& id) {
  const std::string open = "<script type=\"application/json\" id=\"" + id + "\">";
  const auto a = page.find(open), b = page.find("</script>", a);
  REQUIRE(a != std::string::npos);
  return json::parse(page.substr(a + open.size(), b - a - open.size()));
}

std::vector<unsigned char> decoded(const std::string& b64) {
  std::vector<unsigned char> out;
  unsigned v = 0;
  int bits = 0;
  for (char c : b64) {
    const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* p = std::strchr(k, c);
    if (c == '=' || !p) break;
    v = v << 6 | unsigned(p - k), bits += 6;
    if (bits >= 8) out.push_back((v >> (bits - 8)) & 255), bits -= 8;
  }
  return out;
}

}  // namespace

TEST_CASE("a large mesh is decimated for display and keeps its shape", "[html]") {
  pipeline::Part part;
  part.kind = pipeline::PartKind::mesh;
  part.mesh = shapes::make("torus", {256, 64}).mesh;  // 32 768 faces
  Segmentation seg;
  seg.labels.assign(std::size_t(part.mesh.faces.cols()), 0);
  for (std::size_t f = 0; f < seg.labels.size(); ++f) seg.labels[f] = int(f % 3);
  const report::DisplayGeometry g = report::display_geometry(part, &seg, 4000);
  CHECK(g.elements == std::size_t(part.mesh.faces.cols()));
  CHECK(g.faces.cols() <= 4000);
  CHECK(g.faces.cols() >= 1000);  // not decimated to nothing
  CHECK(g.labels.size() == std::size_t(g.faces.cols()));
  // Every displayed vertex is an average of surface vertices, so inside the mesh's bounding box,
  // and every face refers to displayed vertices.
  const Eigen::Vector3d lo = part.mesh.vertices.rowwise().minCoeff(), hi = part.mesh.vertices.rowwise().maxCoeff();
  for (Eigen::Index v = 0; v < g.positions.cols(); ++v) {
    const Eigen::Vector3d p = g.positions.col(v).cast<double>();
    CHECK(((p - lo).array() >= -1e-6).all());
    CHECK(((hi - p).array() >= -1e-6).all());
  }
  for (Eigen::Index f = 0; f < g.faces.cols(); ++f)
    for (int k = 0; k < 3; ++k) CHECK((g.faces(k, f) >= 0 && g.faces(k, f) < g.positions.cols()));

  const report::DisplayGeometry small = report::display_geometry(part, nullptr);
  CHECK(small.faces.cols() == part.mesh.faces.cols());  // under the limit: as analysed
  CHECK(small.labels.empty());
}

TEST_CASE("a cloud is thinned for display, every k-th point with its normal", "[html]") {
  std::mt19937_64 rng(3);
  pipeline::Part part;
  part.kind = pipeline::PartKind::points;
  part.samples = shapes::sample(shapes::make("sphere"), 10001, 0, rng);
  const report::DisplayGeometry g = report::display_geometry(part, nullptr, 1000);
  CHECK(g.faces.cols() == 0);
  CHECK(g.positions.cols() <= 1000);
  CHECK(g.positions.cols() >= 900);
  CHECK(g.normals.cols() == g.positions.cols());
  CHECK((g.positions.col(1).cast<double>() - part.samples.points.col(11)).norm() < 1e-6);  // stride 11
}

TEST_CASE("the page embeds the analysis and the geometry exactly as given", "[html]") {
  const pipeline::PipelineOptions options;
  const pipeline::Result r = pipeline::run_pipeline(std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/thread.obj", options);
  REQUIRE(r.ok());
  const json analysis = report::to_json(r);
  const report::DisplayGeometry g = report::display_geometry(*r.part, nullptr);
  const json grasp = {{"epsilon", 0.25}, {"contacts", json::array()}, {"found", false}, {"reason", "</script><b>"}};
  const std::string page = report::part_page(analysis, "text with <tags> & </script>", g, &grasp);
  const json data = embedded(page, "reuleaux-data");
  CHECK(data["analysis"] == analysis);
  CHECK(data["grasp"] == grasp);  // "</" is escaped inside the script element and comes back
  CHECK(page.find("text with &lt;tags&gt; &amp; &lt;/script&gt;") != std::string::npos);
  const std::vector<unsigned char> bytes = decoded(data["geometry"]["positions"].get<std::string>());
  REQUIRE(bytes.size() == sizeof(float) * std::size_t(g.positions.size()));
  CHECK(std::memcmp(bytes.data(), g.positions.data(), bytes.size()) == 0);
  const std::vector<unsigned char> faces = decoded(data["geometry"]["faces"].get<std::string>());
  REQUIRE(faces.size() == 4 * std::size_t(g.faces.size()));
  std::uint32_t last = 0;
  std::memcpy(&last, faces.data() + faces.size() - 4, 4);
  CHECK(last == std::uint32_t(g.faces(2, g.faces.cols() - 1)));
  // The scripts are inlined whole (three.js r111 ends its bundle with its exports).
  CHECK(page.find("REVISION=\"111\"") != std::string::npos);
  CHECK(page.find("OrbitControls") != std::string::npos);
  // With a shared script, only a reference.
  const std::string shared = report::part_page(analysis, "", g, nullptr, "reuleaux-viewer.js");
  CHECK(shared.find("<script src=\"reuleaux-viewer.js\"></script>") != std::string::npos);
  CHECK(shared.find("REVISION=\"111\"") == std::string::npos);
  CHECK(report::viewer_scripts().find("REVISION=\"111\"") != std::string::npos);
}

TEST_CASE("page names are safe file names and distinct for distinct paths", "[html]") {
  const std::vector<std::string> files = {
      "a/b.stl", "a_b.stl", "a b.stl", "../x/y.obj", "x/y.obj", "dir/\xff\xfe.ply", std::string(300, 'q') + ".off"};
  std::set<std::string> names;
  for (const auto& f : files) {
    const std::string n = report::page_name(f);
    names.insert(n);
    CHECK(n.size() < 200);
    CHECK(n.find('/') == std::string::npos);
    CHECK(n.front() != '.');
    CHECK(std::all_of(n.begin(), n.end(), [](unsigned char c) { return std::isalnum(c) || c == '-' || c == '.' || c == '_'; }));
  }
  CHECK(names.size() == files.size());
}

TEST_CASE("the index lists every result with its link and failures as errors", "[html]") {
  const std::vector<json> results = {
      {{"file", "a.stl"}, {"ok", true}, {"grippable", false}, {"symmetry", {{"class", "helical"}, {"dof", 1}, {"margin", 0.1}, {"pitch", 2.5}}}},
      {{"file", "b.stl"}, {"ok", false}, {"error", "b.stl: not a mesh"}}};
  const std::string page = report::index_page(results, {"a.html", ""});
  const json rows = embedded(page, "reuleaux-rows");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0]["class"] == "helical");
  CHECK(rows[0]["pitch"] == 2.5);
  CHECK(rows[0]["page"] == "a.html");
  CHECK(rows[1]["class"] == "error");
  CHECK(rows[1]["error"] == "b.stl: not a mesh");
  CHECK(rows[1]["page"] == "");
}
