// OFF (Geomview's Object File Format): [ST][C][N][4][n]OFF, then the vertex, face and edge counts,
// one vertex a line (x y z, then normal, colour and texture coordinates by the prefixes), one face
// a line (corner count, indices, optional colour). Comments run from '#' to the end of the line.
#include "scan.hpp"

namespace reuleaux::io {
namespace {

/// The next line that holds something other than a comment, with the comment cut off.
std::string_view content_line(scan::Text& t) {
  while (!t.at_end()) {
    std::string_view l = t.rest_of_line();
    const auto hash = l.find('#');
    if (hash != std::string_view::npos) l = l.substr(0, hash);
    std::size_t i = 0;
    while (i < l.size() && scan::is_blank(l[i])) ++i;
    if (i < l.size()) return l.substr(i);
  }
  return {};
}

/// Tokens of one line as numbers; false when one is not a number.
template <class T>
bool numbers(std::string_view line, std::vector<T>& out) {
  out.clear();
  scan::Text t{line};
  for (std::string_view tok = t.token_on_line(); !tok.empty(); tok = t.token_on_line()) {
    T x;
    if (!scan::parse(tok, x)) return false;
    out.push_back(x);
  }
  return true;
}

}  // namespace

RawGeometry read_off(std::string_view b, const LoadLimits& limits) {
  scan::Text t{b};
  std::string_view first = content_line(t);
  // The magic word: any of the prefixes ST, C, N, 4, n before OFF, then the counts may follow.
  std::size_t i = 0;
  while (i < first.size() && std::string_view("STCN4n").find(first[i]) != std::string_view::npos) ++i;
  if (first.substr(i, 3) != "OFF") throw FormatError("not an OFF file (no 'OFF' keyword on the first line)");
  const std::string_view prefix = first.substr(0, i);
  if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos)
    throw FormatError("4-dimensional and n-dimensional OFF files are not supported");
  // Colour and texture columns (C, ST) follow the coordinates and are not read.
  const bool normals = prefix.find('N') != std::string_view::npos;
  std::string_view rest = first.substr(i + 3);
  while (!rest.empty() && scan::is_blank(rest.front())) rest.remove_prefix(1);
  if (rest.substr(0, 6) == "BINARY") throw FormatError("binary OFF is not supported; convert it to ascii");
  std::vector<std::int64_t> counts;
  if (!numbers(rest, counts)) throw FormatError(t.where() + ": unexpected text after 'OFF'");
  if (counts.empty() && !numbers(content_line(t), counts)) throw FormatError(t.where() + ": the counts are not numbers");
  if (counts.size() < 2 || counts[0] < 0 || counts[1] < 0) throw FormatError(t.where() + ": expected the vertex, face and edge counts");
  const std::uint64_t nv = std::uint64_t(counts[0]), nf = std::uint64_t(counts[1]);
  const std::uint64_t left = b.size() - t.pos;
  scan::check_count(nv, 6, left, "vertices", limits);                        // "0 0 0\n"
  scan::check_count(nf, 8, left - std::min(left, 6 * nv), "faces", limits);  // "3 0 1 2\n"

  scan::Builder out;
  out.xyz.reserve(3 * nv);
  const std::size_t per_vertex_min = 3 + (normals ? 3 : 0);
  std::vector<double> row;
  for (std::uint64_t v = 0; v < nv; ++v) {
    const std::string_view l = content_line(t);
    if (l.empty()) throw FormatError("truncated OFF: " + std::to_string(v) + " of " + std::to_string(nv) + " vertices");
    if (!numbers(l, row) || row.size() < per_vertex_min)
      throw FormatError(t.where() + ": a vertex needs " + std::to_string(per_vertex_min) + " numbers, got '" + printable(l) + "'");
    out.vertex(row[0], row[1], row[2]);
    if (normals) out.normal(row[3], row[4], row[5]);
  }
  std::vector<std::int64_t> face;
  for (std::uint64_t f = 0; f < nf; ++f) {
    const std::string_view l = content_line(t);
    if (l.empty()) throw FormatError("truncated OFF: " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    // The corner count and indices are integers; a colour may follow as integers or floats.
    scan::Text ft{l};
    std::int64_t n = 0;
    if (!scan::parse(ft.token_on_line(), n) || n < 0) throw FormatError(t.where() + ": a face starts with its corner count");
    face.clear();
    for (std::int64_t k = 0; k < n; ++k) {
      std::int64_t idx = 0;
      if (!scan::parse(ft.token_on_line(), idx))
        throw FormatError(t.where() + ": face " + std::to_string(f) + " has fewer than its " + std::to_string(n) + " indices");
      face.push_back(idx);
    }
    out.polygon(face.data(), face.size(), t.where());
  }
  return out.finish();
}

}  // namespace reuleaux::io
