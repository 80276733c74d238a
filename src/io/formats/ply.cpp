// PLY 1.0 (Turk's format as documented with the original ply.c and by Paul Bourke): an ASCII
// header of elements and their properties, then the data in ascii or binary of either byte order.
#include "scan.hpp"

#include <optional>

namespace reuleaux::io {
namespace {

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Scalar> scalar_type(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::i8;
  if (t == "uchar" || t == "uint8") return Scalar::u8;
  if (t == "short" || t == "int16") return Scalar::i16;
  if (t == "ushort" || t == "uint16") return Scalar::u16;
  if (t == "int" || t == "int32") return Scalar::i32;
  if (t == "uint" || t == "uint32") return Scalar::u32;
  if (t == "float" || t == "float32") return Scalar::f32;
  if (t == "double" || t == "float64") return Scalar::f64;
  return std::nullopt;
}
std::size_t size_of(Scalar s) {
  switch (s) {
    case Scalar::i8:
    case Scalar::u8: return 1;
    case Scalar::i16:
    case Scalar::u16: return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32: return 4;
    case Scalar::f64: return 8;
  }
  return 1;
}
bool integral(Scalar s) { return s != Scalar::f32 && s != Scalar::f64; }

double load_scalar(Scalar s, const char* p, bool be) {
  switch (s) {
    case Scalar::i8: return double(scan::load<std::int8_t>(p, be));
    case Scalar::u8: return double(scan::load<std::uint8_t>(p, be));
    case Scalar::i16: return double(scan::load<std::int16_t>(p, be));
    case Scalar::u16: return double(scan::load<std::uint16_t>(p, be));
    case Scalar::i32: return double(scan::load<std::int32_t>(p, be));
    case Scalar::u32: return double(scan::load<std::uint32_t>(p, be));
    case Scalar::f32: return double(scan::load<float>(p, be));
    case Scalar::f64: return scan::load<double>(p, be);
  }
  return 0;
}

struct Property {
  std::string name;
  Scalar type = Scalar::f32;
  std::optional<Scalar> list_count;  ///< set for `property list COUNT TYPE name`
};
struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  int find(std::initializer_list<const char*> names) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
      for (const char* n : names)
        if (properties[i].name == n) return int(i);
    return -1;
  }
  /// The fewest bytes one record can take: binary sizes, or two characters a scalar in ascii.
  std::uint64_t min_bytes(bool binary) const {
    std::uint64_t b = 0;
    for (const auto& p : properties) b += binary ? size_of(p.list_count ? *p.list_count : p.type) : 2;
    return std::max<std::uint64_t>(b, 1);
  }
};

enum class Encoding { ascii, little, big };

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  std::size_t body = 0;  ///< offset of the first data byte
};

Header read_header(std::string_view b) {
  scan::Text t{b};
  if (t.rest_of_line() != "ply") throw FormatError("not a PLY file (the first line is not 'ply')");
  Header h;
  bool have_format = false;
  for (;;) {
    if (t.at_end()) throw FormatError("the PLY header has no 'end_header'");
    const std::size_t line_start = t.pos;
    const std::string_view key = t.token_on_line();
    if (key == "end_header") {
      t.rest_of_line();
      h.body = t.pos;
      break;
    }
    if (key == "format") {
      const std::string_view enc = t.token_on_line(), version = t.token_on_line();
      if (enc == "ascii")
        h.encoding = Encoding::ascii;
      else if (enc == "binary_little_endian")
        h.encoding = Encoding::little;
      else if (enc == "binary_big_endian")
        h.encoding = Encoding::big;
      else
        throw FormatError(t.where() + ": unknown PLY format '" + printable(enc) + "'");
      if (version != "1.0" && version != "1") throw FormatError(t.where() + ": unsupported PLY version '" + printable(version) + "'");
      have_format = true;
    } else if (key == "element") {
      Element e;
      e.name = std::string(t.token_on_line());
      std::int64_t n = -1;
      if (e.name.empty() || !scan::parse(t.token_on_line(), n) || n < 0)
        throw FormatError(t.where() + ": 'element' needs a name and a count, got '" + printable(b.substr(line_start, 60)) + "'");
      e.count = std::uint64_t(n);
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) throw FormatError(t.where() + ": 'property' before any 'element'");
      Property p;
      std::string_view type = t.token_on_line();
      if (type == "list") {
        const auto c = scalar_type(t.token_on_line());
        if (!c || !integral(*c)) throw FormatError(t.where() + ": a list's count type must be an integer type");
        p.list_count = c;
        type = t.token_on_line();
      }
      const auto s = scalar_type(type);
      if (!s) throw FormatError(t.where() + ": unknown property type '" + printable(type) + "'");
      p.type = *s;
      p.name = std::string(t.token_on_line());
      if (p.name.empty()) throw FormatError(t.where() + ": a property needs a name");
      h.elements.back().properties.push_back(std::move(p));
    } else if (key != "comment" && key != "obj_info" && !key.empty()) {
      throw FormatError(t.where() + ": unexpected '" + printable(key) + "' in the PLY header");
    }
    t.rest_of_line();
  }
  if (!have_format) throw FormatError("the PLY header has no 'format' line");
  return h;
}

/// Reads one element's records in order, handing each scalar and each list to the callbacks:
/// scalar(property index, value), list(property index, values). The checks that the data is
/// present are made here, before every read.
class Body {
 public:
  Body(std::string_view b, std::size_t start, Encoding e) : text_{b}, b_(b), pos_(start), enc_(e) { text_.pos = start; }

  std::uint64_t remaining() const { return b_.size() - (enc_ == Encoding::ascii ? text_.pos : pos_); }

  double scalar(Scalar s, bool count) {
    if (enc_ == Encoding::ascii) {
      const std::string_view tok = text_.token();
      double x = 0;
      if (tok.empty()) throw FormatError("truncated PLY: the data ends before the header's elements do");
      if (!scan::parse(tok, x)) throw FormatError("data " + text_.where() + ": not a number: '" + printable(tok) + "'");
      if (count && (x < 0 || x != std::floor(x))) throw FormatError("data " + text_.where() + ": a list count must be a whole number ≥ 0");
      return x;
    }
    const std::size_t n = size_of(s);
    if (b_.size() - pos_ < n) throw FormatError("truncated PLY: the data ends before the header's elements do");
    const double x = load_scalar(s, b_.data() + pos_, enc_ == Encoding::big);
    pos_ += n;
    if (count && x < 0) throw FormatError("corrupt PLY: a negative list count");
    return x;
  }
  std::string where() const { return enc_ == Encoding::ascii ? "data " + text_.where() : "byte " + std::to_string(pos_); }

 private:
  scan::Text text_;
  std::string_view b_;
  std::size_t pos_;
  Encoding enc_;
};

}  // namespace

RawGeometry read_ply(std::string_view b, const LoadLimits& limits) {
  const Header h = read_header(b);
  const bool binary = h.encoding != Encoding::ascii;
  const std::uint64_t available = b.size() - h.body;
  std::uint64_t need = 0;
  for (const auto& e : h.elements) {
    scan::check_count(e.count, e.min_bytes(binary), available - std::min(need, available), "'" + printable(e.name) + "' elements", limits);
    need += e.count * e.min_bytes(binary);
  }
  Body body(b, h.body, h.encoding);
  scan::Builder out;
  bool seen_vertex = false;
  std::vector<std::int64_t> corners;
  for (const auto& e : h.elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, ilist = -1;
    if (is_vertex) {
      if (seen_vertex) throw FormatError("two 'vertex' elements");
      seen_vertex = true;
      ix = e.find({"x"}), iy = e.find({"y"}), iz = e.find({"z"});
      if (ix < 0 || iy < 0 || iz < 0) throw FormatError("the vertex element has no x, y and z properties");
      inx = e.find({"nx", "normal_x"}), iny = e.find({"ny", "normal_y"}), inz = e.find({"nz", "normal_z"});
      if (inx < 0 || iny < 0 || inz < 0) inx = iny = inz = -1;
      out.xyz.reserve(3 * e.count);
      if (inx >= 0) out.nxyz.reserve(3 * e.count);
    }
    if (is_face) {
      if (!seen_vertex) throw FormatError("the face element comes before the vertex element");
      ilist = e.find({"vertex_indices", "vertex_index"});
      if (ilist < 0 || !e.properties[std::size_t(ilist)].list_count) throw FormatError("the face element has no 'vertex_indices' list");
    }
    double v[6] = {0, 0, 0, 0, 0, 0};
    for (std::uint64_t r = 0; r < e.count; ++r) {
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        if (prop.list_count) {
          const double n = body.scalar(*prop.list_count, true);
          const std::uint64_t min_item = binary ? size_of(prop.type) : 2;
          if (n > double(body.remaining() / min_item)) throw FormatError("truncated PLY: a list longer than the data left");
          const auto count = std::size_t(n);
          const bool keep = int(p) == ilist;
          if (keep) corners.resize(count);
          for (std::size_t i = 0; i < count; ++i) {
            const double x = body.scalar(prop.type, false);
            if (keep) {
              if (!(std::abs(x) < 9e18)) throw FormatError(body.where() + ": a vertex index is not a number");
              corners[i] = std::int64_t(x);
            }
          }
          if (keep) out.polygon(corners.data(), count, "face " + std::to_string(r));
        } else {
          const double x = body.scalar(prop.type, false);
          const int ip = int(p);
          if (ip == ix)
            v[0] = x;
          else if (ip == iy)
            v[1] = x;
          else if (ip == iz)
            v[2] = x;
          else if (ip == inx)
            v[3] = x;
          else if (ip == iny)
            v[4] = x;
          else if (ip == inz)
            v[5] = x;
        }
      }
      if (is_vertex) {
        out.vertex(v[0], v[1], v[2]);
        if (inx >= 0) out.normal(v[3], v[4], v[5]);
      }
    }
  }
  if (!seen_vertex) throw FormatError("the PLY file has no vertex element");
  return out.finish();
}

}  // namespace reuleaux::io
