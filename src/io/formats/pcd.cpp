// PCD, the Point Cloud Library's format (pointclouds.org, "The PCD file format"): an ASCII header
// (VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA), then the points as
// ascii lines, binary records, or binary_compressed: two uint32 sizes and an LZF block holding
// the fields one after another (all x, then all y, …) rather than point by point.
#include "scan.hpp"

namespace reuleaux::io {
namespace {

struct Field {
  std::string name;
  char type = 'F';
  std::size_t size = 4, count = 1;
  std::size_t offset = 0;  ///< of the field's first byte in a binary record
  std::size_t column = 0;  ///< of the field's first value in an ascii line
};

/// Decompresses LZF (Marc Lehmann's liblzf format): a control byte below 32 starts a run of
/// ctrl + 1 literal bytes; otherwise it is a back-reference of length (ctrl >> 5) + 2 (with a further
/// length byte when that field is 7) to offset ((ctrl & 31) << 8 | next) + 1 behind the output.
std::string lzf_decompress(std::string_view in, std::size_t out_size) {
  std::string out;
  out.reserve(out_size);
  std::size_t i = 0;
  while (i < in.size()) {
    const unsigned ctrl = static_cast<unsigned char>(in[i++]);
    if (ctrl < 32) {
      const std::size_t n = ctrl + 1;
      if (in.size() - i < n || out_size - out.size() < n) throw FormatError("corrupt compressed PCD data (a literal run overruns)");
      out.append(in.data() + i, n);
      i += n;
    } else {
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (i >= in.size()) throw FormatError("corrupt compressed PCD data (ends inside a back-reference)");
        len += static_cast<unsigned char>(in[i++]);
      }
      len += 2;
      if (i >= in.size()) throw FormatError("corrupt compressed PCD data (ends inside a back-reference)");
      const std::size_t back = (std::size_t(ctrl & 31) << 8 | static_cast<unsigned char>(in[i++])) + 1;
      if (back > out.size() || out_size - out.size() < len) throw FormatError("corrupt compressed PCD data (a back-reference overruns)");
      for (std::size_t k = 0; k < len; ++k) out.push_back(out[out.size() - back]);  // may overlap itself
    }
  }
  if (out.size() != out_size) throw FormatError("corrupt compressed PCD data (decompressed size differs from the header's)");
  return out;
}

double field_value(const Field& f, const char* p) {
  if (f.type == 'F') return f.size == 8 ? scan::load<double>(p, false) : double(scan::load<float>(p, false));
  if (f.type == 'I') {
    switch (f.size) {
      case 1: return scan::load<std::int8_t>(p, false);
      case 2: return scan::load<std::int16_t>(p, false);
      case 4: return scan::load<std::int32_t>(p, false);
      default: return double(scan::load<std::int64_t>(p, false));
    }
  }
  switch (f.size) {
    case 1: return scan::load<std::uint8_t>(p, false);
    case 2: return scan::load<std::uint16_t>(p, false);
    case 4: return scan::load<std::uint32_t>(p, false);
    default: return double(scan::load<std::uint64_t>(p, false));
  }
}

}  // namespace

RawGeometry read_pcd(std::string_view b, const LoadLimits& limits) {
  scan::Text t{b};
  std::vector<Field> fields;
  std::vector<std::size_t> sizes, counts;
  std::string types;
  std::int64_t width = -1, height = 1, points = -1;
  std::string data;
  std::vector<double> viewpoint;  // tx ty tz qw qx qy qz
  auto list = [&](auto&& each) {
    for (std::string_view tok = t.token_on_line(); !tok.empty(); tok = t.token_on_line()) each(tok);
  };
  auto whole = [&](std::string_view tok, const char* what) {
    std::int64_t x = -1;
    if (!scan::parse(tok, x) || x < 0) throw FormatError(t.where() + ": " + what + " must be a whole number ≥ 0, got '" + printable(tok) + "'");
    return x;
  };
  while (data.empty()) {
    if (t.at_end()) throw FormatError("the PCD header has no DATA line");
    const std::string_view key = t.token_on_line();
    if (key == "FIELDS" || key == "COLUMNS")
      list([&](std::string_view n) { fields.push_back({std::string(n)}); });
    else if (key == "SIZE")
      list([&](std::string_view s) { sizes.push_back(std::size_t(whole(s, "SIZE"))); });
    else if (key == "TYPE")
      list([&](std::string_view s) { types += s.size() == 1 ? s[0] : '?'; });
    else if (key == "COUNT")
      list([&](std::string_view s) { counts.push_back(std::size_t(whole(s, "COUNT"))); });
    else if (key == "WIDTH")
      width = whole(t.token_on_line(), "WIDTH");
    else if (key == "HEIGHT")
      height = whole(t.token_on_line(), "HEIGHT");
    else if (key == "POINTS")
      points = whole(t.token_on_line(), "POINTS");
    else if (key == "VIEWPOINT")
      list([&](std::string_view v) {
        double x = 0;
        if (!scan::parse(v, x) || !std::isfinite(x)) throw FormatError(t.where() + ": VIEWPOINT must be 7 numbers, got '" + printable(v) + "'");
        viewpoint.push_back(x);
      });
    else if (key == "DATA")
      data = std::string(t.token_on_line());
    else if (!key.empty() && key != "VERSION" && key[0] != '#')
      throw FormatError(t.where() + ": unexpected '" + printable(key) + "' in the PCD header");
    t.rest_of_line();
  }
  if (fields.empty()) throw FormatError("the PCD header has no FIELDS");
  if (sizes.size() != fields.size() || types.size() != fields.size())
    throw FormatError("the PCD header's SIZE and TYPE do not list one entry per field");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) throw FormatError("the PCD header's COUNT does not list one entry per field");
  std::size_t record = 0, columns = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    f.type = types[i], f.size = sizes[i], f.count = counts[i], f.offset = record, f.column = columns;
    columns += f.count;
    const bool ok_size = f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8;
    if (!ok_size || (f.type != 'F' && f.type != 'I' && f.type != 'U') || (f.type == 'F' && f.size < 4))
      throw FormatError("field '" + printable(f.name) + "': unsupported TYPE/SIZE");
    // COUNT 0 would leave a field without a column to read (the fuzzer's first finding).
    if (f.count == 0 || f.count > 4096) throw FormatError("field '" + printable(f.name) + "': COUNT must be 1 to 4096");
    record += f.size * f.count;
  }
  if (width < 0) throw FormatError("the PCD header has no WIDTH");
  if (height == 0) throw FormatError("HEIGHT is 0 (an unorganised cloud has HEIGHT 1)");
  if (width > 0 && std::uint64_t(height) > limits.max_elements / std::uint64_t(width))
    throw FormatError("the header declares " + std::to_string(width) + " × " + std::to_string(height) + " points, over the limit of " +
                      std::to_string(limits.max_elements) + " (option max_elements)");
  const std::uint64_t n = std::uint64_t(width) * std::uint64_t(height);
  if (points >= 0 && std::uint64_t(points) != n) throw FormatError("POINTS differs from WIDTH × HEIGHT");
  auto find = [&](const char* name) -> const Field* {
    for (const auto& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  };
  const Field *x = find("x"), *y = find("y"), *z = find("z");
  if (!x || !y || !z) throw FormatError("the cloud has no x, y, z fields");
  const Field *nx = find("normal_x"), *ny = find("normal_y"), *nz = find("normal_z");
  const bool has_normals = nx && ny && nz;
  const Field* label = find("label");
  const std::size_t body = t.pos;
  const std::uint64_t left = b.size() - body;

  if (!viewpoint.empty() && viewpoint.size() != 7) throw FormatError("VIEWPOINT must be 7 numbers (tx ty tz qw qx qy qz)");
  RawGeometry g;
  g.vertices.resize(3, 0);
  if (viewpoint.size() == 7) g.viewpoint = Eigen::Vector3d(viewpoint[0], viewpoint[1], viewpoint[2]);
  if (height > 1) g.image_width = width, g.image_height = height;
  if (data == "ascii") {
    scan::check_count(n, 2 * fields.size(), left, "points", limits);
    g.vertices.resize(3, Eigen::Index(n));
    if (has_normals) g.normals.resize(3, Eigen::Index(n));
    if (label) g.labels.resize(Eigen::Index(n));
    std::vector<double> row;
    for (std::uint64_t i = 0; i < n; ++i) {
      row.clear();
      for (std::string_view tok = t.token_on_line(); !tok.empty(); tok = t.token_on_line()) {
        double v = 0;
        if (!scan::parse(tok, v)) throw FormatError(t.where() + ": not a number: '" + printable(tok) + "'");
        row.push_back(v);
      }
      if (row.empty() && t.at_end()) throw FormatError("truncated PCD: " + std::to_string(i) + " of " + std::to_string(n) + " points");
      if (row.empty()) {  // a blank line
        t.rest_of_line();
        --i;
        continue;
      }
      if (row.size() != columns)
        throw FormatError(t.where() + ": " + std::to_string(row.size()) + " values where the fields make " + std::to_string(columns));
      g.vertices.col(Eigen::Index(i)) << row[x->column], row[y->column], row[z->column];
      if (has_normals) g.normals.col(Eigen::Index(i)) << row[nx->column], row[ny->column], row[nz->column];
      if (label) g.labels(Eigen::Index(i)) = row[label->column];
      t.rest_of_line();
    }
  } else if (data == "binary") {
    scan::check_count(n, std::max<std::size_t>(record, 1), left, "points", limits);
    g.vertices.resize(3, Eigen::Index(n));
    if (has_normals) g.normals.resize(3, Eigen::Index(n));
    if (label) g.labels.resize(Eigen::Index(n));
    for (std::uint64_t i = 0; i < n; ++i) {
      const char* r = b.data() + body + i * record;
      g.vertices.col(Eigen::Index(i)) << field_value(*x, r + x->offset), field_value(*y, r + y->offset), field_value(*z, r + z->offset);
      if (has_normals)
        g.normals.col(Eigen::Index(i)) << field_value(*nx, r + nx->offset), field_value(*ny, r + ny->offset), field_value(*nz, r + nz->offset);
      if (label) g.labels(Eigen::Index(i)) = field_value(*label, r + label->offset);
    }
  } else if (data == "binary_compressed") {
    if (left < 8) throw FormatError("truncated compressed PCD: no size words");
    const auto packed = scan::load<std::uint32_t>(b.data() + body, false), unpacked = scan::load<std::uint32_t>(b.data() + body + 8 - 4, false);
    if (packed > left - 8)
      throw FormatError("truncated compressed PCD: " + std::to_string(packed) + " compressed bytes declared, " + std::to_string(left - 8) +
                        " present");
    if (std::uint64_t(unpacked) != n * record)
      throw FormatError("corrupt compressed PCD: its uncompressed size does not match the fields and point count");
    // LZF turns 3 bytes into at most 264: a larger declared size is corrupt, and would allocate.
    if (unpacked > 88ull * packed + 64) throw FormatError("corrupt compressed PCD: an uncompressed size no LZF block of this length can give");
    const std::string raw = lzf_decompress(b.substr(body + 8, packed), unpacked);
    // Field-major: field f of point i at n·offset_f + i·size_f·count_f.
    g.vertices.resize(3, Eigen::Index(n));
    if (has_normals) g.normals.resize(3, Eigen::Index(n));
    if (label) g.labels.resize(Eigen::Index(n));
    auto at = [&](const Field* f, std::uint64_t i) { return field_value(*f, raw.data() + n * f->offset + i * f->size * f->count); };
    for (std::uint64_t i = 0; i < n; ++i) {
      g.vertices.col(Eigen::Index(i)) << at(x, i), at(y, i), at(z, i);
      if (has_normals) g.normals.col(Eigen::Index(i)) << at(nx, i), at(ny, i), at(nz, i);
      if (label) g.labels(Eigen::Index(i)) = at(label, i);
    }
  } else {
    throw FormatError("unknown PCD DATA encoding '" + printable(data) + "'");
  }
  return g;
}

}  // namespace reuleaux::io
