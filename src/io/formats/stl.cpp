// STL (ASCII and binary).
#include "scan.hpp"

namespace reuleaux::io {
namespace {

bool starts_with_solid(std::string_view b) {
  std::size_t i = 0;
  while (i < b.size() && scan::is_blank(b[i])) ++i;
  return b.substr(i, 5) == "solid";
}

RawGeometry read_binary(std::string_view b, const LoadLimits& limits) {
  if (b.size() < 84) throw FormatError("truncated binary STL: shorter than its 84-byte header");
  const auto n = scan::load<std::uint32_t>(b.data() + 80, false);
  scan::check_count(n, 0, 0, "triangles", limits);
  if (b.size() < 84 + 50 * std::uint64_t(n))
    throw FormatError("truncated binary STL: the header declares " + std::to_string(n) + " triangles (" + std::to_string(84 + 50 * std::uint64_t(n)) +
                      " bytes) but the file has " + std::to_string(b.size()));
  RawGeometry g;
  g.vertices.resize(3, Eigen::Index(3) * n);
  g.faces.resize(3, Eigen::Index(n));
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = b.data() + 84 + 50 * std::size_t(t) + 12;  // after the facet normal, unused
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) g.vertices(k, 3 * Eigen::Index(t) + c) = scan::load<float>(rec + 12 * c + 4 * k, false);
      g.faces(c, Eigen::Index(t)) = int(3 * t + std::uint32_t(c));
    }
  }
  return g;
}

/// facet normal … / outer loop / vertex x y z (three or more) / endloop / endfacet; names after
/// solid and endsolid are free text. Loops of more than three vertices are fanned.
RawGeometry read_ascii(std::string_view b, const LoadLimits& limits) {
  scan::Text t{b};
  scan::Builder out;
  std::vector<std::int64_t> loop;
  bool in_loop = false;
  while (!t.at_end()) {
    const std::string_view key = t.token_on_line();
    if (key == "vertex") {
      if (!in_loop) throw FormatError(t.where() + ": 'vertex' outside 'outer loop'");
      double x[3];
      for (double& v : x)
        if (!scan::parse(t.token_on_line(), v)) throw FormatError(t.where() + ": a vertex needs three numbers");
      if (out.vertices() >= limits.max_elements)
        throw FormatError("more than " + std::to_string(limits.max_elements) + " vertices (option max_elements)");
      loop.push_back(std::int64_t(out.vertices()));
      out.vertex(x[0], x[1], x[2]);
    } else if (key == "outer") {
      if (in_loop) throw FormatError(t.where() + ": 'outer loop' inside a loop");
      in_loop = true;
      loop.clear();
    } else if (key == "endloop") {
      if (!in_loop) throw FormatError(t.where() + ": 'endloop' without 'outer loop'");
      out.polygon(loop.data(), loop.size(), t.where());
      in_loop = false;
    } else if (key == "endsolid" || key == "solid") {
      t.rest_of_line();  // the solid's name
      continue;
    } else if (!key.empty() && key != "facet" && key != "endfacet") {
      throw FormatError(t.where() + ": unexpected '" + printable(key) + "' in an ASCII STL");
    }
    t.rest_of_line();
  }
  if (in_loop) throw FormatError("truncated ASCII STL: the last loop has no 'endloop'");
  return out.finish();
}

}  // namespace

RawGeometry read_stl(std::string_view b, const LoadLimits& limits) {
  if (starts_with_solid(b)) {
    // Binary despite "solid" when the size is exactly what the count at byte 80 says.
    if (b.size() >= 84 && b.size() == 84 + 50 * std::uint64_t(scan::load<std::uint32_t>(b.data() + 80, false))) return read_binary(b, limits);
    return read_ascii(b, limits);
  }
  return read_binary(b, limits);
}

}  // namespace reuleaux::io
