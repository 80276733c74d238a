#include <reuleaux/io/write.hpp>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace reuleaux::io {
namespace {

std::ofstream open(const std::string& path, bool binary = false) {
  std::ofstream out(path, binary ? std::ios::binary : std::ios::out);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out.precision(7);
  return out;
}

Eigen::Vector3d face_normal(const TriangleMesh& m, Eigen::Index f) {
  const Eigen::Vector3d a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)), c = m.vertices.col(m.faces(2, f));
  return (b - a).cross(c - a).normalized();
}

template <class T>
void put(std::ofstream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace

void write_stl_binary(const std::string& path, const TriangleMesh& m) {
  auto out = open(path, true);
  char header[80] = "binary STL written by reuleaux";
  out.write(header, 80);
  put(out, std::uint32_t(m.faces.cols()));
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const Eigen::Vector3f n = face_normal(m, f).cast<float>();
    for (int i = 0; i < 3; ++i) put(out, n(i));
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 3; ++i) put(out, float(m.vertices(i, m.faces(c, f))));
    put(out, std::uint16_t(0));
  }
}

void write_stl_ascii(const std::string& path, const TriangleMesh& m) {
  auto out = open(path);
  out << "solid reuleaux\n";
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    const Eigen::Vector3d n = face_normal(m, f);
    out << " facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n  outer loop\n";
    for (int c = 0; c < 3; ++c) {
      const auto p = m.vertices.col(m.faces(c, f));
      out << "   vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid reuleaux\n";
}

void write_obj(const std::string& path, const TriangleMesh& m) {
  auto out = open(path);
  out << "# written by reuleaux\n";
  for (Eigen::Index v = 0; v < m.vertices.cols(); ++v) out << "v " << m.vertices(0, v) << ' ' << m.vertices(1, v) << ' ' << m.vertices(2, v) << '\n';
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) out << "f " << m.faces(0, f) + 1 << ' ' << m.faces(1, f) + 1 << ' ' << m.faces(2, f) + 1 << '\n';
}

void write_off(const std::string& path, const TriangleMesh& m) {
  auto out = open(path);
  out << "OFF\n" << m.vertices.cols() << ' ' << m.faces.cols() << " 0\n";
  for (Eigen::Index v = 0; v < m.vertices.cols(); ++v) out << m.vertices(0, v) << ' ' << m.vertices(1, v) << ' ' << m.vertices(2, v) << '\n';
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) out << "3 " << m.faces(0, f) << ' ' << m.faces(1, f) << ' ' << m.faces(2, f) << '\n';
}

void write_ply_mesh(const std::string& path, const TriangleMesh& m, bool binary) {
  auto out = open(path, binary);
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\nelement vertex " << m.vertices.cols()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.faces.cols()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index v = 0; v < m.vertices.cols(); ++v) {
    if (binary)
      for (int i = 0; i < 3; ++i) put(out, float(m.vertices(i, v)));
    else
      out << m.vertices(0, v) << ' ' << m.vertices(1, v) << ' ' << m.vertices(2, v) << '\n';
  }
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) {
    if (binary) {
      put(out, std::uint8_t(3));
      for (int c = 0; c < 3; ++c) put(out, std::int32_t(m.faces(c, f)));
    } else {
      out << "3 " << m.faces(0, f) << ' ' << m.faces(1, f) << ' ' << m.faces(2, f) << '\n';
    }
  }
}

void write_ply_cloud(const std::string& path, const SurfaceSamples& s, bool with_normals, bool binary) {
  auto out = open(path, binary);
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\nelement vertex " << s.points.cols()
      << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_normals) out << "property float nx\nproperty float ny\nproperty float nz\n";
  out << "end_header\n";
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    if (binary) {
      for (int k = 0; k < 3; ++k) put(out, float(s.points(k, i)));
      if (with_normals)
        for (int k = 0; k < 3; ++k) put(out, float(s.normals(k, i)));
    } else {
      out << s.points(0, i) << ' ' << s.points(1, i) << ' ' << s.points(2, i);
      if (with_normals) out << ' ' << s.normals(0, i) << ' ' << s.normals(1, i) << ' ' << s.normals(2, i);
      out << '\n';
    }
  }
}

void write_xyz(const std::string& path, const SurfaceSamples& s, bool with_normals) {
  auto out = open(path);
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    out << s.points(0, i) << ' ' << s.points(1, i) << ' ' << s.points(2, i);
    if (with_normals) out << ' ' << s.normals(0, i) << ' ' << s.normals(1, i) << ' ' << s.normals(2, i);
    out << '\n';
  }
}

void write_pcd_ascii(const std::string& path, const SurfaceSamples& s, bool with_normals) {
  auto out = open(path);
  out << "# .PCD v0.7 - written by reuleaux\nVERSION 0.7\nFIELDS x y z" << (with_normals ? " normal_x normal_y normal_z" : "") << "\nSIZE 4 4 4"
      << (with_normals ? " 4 4 4" : "") << "\nTYPE F F F" << (with_normals ? " F F F" : "") << "\nCOUNT 1 1 1" << (with_normals ? " 1 1 1" : "")
      << "\nWIDTH " << s.points.cols() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << s.points.cols() << "\nDATA ascii\n";
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    out << s.points(0, i) << ' ' << s.points(1, i) << ' ' << s.points(2, i);
    if (with_normals) out << ' ' << s.normals(0, i) << ' ' << s.normals(1, i) << ' ' << s.normals(2, i);
    out << '\n';
  }
}

}  // namespace reuleaux::io
