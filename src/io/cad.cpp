// The CAD reader in the sandbox: read_cad in a child, its model across the pipe, every index checked.
#include <reuleaux/io/cad.hpp>
#include <reuleaux/io/sandbox.hpp>

#include "bytes.hpp"

#include <algorithm>
#include <cmath>

namespace reuleaux::io {

CadModel read_cad_isolated(const std::string& path, const CadOptions& options, const LoadLimits& limits, double timeout_s) {
  const std::string reader = cad_reader_name(path);
  const std::string msg = run_isolated(path, reader, timeout_s, [&] {
    const CadModel m = read_cad(path, options, limits);
    bytes::Out o;
    o.text(m.format), o.text(m.file_unit), o.value(m.deflection), o.value(m.unit_in_metres ? *m.unit_in_metres : std::nan(""));
    o.value(std::uint64_t(m.faces.size()));
    for (const CadFace& f : m.faces) {
      o.value(int(f.type)), o.value(f.part), o.value(f.surface);
      for (double x : {f.location.x(), f.location.y(), f.location.z(), f.direction.x(), f.direction.y(), f.direction.z(), f.radius, f.minor_radius,
                       f.half_angle, f.area})
        o.value(x);
    }
    o.value(std::uint64_t(m.parts.size()));
    for (const CadPart& p : m.parts) o.text(p.name), o.matrix(p.placement), o.value(p.prototype);
    o.matrix(m.points), o.matrix(m.normals), o.matrix(m.weights), o.ints(m.sample_face), o.ints(m.sample_triangle);
    o.matrix(m.mesh.vertices), o.matrix(m.mesh.faces), o.ints(m.triangle_face);
    return o.data;
  });
  CadModel m;
  try {
    bytes::In in{msg, limits.max_elements};
    m.format = in.text(), m.file_unit = in.text(), m.deflection = in.value<double>();
    if (const double u = in.value<double>(); !std::isnan(u)) m.unit_in_metres = u;
    const auto faces = in.value<std::uint64_t>();
    if (faces > limits.max_elements) throw bytes::Malformed();
    for (std::uint64_t k = 0; k < faces; ++k) {
      CadFace f;
      const int type = in.value<int>();
      if (type < 0 || type > int(CadSurfaceType::other)) throw bytes::Malformed();
      f.type = CadSurfaceType(type), f.part = in.value<int>(), f.surface = in.value<int>();
      for (double* x : {&f.location.x(), &f.location.y(), &f.location.z(), &f.direction.x(), &f.direction.y(), &f.direction.z(), &f.radius,
                        &f.minor_radius, &f.half_angle, &f.area})
        *x = in.value<double>();
      m.faces.push_back(f);
    }
    const auto parts = in.value<std::uint64_t>();
    if (parts > limits.max_elements) throw bytes::Malformed();
    for (std::uint64_t k = 0; k < parts; ++k) {
      CadPart p;
      p.name = in.text(), p.placement = in.matrix<Eigen::Matrix4d>(), p.prototype = in.value<int>();
      m.parts.push_back(std::move(p));
    }
    m.points = in.matrix<Eigen::Matrix3Xd>(), m.normals = in.matrix<Eigen::Matrix3Xd>(), m.weights = in.matrix<Eigen::VectorXd>();
    m.sample_face = in.ints(), m.sample_triangle = in.ints();
    m.mesh.vertices = in.matrix<Eigen::Matrix3Xd>(), m.mesh.faces = in.matrix<Eigen::Matrix3Xi>();
    m.triangle_face = in.ints();
    if (!in.done()) throw bytes::Malformed();
  } catch (const bytes::Malformed&) {
    throw LoadError(path, reader + " sent a malformed result");
  }
  // Every index is checked here, where a bad one would be used.
  const auto n = m.points.cols();
  const bool consistent =
      m.normals.cols() == n && m.weights.size() == n && m.sample_face.size() == std::size_t(n) && m.sample_triangle.size() == std::size_t(n) &&
      std::all_of(m.sample_triangle.begin(), m.sample_triangle.end(), [&](int t) { return t >= 0 && t < int(m.mesh.faces.cols()); }) &&
      std::is_sorted(m.sample_triangle.begin(), m.sample_triangle.end()) && m.triangle_face.size() == std::size_t(m.mesh.faces.cols());
  auto face_ok = [&](int f) { return f >= 0 && std::size_t(f) < m.faces.size(); };
  bool ok = consistent && std::all_of(m.sample_face.begin(), m.sample_face.end(), face_ok) &&
            std::all_of(m.triangle_face.begin(), m.triangle_face.end(), face_ok);
  ok = ok && (m.mesh.faces.size() == 0 || (m.mesh.faces.minCoeff() >= 0 && m.mesh.faces.maxCoeff() < m.mesh.vertices.cols()));
  for (const CadFace& f : m.faces) ok = ok && f.part >= 0 && std::size_t(f.part) < m.parts.size();
  if (!ok) throw LoadError(path, reader + " returned an index out of range");
  return m;
}

}  // namespace reuleaux::io
