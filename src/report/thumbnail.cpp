// Thumbnails for the batch index: a software z-buffer, and a PNG writer without zlib (stored
// deflate blocks, RFC 1951 §3.2.4; CRC-32 and Adler-32 as in RFC 1950/2083's reference code).
#include <reuleaux/report/html.hpp>
#include <reuleaux/report/thumbnail.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace reuleaux::report {

Eigen::Vector3d default_view(const std::optional<Eigen::Vector3d>& avoid) {
  Eigen::Vector3d look = Eigen::Vector3d(0.9, 0.6, 1.2).normalized();
  if (!avoid || !(avoid->norm() > 0)) return look;
  const Eigen::Vector3d a = avoid->normalized();
  if (std::abs(look.dot(a)) <= std::cos(50 * M_PI / 180)) return look;
  Eigen::Vector3d side = look - look.dot(a) * a;
  if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitX() - a.x() * a;
  if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitY();
  side.normalize();
  return (std::sin(70 * M_PI / 180) * side + std::cos(70 * M_PI / 180) * (look.dot(a) < 0 ? -1.0 : 1.0) * a).normalized();
}

Image thumbnail(const pipeline::Part& part, int size, const std::optional<Eigen::Vector3d>& avoid) {
  Image img;
  img.width = img.height = size;
  img.rgb.assign(std::size_t(3 * size * size), 0);
  for (std::size_t i = 0; i < img.rgb.size(); i += 3) img.rgb[i] = 0xf4, img.rgb[i + 1] = 0xf5, img.rgb[i + 2] = 0xf7;  // the page's background
  const DisplayGeometry g = display_geometry(part, nullptr, 20000);
  if (g.positions.cols() == 0) return img;
  // The camera frame: right r, up u, towards the eye w (the page's up is +y turned into the view).
  const Eigen::Vector3d w = default_view(avoid);
  Eigen::Vector3d up = std::abs(w.y()) < 0.95 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d r = up.cross(w).normalized(), u = w.cross(r);
  const Eigen::Matrix3Xd p = g.positions.cast<double>();
  Eigen::Matrix3Xd q(3, p.cols());
  for (Eigen::Index i = 0; i < p.cols(); ++i) q.col(i) << r.dot(p.col(i)), u.dot(p.col(i)), w.dot(p.col(i));
  const Eigen::Vector3d lo = q.rowwise().minCoeff(), hi = q.rowwise().maxCoeff();
  const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-300});
  const double scale = 0.9 * size / extent;
  const Eigen::Vector2d mid(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
  // Pixel coordinates (x right, y down) and depth (larger: nearer the eye).
  auto px = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector3d(0.5 * size + scale * (x.x() - mid.x()), 0.5 * size - scale * (x.y() - mid.y()), x.z());
  };
  std::vector<double> depth(std::size_t(size * size), -std::numeric_limits<double>::infinity());
  auto shade = [&](int x, int y, double z, double lambert) {
    if (x < 0 || y < 0 || x >= size || y >= size) return;
    double& d = depth[std::size_t(y * size + x)];
    if (z <= d) return;
    d = z;
    // The page's blue-grey, lit from the eye (two-sided: a face seen from behind is lit alike).
    const double l = 0.35 + 0.65 * std::abs(lambert);
    std::uint8_t* c = &img.rgb[std::size_t(3 * (y * size + x))];
    c[0] = std::uint8_t(std::min(255.0, 0x5a * l + 40)), c[1] = std::uint8_t(std::min(255.0, 0x7f * l + 40)),
    c[2] = std::uint8_t(std::min(255.0, 0xa8 * l + 40));
  };
  if (g.faces.cols() > 0) {
    for (Eigen::Index f = 0; f < g.faces.cols(); ++f) {
      const Eigen::Vector3d a = px(q.col(g.faces(0, f))), b = px(q.col(g.faces(1, f))), c = px(q.col(g.faces(2, f)));
      const Eigen::Vector3d n = (p.col(g.faces(1, f)) - p.col(g.faces(0, f))).cross(p.col(g.faces(2, f)) - p.col(g.faces(0, f)));
      if (!(n.norm() > 0)) continue;
      const double lambert = n.normalized().dot(w);
      const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      if (std::abs(area) < 1e-12) continue;
      const int x0 = std::max(0, int(std::floor(std::min({a.x(), b.x(), c.x()})))),
                x1 = std::min(size - 1, int(std::ceil(std::max({a.x(), b.x(), c.x()}))));
      const int y0 = std::max(0, int(std::floor(std::min({a.y(), b.y(), c.y()})))),
                y1 = std::min(size - 1, int(std::ceil(std::max({a.y(), b.y(), c.y()}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double sx = x + 0.5, sy = y + 0.5;  // barycentric coordinates of the pixel's centre
          const double l1 = ((c.x() - b.x()) * (sy - b.y()) - (c.y() - b.y()) * (sx - b.x())) / area;
          const double l2 = ((a.x() - c.x()) * (sy - c.y()) - (a.y() - c.y()) * (sx - c.x())) / area;
          const double l3 = 1 - l1 - l2;
          if (l1 < 0 || l2 < 0 || l3 < 0) continue;
          shade(x, y, l1 * a.z() + l2 * b.z() + l3 * c.z(), lambert);
        }
    }
  } else {
    const int radius = std::max(1, int(std::lround(0.6 * size / std::sqrt(double(p.cols())))));
    for (Eigen::Index i = 0; i < p.cols(); ++i) {
      const Eigen::Vector3d s = px(q.col(i));
      const double lambert = g.normals.cols() == p.cols() ? g.normals.col(i).cast<double>().dot(w) : 1.0;
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx)
          if (dx * dx + dy * dy <= radius * radius) shade(int(s.x()) + dx, int(s.y()) + dy, s.z(), lambert);
    }
  }
  return img;
}

namespace {

std::uint32_t crc32(const std::string& bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) c = table[(c ^ b) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

void put32(std::string& out, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) out += char((x >> s) & 0xff);
}

void chunk(std::string& out, const char* type, const std::string& body) {
  put32(out, std::uint32_t(body.size()));
  const std::string typed = std::string(type, 4) + body;
  out += typed;
  put32(out, crc32(typed));
}

}  // namespace

std::string png(const Image& image) {
  std::string raw;  // each row: filter type 0, then its RGB bytes
  for (int y = 0; y < image.height; ++y) {
    raw += char(0);
    raw.append(reinterpret_cast<const char*>(&image.rgb[std::size_t(3 * y * image.width)]), std::size_t(3 * image.width));
  }
  std::string z = "\x78\x01";  // zlib: deflate, 32 K window, no preset dictionary, fastest
  for (std::size_t at = 0; at < raw.size() || at == 0;) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    const bool last = at + n >= raw.size();
    z += char(last ? 1 : 0);  // BFINAL, BTYPE = 00 (stored)
    z += char(n & 0xff), z += char(n >> 8), z += char(~n & 0xff), z += char((~n >> 8) & 0xff);
    z.append(raw, at, n);
    at += n;
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;  // Adler-32 of the uncompressed data
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  put32(z, (b << 16) | a);
  std::string out = "\x89PNG\r\n\x1a\n";
  std::string header;
  put32(header, std::uint32_t(image.width)), put32(header, std::uint32_t(image.height));
  header += char(8), header += char(2), header += char(0), header += char(0), header += char(0);  // 8-bit RGB, no interlace
  chunk(out, "IHDR", header);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", "");
  return out;
}

}  // namespace reuleaux::report
