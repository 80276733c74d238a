// Pieces the format parsers share: a cursor over text, number parsing that never reads past the
// buffer, the check of a declared count against the bytes present, and polygon fans.
#pragma once

#include <reuleaux/io/formats.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace reuleaux::io::scan {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// A cursor over text that knows its line number. Tokens are runs of non-blank characters;
/// `comma_is_blank` lets the text-points format separate numbers by commas too.
struct Text {
  std::string_view s;
  std::size_t pos = 0;
  std::size_t line = 1;
  bool comma_is_blank = false;

  bool blank(char c) const { return is_blank(c) || (comma_is_blank && c == ','); }
  bool at_end() const { return pos >= s.size(); }
  /// Skips blanks on this line; true when something other than the end of the line follows.
  bool more_on_line() {
    while (pos < s.size() && blank(s[pos])) ++pos;
    return pos < s.size() && s[pos] != '\n';
  }
  /// The rest of the current line, and moves to the next one.
  std::string_view rest_of_line() {
    const std::size_t start = pos;
    while (pos < s.size() && s[pos] != '\n') ++pos;
    std::string_view r = s.substr(start, pos - start);
    if (pos < s.size()) ++pos, ++line;
    while (!r.empty() && r.back() == '\r') r.remove_suffix(1);
    return r;
  }
  /// The next token on this line; empty at the end of the line (the cursor stays on it).
  std::string_view token_on_line() {
    if (!more_on_line()) return {};
    const std::size_t start = pos;
    while (pos < s.size() && !blank(s[pos]) && s[pos] != '\n') ++pos;
    return s.substr(start, pos - start);
  }
  /// The next token anywhere, across line ends; empty at the end of the text.
  std::string_view token() {
    for (;;) {
      if (more_on_line()) return token_on_line();
      if (at_end()) return {};
      ++pos, ++line;
    }
  }
  std::string where() const { return "line " + std::to_string(line); }
};

/// A decimal or scientific number, "nan" or "inf"; false for anything else, or trailing garbage.
inline bool parse(std::string_view t, double& x) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars leaves x unchanged on overflow: keep the sign and let the loader call it absurd.
    x = (!t.empty() && t[0] == '-') ? -HUGE_VAL : HUGE_VAL;
    return r.ptr == t.data() + t.size();
  }
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && !t.empty();
}
inline bool parse(std::string_view t, std::int64_t& x) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && !t.empty();
}

/// A declared count of elements, each taking at least `min_bytes` of the `available` bytes,
/// refused before anything is allocated for it.
inline void check_count(std::uint64_t n, std::uint64_t min_bytes, std::uint64_t available, const std::string& what, const LoadLimits& limits) {
  if (n > limits.max_elements)
    throw FormatError("the header declares " + std::to_string(n) + " " + what + ", over the limit of " + std::to_string(limits.max_elements) +
                      " (option max_elements)");
  if (min_bytes > 0 && n > available / min_bytes)
    throw FormatError("truncated or corrupt: the header declares " + std::to_string(n) + " " + what + ", more than the " + std::to_string(available) +
                      " bytes left can hold");
}

/// Collects vertices and triangles; polygons become fans, out-of-range indices are an error.
struct Builder {
  std::vector<double> xyz, nxyz;
  std::vector<int> tri;
  std::size_t polygons_split = 0, faces_skipped = 0;

  std::size_t vertices() const { return xyz.size() / 3; }
  void vertex(double x, double y, double z) { xyz.insert(xyz.end(), {x, y, z}); }
  void normal(double x, double y, double z) { nxyz.insert(nxyz.end(), {x, y, z}); }
  /// A polygon of n corners; `where` names it in the error.
  void polygon(const std::int64_t* corners, std::size_t n, const std::string& where) {
    const auto nv = std::int64_t(vertices());
    for (std::size_t i = 0; i < n; ++i)
      if (corners[i] < 0 || corners[i] >= nv)
        throw FormatError(where + ": vertex index " + std::to_string(corners[i]) + " out of range (the file has " + std::to_string(nv) +
                          " vertices)");
    if (n < 3) {
      ++faces_skipped;
      return;
    }
    if (n > 3) ++polygons_split;
    for (std::size_t i = 1; i + 1 < n; ++i) tri.insert(tri.end(), {int(corners[0]), int(corners[i]), int(corners[i + 1])});
  }
  RawGeometry finish() {
    RawGeometry g;
    g.vertices = Eigen::Map<const Eigen::Matrix3Xd>(xyz.data(), 3, Eigen::Index(xyz.size() / 3));
    if (!nxyz.empty() && nxyz.size() == xyz.size()) g.normals = Eigen::Map<const Eigen::Matrix3Xd>(nxyz.data(), 3, Eigen::Index(nxyz.size() / 3));
    g.faces = Eigen::Map<const Eigen::Matrix3Xi>(tri.data(), 3, Eigen::Index(tri.size() / 3));
    g.polygons_split = polygons_split;
    g.faces_skipped = faces_skipped;
    return g;
  }
};

/// Fixed-size little- or big-endian scalars from bytes known to be present.
template <class T>
T load(const char* p, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (big_endian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T x;
  std::memcpy(&x, b, sizeof(T));
  return x;
}

}  // namespace reuleaux::io::scan
