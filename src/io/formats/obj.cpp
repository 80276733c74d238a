// Wavefront OBJ, geometry statements only: `v x y z [w]` and `f v[/vt][/vn] …` (1-based, negative
// counted back from the latest vertex). Lines continued with a trailing backslash are joined.
#include "scan.hpp"

namespace reuleaux::io {

RawGeometry read_obj(std::string_view b, const LoadLimits& limits) {
  scan::Text t{b};
  scan::Builder out;
  std::vector<std::int64_t> face;
  while (!t.at_end()) {
    const std::size_t line = t.line;
    const std::string_view key = t.token_on_line();
    if (key == "v") {
      double x[3];
      for (double& c : x)
        if (!scan::parse(t.token_on_line(), c)) throw FormatError("line " + std::to_string(line) + ": a vertex needs three numbers");
      if (out.vertices() >= limits.max_elements)
        throw FormatError("more than " + std::to_string(limits.max_elements) + " vertices (option max_elements)");
      out.vertex(x[0], x[1], x[2]);
    } else if (key == "f") {
      face.clear();
      for (std::string_view tok = t.token_on_line(); !tok.empty(); tok = t.token_on_line()) {
        if (tok == "\\") {  // continuation: the face goes on on the next line
          t.rest_of_line();
          continue;
        }
        std::int64_t i = 0;
        if (!scan::parse(tok.substr(0, tok.find('/')), i) || i == 0)
          throw FormatError("line " + std::to_string(line) + ": bad face corner '" + printable(tok) + "'");
        face.push_back(i > 0 ? i - 1 : std::int64_t(out.vertices()) + i);
      }
      if (out.tri.size() / 3 + face.size() > limits.max_elements)
        throw FormatError("more than " + std::to_string(limits.max_elements) + " faces (option max_elements)");
      out.polygon(face.data(), face.size(), "line " + std::to_string(line));
    }
    t.rest_of_line();
  }
  return out.finish();
}

}  // namespace reuleaux::io
