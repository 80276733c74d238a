// Wavefront OBJ, geometry statements only: `v x y z [w]` and `f v[/vt][/vn] …` (1-based, negative
// counted back from the latest vertex), and the bodies `o NAME` and `g NAME…` name (the parts of an
// assembly kept in one file). Lines continued with a trailing backslash are joined.
#include "scan.hpp"

#include <algorithm>

namespace reuleaux::io {

RawGeometry read_obj(std::string_view b, const LoadLimits& limits) {
  scan::Text t{b};
  scan::Builder out;
  std::vector<std::int64_t> face;
  std::vector<std::string> groups;
  std::vector<int> face_group;
  int group = -1;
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
    } else if (key == "o" || key == "g") {
      // The name is the rest of the line (a `g` may list several groups: together they name one body).
      std::string name;
      for (std::string_view tok = t.token_on_line(); !tok.empty(); tok = t.token_on_line()) name += (name.empty() ? "" : " ") + std::string(tok);
      const auto it = std::find(groups.begin(), groups.end(), name);
      group = it != groups.end() ? int(it - groups.begin()) : (groups.push_back(name), int(groups.size()) - 1);
      if (groups.size() > limits.max_elements)
        throw FormatError("more than " + std::to_string(limits.max_elements) + " groups (option max_elements)");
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
      face_group.resize(out.tri.size() / 3, group);
    }
    t.rest_of_line();
  }
  RawGeometry g = out.finish();
  if (!groups.empty()) g.groups = std::move(groups), g.face_group = std::move(face_group);
  return g;
}

}  // namespace reuleaux::io
