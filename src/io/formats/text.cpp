// Plain-text points, and the quoting of file content in messages.
#include "scan.hpp"

namespace reuleaux::io {

RawGeometry read_text_points(std::string_view b, const LoadLimits& limits) {
  scan::Text t{b};
  t.comma_is_blank = true;
  scan::Builder out;
  std::size_t columns = 0;
  double row[6];
  while (!t.at_end()) {
    std::size_t k = 0;
    const std::size_t line = t.line;
    for (std::string_view tok = t.token_on_line(); !tok.empty(); tok = t.token_on_line()) {
      if (k == 0 && tok[0] == '#') break;
      if (k == 6) throw FormatError("line " + std::to_string(line) + ": more than 6 numbers (x y z [nx ny nz])");
      if (!scan::parse(tok, row[k])) throw FormatError("line " + std::to_string(line) + ": not a number: '" + printable(tok) + "'");
      ++k;
    }
    t.rest_of_line();
    if (k == 0) continue;
    if (k != 3 && k != 6)
      throw FormatError("line " + std::to_string(line) + ": expected 3 or 6 numbers (x y z [nx ny nz]), found " + std::to_string(k));
    if (columns == 0) columns = k;
    if (k != columns)
      throw FormatError("line " + std::to_string(line) + ": " + std::to_string(k) + " numbers where earlier lines had " + std::to_string(columns));
    if (out.vertices() >= limits.max_elements) throw FormatError("more points than the limit (option max_elements)");
    out.vertex(row[0], row[1], row[2]);
    if (k == 6) out.normal(row[3], row[4], row[5]);
  }
  if (columns == 0) throw FormatError("the file holds no points");
  return out.finish();
}

std::string printable(std::string_view s, std::size_t max_chars) {
  std::string o;
  for (char c : s.substr(0, max_chars)) o += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > max_chars) o += "...";
  return o;
}

}  // namespace reuleaux::io
