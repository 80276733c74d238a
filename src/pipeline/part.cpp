#include <reuleaux/io/file_types.hpp>
#include <reuleaux/lie/describe.hpp>
#include <reuleaux/spatial/mesh_distance.hpp>
#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/io/mesh_file.hpp>
#include <reuleaux/io/sandbox.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/symmetry/tessellated_screw.hpp>
#include <reuleaux/geometry/mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <functional>
#include <sstream>

namespace reuleaux::pipeline {

using io::FileType;
using io::FormatError;
using io::LoadError;
using io::RawGeometry;
using io::Reader;

namespace {

namespace fs = std::filesystem;

/// Points as read, with their normals when the file has them.
struct PointCloudFile {
  Eigen::Matrix3Xd points;
  Eigen::Matrix3Xd normals;  ///< empty when the file has none
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The whole file in memory: every format parser reads from bytes, and checks what a header
/// declares against what is there.
std::string read_bytes(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), std::streamsize(size))) throw LoadError(path, "cannot read the file (it changed or vanished while being read?)");
  return bytes;
}

/// Counts and closedness of a repaired mesh, and where its largest gap is.
void describe_mesh(Part& part) {
  part.vertices = std::size_t(part.mesh.vertices.cols());
  part.faces = std::size_t(part.mesh.faces.cols());
  part.closed = is_closed(part.mesh);  // every edge with exactly two faces
  const auto open = part.closed ? std::vector<std::pair<int, int>>{} : boundary_edges(part.mesh);
  part.boundary_edges = open.size();
  if (!open.empty()) {
    // The longest open edge says where the largest gap is.
    const auto& [a, b] = *std::max_element(open.begin(), open.end(), [&](const auto& x, const auto& y) {
      return (part.mesh.vertices.col(x.first) - part.mesh.vertices.col(x.second)).squaredNorm() <
             (part.mesh.vertices.col(y.first) - part.mesh.vertices.col(y.second)).squaredNorm();
    });
    part.largest_gap = "the open edge from " + format_vector(part.mesh.vertices.col(a)) + " to " + format_vector(part.mesh.vertices.col(b));
  }
}

void prepare_mesh(Part& part, TriangleMesh&& mesh, const PartOptions& opt) {
  part.mesh = std::move(mesh);
  const auto t0 = std::chrono::steady_clock::now();
  const MeshRepairs repairs = repair_mesh(part.mesh, opt.limits.max_coordinate);
  part.degenerate_faces = repairs.degenerate_faces;
  part.dropped_vertices = repairs.unused_vertices;
  part.t_junctions_split = repairs.t_junctions_split;
  part.faces_flipped = repairs.faces_flipped;
  if (part.mesh.faces.cols() == 0) throw LoadError(part.path, "every face is degenerate (zero area, non-finite or absurd coordinates)");
  describe_mesh(part);
  switch (opt.normals) {
    case NormalMode::face: compute_face_normals(part.mesh), part.normals = NormalSource::face; break;
    case NormalMode::given:
    case NormalMode::estimate:
      throw LoadError(part.path, "normals given or estimate apply to point clouds; use face or smooth for meshes (option normals)");
    default: compute_crease_normals(part.mesh, opt.crease_angle_deg), part.normals = NormalSource::smooth; break;
  }
  part.normals_ms = ms_since(t0);
}

/// A CAD model as a part: its tessellation welded into the part's mesh (triangles that welding
/// collapses dropped with their samples; no other repair: OpenCASCADE's triangles of adjacent
/// faces share their edges' points and are wound by the B-rep's orientation), its exact samples
/// and faces.
void prepare_cad(Part& part, io::CadModel&& m, const PartOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  TriangleMesh mesh = std::move(m.mesh);
  weld_vertices(mesh);
  const Eigen::Index nf = mesh.faces.cols();
  std::vector<Eigen::Index> renumbered(std::size_t(nf), -1);
  CadSurface c;
  Eigen::Index kept = 0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3i t = mesh.faces.col(f);
    const Eigen::Vector3d a = mesh.vertices.col(t(0)), b = mesh.vertices.col(t(1)), c3 = mesh.vertices.col(t(2));
    if (t(0) == t(1) || t(1) == t(2) || t(0) == t(2) || !((b - a).cross(c3 - a).norm() > 0)) continue;
    renumbered[std::size_t(f)] = kept;
    mesh.faces.col(kept++) = t;
    c.triangle_face.push_back(m.triangle_face[std::size_t(f)]);
  }
  mesh.faces.conservativeResize(3, kept);
  part.degenerate_faces = std::size_t(nf - kept);
  part.dropped_vertices = remove_unused_vertices(mesh);
  if (kept == 0) throw LoadError(part.path, "the tessellation has no triangle with area");
  // A triangle that welding collapses still stands for a piece of its face's parameter plane (at a
  // sphere's pole, a strip whose corners are one point): its samples go to the nearest kept
  // triangle of the same face, before it in the order or else after.
  std::vector<Eigen::Index> owner = renumbered;
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (owner[std::size_t(f)] >= 0) continue;
    const int face = m.triangle_face[std::size_t(f)];
    for (Eigen::Index g = f - 1; g >= 0 && m.triangle_face[std::size_t(g)] == face && owner[std::size_t(f)] < 0; --g)
      owner[std::size_t(f)] = renumbered[std::size_t(g)];
    for (Eigen::Index g = f + 1; g < nf && m.triangle_face[std::size_t(g)] == face && owner[std::size_t(f)] < 0; ++g)
      owner[std::size_t(f)] = renumbered[std::size_t(g)];
  }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < m.points.cols(); ++i)
    if (owner[std::size_t(m.sample_triangle[std::size_t(i)])] >= 0 && m.weights(i) > 0) keep.push_back(i);
  std::stable_sort(keep.begin(), keep.end(), [&](Eigen::Index a, Eigen::Index b) {
    return owner[std::size_t(m.sample_triangle[std::size_t(a)])] < owner[std::size_t(m.sample_triangle[std::size_t(b)])];
  });
  c.samples.points.resize(3, Eigen::Index(keep.size())), c.samples.normals.resize(3, Eigen::Index(keep.size()));
  c.samples.areas.resize(Eigen::Index(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const Eigen::Index i = keep[k];
    c.samples.points.col(Eigen::Index(k)) = m.points.col(i), c.samples.normals.col(Eigen::Index(k)) = m.normals.col(i);
    c.samples.areas(Eigen::Index(k)) = m.weights(i);
    c.sample_triangle.push_back(owner[std::size_t(m.sample_triangle[std::size_t(i)])]);
  }
  c.samples.normal_variance = Eigen::VectorXd::Zero(Eigen::Index(keep.size()));
  c.faces = std::move(m.faces), c.parts = std::move(m.parts), c.deflection = m.deflection, c.file_unit = m.file_unit;
  part.mesh = std::move(mesh);
  describe_mesh(part);
  compute_crease_normals(part.mesh, opt.crease_angle_deg);  // for display; the analysis uses the exact normals
  part.normals = NormalSource::exact;
  part.points = c.samples.size();
  part.unit_in_metres = m.unit_in_metres;
  part.cad = std::move(c);
  part.normals_ms = ms_since(t0);
}

/// The faces, samples and triangles of instance `k` of a CAD model (its placement kept), with
/// their indices renumbered.
io::CadModel instance_of(const io::CadModel& m, int k) {
  io::CadModel out;
  out.format = m.format, out.deflection = m.deflection, out.unit_in_metres = m.unit_in_metres, out.file_unit = m.file_unit;
  out.parts = {m.parts[std::size_t(k)]};
  std::vector<int> face_id(m.faces.size(), -1);
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.faces[f].part == k) face_id[f] = int(out.faces.size()), out.faces.push_back(m.faces[f]), out.faces.back().part = 0;
  std::vector<int> vertex_id(std::size_t(m.mesh.vertices.cols()), -1), triangle_id(m.triangle_face.size(), -1);
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  for (std::size_t t = 0; t < m.triangle_face.size(); ++t) {
    if (face_id[std::size_t(m.triangle_face[t])] < 0) continue;
    Eigen::Vector3i tri;
    for (int c = 0; c < 3; ++c) {
      int& v = vertex_id[std::size_t(m.mesh.faces(c, Eigen::Index(t)))];
      if (v < 0) v = int(vertices.size()), vertices.push_back(m.mesh.vertices.col(m.mesh.faces(c, Eigen::Index(t))));
      tri(c) = v;
    }
    triangle_id[t] = int(triangles.size());
    triangles.push_back(tri);
    out.triangle_face.push_back(face_id[std::size_t(m.triangle_face[t])]);
  }
  out.mesh.vertices.resize(3, Eigen::Index(vertices.size())), out.mesh.faces.resize(3, Eigen::Index(triangles.size()));
  for (std::size_t v = 0; v < vertices.size(); ++v) out.mesh.vertices.col(Eigen::Index(v)) = vertices[v];
  for (std::size_t t = 0; t < triangles.size(); ++t) out.mesh.faces.col(Eigen::Index(t)) = triangles[t];
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < m.points.cols(); ++i)
    if (face_id[std::size_t(m.sample_face[std::size_t(i)])] >= 0) keep.push_back(i);
  out.points.resize(3, Eigen::Index(keep.size())), out.normals.resize(3, Eigen::Index(keep.size())), out.weights.resize(Eigen::Index(keep.size()));
  for (std::size_t j = 0; j < keep.size(); ++j) {
    const Eigen::Index i = keep[j];
    out.points.col(Eigen::Index(j)) = m.points.col(i), out.normals.col(Eigen::Index(j)) = m.normals.col(i),
    out.weights(Eigen::Index(j)) = m.weights(i);
    out.sample_face.push_back(face_id[std::size_t(m.sample_face[std::size_t(i)])]);
    out.sample_triangle.push_back(triangle_id[std::size_t(m.sample_triangle[std::size_t(i)])]);
  }
  return out;
}

/// Whether the depths (z, the camera looking along +z from the origin) of at least 500 points, all
/// in front of it, take no more than one value in 20: a depth camera's, quantised along its rays
/// (a Kinect's disparity steps are 2.85e-3 z² m: mOSD's scenes hold 340 distinct depths in 180 000
/// points, an object cut out of one 40–130 in 3 500–21 000), where a laser scan or points sampled
/// from a surface have as many depths as points.
bool quantised_depth(const Eigen::Matrix3Xd& v) {
  std::vector<double> z;
  z.reserve(std::size_t(v.cols()));
  for (Eigen::Index i = 0; i < v.cols(); ++i)
    if (v.col(i).allFinite()) {
      if (!(v(2, i) > 0)) return false;
      z.push_back(v(2, i));
    }
  if (z.size() < 500) return false;
  std::sort(z.begin(), z.end());
  return std::size_t(std::unique(z.begin(), z.end()) - z.begin()) * 20 <= z.size();
}

/// Whether a file's cloud is a depth camera's by what the file says: an organised cloud (a depth
/// image, row by row), or a sensor placed away from the origin; or by its depths, quantised along
/// the rays from the origin. (PCL writes VIEWPOINT 0 0 0 1 0 0 0 into every PCD, whatever made the
/// points, so that alone says nothing.)
bool depth_image(const RawGeometry& raw) {
  return raw.image_height > 1 || (raw.viewpoint && raw.viewpoint->norm() > 0) || quantised_depth(raw.vertices);
}

void prepare_cloud(Part& part, RawGeometry&& raw, const PartOptions& opt) {
  // Non-finite and absurd points are dropped and counted before PCL's k-d tree sees them.
  PointCloudFile file;
  const bool with_normals = raw.normals.cols() == raw.vertices.cols();
  file.points.resize(3, raw.vertices.cols());
  if (with_normals) file.normals.resize(3, raw.vertices.cols());
  Eigen::Index k = 0;
  std::vector<Eigen::Index> kept;  // the file's index of each point passed on
  for (Eigen::Index i = 0; i < raw.vertices.cols(); ++i) {
    if (!bounded_point(raw.vertices.col(i), opt.limits.max_coordinate)) continue;
    kept.push_back(i);
    file.points.col(k) = raw.vertices.col(i);
    if (with_normals) file.normals.col(k) = raw.normals.col(i);
    ++k;
  }
  file.points.conservativeResize(3, k);
  if (with_normals) file.normals.conservativeResize(3, k);
  part.dropped_points = std::size_t(raw.vertices.cols() - k);
  if (file.points.cols() == 0) throw LoadError(part.path, "no finite points (every coordinate is non-finite or beyond ±1e15)");
  const Eigen::Vector3d lo = file.points.rowwise().minCoeff(), hi = file.points.rowwise().maxCoeff();
  if (!((hi - lo).norm() > 0)) throw LoadError(part.path, "all points are identical");
  const auto t0 = std::chrono::steady_clock::now();
  const bool has = file.normals.cols() == file.points.cols() && file.normals.cols() > 0;
  NormalMode mode = opt.normals;
  if (mode == NormalMode::automatic) mode = has ? NormalMode::given : NormalMode::estimate;
  if (mode == NormalMode::face || mode == NormalMode::smooth)
    throw LoadError(part.path, "normals face or smooth apply to meshes; use given or estimate for point clouds (option normals)");
  if (mode == NormalMode::given) {
    if (!has) throw LoadError(part.path, "normals given, but the file has no normals (option normals)");
    part.samples = spatial::with_given_normals(file.points, file.normals);
    part.normals = NormalSource::given;
  } else {
    spatial::NormalOptions estimation = opt.estimation;
    if (opt.sensor == Sensor::independent)
      estimation.viewpoint.reset();
    else if (!estimation.viewpoint && (opt.sensor == Sensor::depth_camera || depth_image(raw)))
      estimation.viewpoint = raw.viewpoint.value_or(Eigen::Vector3d::Zero());
    part.samples = spatial::estimate_normals(file.points, estimation);
    part.normals = NormalSource::estimated;
    part.viewpoint = estimation.viewpoint;
  }
  part.dropped_points += std::size_t(file.points.cols()) - part.samples.size();
  if (part.samples.size() == 0) throw LoadError(part.path, "no point has a usable normal (zero-length or non-finite)");
  // The samples keep the points' order and coordinates, some dropped: the file's index of each is
  // found by walking both.
  part.source_index.reserve(part.samples.size());
  for (Eigen::Index j = 0, q = 0; j < part.samples.points.cols(); ++j, ++q) {
    while (q < file.points.cols() && file.points.col(q) != part.samples.points.col(j)) ++q;
    if (q == file.points.cols()) {
      part.source_index.clear();
      break;
    }
    part.source_index.push_back(kept[std::size_t(q)]);
  }
  part.points = part.samples.size();
  part.normals_ms = ms_since(t0);
}

}  // namespace

const char* to_string(PartKind k) { return k == PartKind::mesh ? "mesh" : "points"; }
const std::vector<std::pair<std::string, NormalMode>>& normal_modes() {
  static const std::vector<std::pair<std::string, NormalMode>> modes = {{"auto", NormalMode::automatic},
                                                                        {"face", NormalMode::face},
                                                                        {"smooth", NormalMode::smooth},
                                                                        {"given", NormalMode::given},
                                                                        {"estimate", NormalMode::estimate}};
  return modes;
}

const std::vector<std::pair<std::string, Sensor>>& sensors() {
  static const std::vector<std::pair<std::string, Sensor>> all = {
      {"auto", Sensor::automatic}, {"depth", Sensor::depth_camera}, {"independent", Sensor::independent}};
  return all;
}

const char* to_string(NormalSource n) {
  switch (n) {
    case NormalSource::face: return "face";
    case NormalSource::smooth: return "smooth";
    case NormalSource::given: return "given";
    case NormalSource::estimated: return "estimated";
    case NormalSource::exact: return "exact";
  }
  return "?";
}

bool is_supported(const std::string& path) { return io::file_type(path) != nullptr; }

namespace {

/// A file read but not yet prepared: its geometry as the reader gave it, and for scene files the
/// node of every face.
struct Loaded {
  Part part;
  RawGeometry raw;
  std::optional<io::CadModel> cad;  ///< STEP and IGES
  std::vector<std::string> nodes;
  std::vector<int> face_node;
};

Loaded read_file(const std::string& path, const PartOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  Loaded l;
  Part& part = l.part;
  part.path = path;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw LoadError(path, "no such file");
  if (fs::is_directory(status)) throw LoadError(path, "is a directory (folders are for batch)");
  if (!fs::is_regular_file(status)) throw LoadError(path, "not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw LoadError(path, "cannot read the file (" + ec.message() + ")");
  if (size == 0) throw LoadError(path, "the file is empty");
  if (size > opt.limits.max_file_bytes)
    throw LoadError(path, "file of " + std::to_string(size) + " bytes is over the limit of " + std::to_string(opt.limits.max_file_bytes) +
                              " (option max_file_bytes)");
  if (!std::ifstream(path).good()) throw LoadError(path, "cannot open the file (permission denied?)");
  const std::string ext = io::extension_of(path);
  const FileType* type = io::file_type(path);
  if (!type) throw LoadError(path, ext.empty() ? "no file extension, so no known format" : "unknown extension '." + ext + "'");

  part.format = ext;
  RawGeometry& raw = l.raw;
  if (type->reader != Reader::scene && type->reader != Reader::cad) {
    const std::string bytes = read_bytes(path, size);
    try {
      raw = io::read_bytes_as(type->reader, bytes, opt.limits);
    } catch (const FormatError& e) {
      throw LoadError(path, e.what());
    }
    // Bodies the file names (OBJ groups and objects) are its parts, as a scene's nodes are.
    if (!raw.groups.empty() && raw.face_group.size() == std::size_t(raw.faces.cols())) {
      l.nodes = raw.groups;
      l.face_node = raw.face_group;
      if (std::find(l.face_node.begin(), l.face_node.end(), -1) != l.face_node.end()) {
        l.nodes.push_back("(no group)");
        for (int& n : l.face_node)
          if (n < 0) n = int(l.nodes.size()) - 1;
      }
    }
  } else if (type->reader == Reader::cad) {
    // STEP and IGES through OpenCASCADE, in a child process: it too can abort or loop on a
    // damaged file. Reading and meshing a healthy file of 1000 faces takes about a second.
    io::CadOptions co;
    co.deflection = opt.deflection, co.unit_in_metres = opt.unit_in_metres;
    l.cad = io::read_cad_isolated(path, co, opt.limits, 60 + 2e-5 * double(size));
  } else {
    // Scene formats (glTF, 3MF, COLLADA, …) through assimp, in a child process: it aborts or
    // hangs on some damaged files.
    // Healthy scene files read at well over 1 MB/s; the limit leaves ample room for that.
    io::MeshFile f = io::read_mesh_isolated(path, opt.limits, 10 + 2e-6 * double(size));
    part.unit_in_metres = f.unit_in_metres;
    raw.vertices = std::move(f.mesh.vertices);
    raw.faces = std::move(f.mesh.faces);
    l.nodes = std::move(f.node_names);
    l.face_node = std::move(f.face_node);
  }
  // A file's stated unit converted to the one asked for; a file without one is taken to be in it.
  if (opt.unit_in_metres && !l.cad) {
    if (part.unit_in_metres && *part.unit_in_metres != *opt.unit_in_metres) raw.vertices *= *part.unit_in_metres / *opt.unit_in_metres;
    part.unit_in_metres = opt.unit_in_metres;
  }
  part.load_ms = ms_since(t0);
  return l;
}

Part prepared(Loaded&& l, const PartOptions& opt) {
  Part& part = l.part;
  const FileType* type = io::file_type(part.path);
  const bool cloud_format = type && type->cloud && !type->mesh;
  if (l.cad) {
    part.kind = PartKind::mesh;
    prepare_cad(part, std::move(*l.cad), opt);
  } else if (cloud_format || (type && type->cloud && l.raw.faces.cols() == 0)) {
    part.kind = PartKind::points;
    prepare_cloud(part, std::move(l.raw), opt);
  } else {
    part.kind = PartKind::mesh;
    if (l.raw.faces.cols() == 0) throw LoadError(part.path, "the file holds no triangles (empty, or points and lines only)");
    TriangleMesh mesh;
    mesh.vertices = std::move(l.raw.vertices);
    mesh.faces = std::move(l.raw.faces);
    prepare_mesh(part, std::move(mesh), opt);
  }
  return std::move(part);
}

}  // namespace

Part load_part(const std::string& path, const PartOptions& opt) { return prepared(read_file(path, opt), opt); }

Part mesh_part(TriangleMesh mesh, const PartOptions& opt, const std::string& name) {
  Part part;
  part.path = name;
  part.kind = PartKind::mesh;
  if (mesh.faces.cols() == 0) throw LoadError(name, "no triangles");
  mesh.corner_normals.resize(3, 0);  // normals come from `opt`, as for a file
  prepare_mesh(part, std::move(mesh), opt);
  return part;
}

Part cloud_part(Eigen::Matrix3Xd points, Eigen::Matrix3Xd normals, const PartOptions& opt, const std::string& name) {
  Part part;
  part.path = name;
  part.kind = PartKind::points;
  RawGeometry raw;
  raw.vertices = std::move(points);
  if (normals.cols() > 0 && normals.cols() != raw.vertices.cols())
    throw LoadError(name, std::to_string(normals.cols()) + " normals for " + std::to_string(raw.vertices.cols()) + " points");
  raw.normals = std::move(normals);
  prepare_cloud(part, std::move(raw), opt);
  return part;
}

std::vector<Part> load_parts(const std::string& path, const PartOptions& opt) {
  Loaded l = read_file(path, opt);
  std::vector<Part> out;
  if (l.cad && l.cad->parts.size() > 1) {
    // A STEP or IGES assembly: every instance of the product structure is a part, placed.
    for (std::size_t k = 0; k < l.cad->parts.size(); ++k) {
      Loaded sub;
      sub.part = l.part;
      sub.part.node = l.cad->parts[k].name.empty() ? "instance " + std::to_string(k + 1) : l.cad->parts[k].name;
      sub.cad = instance_of(*l.cad, int(k));
      if (sub.cad->points.cols() == 0) continue;  // an instance without faces (wires, points)
      try {
        out.push_back(prepared(std::move(sub), opt));
      } catch (const LoadError& e) {
        throw LoadError(path, "part '" + l.cad->parts[k].name + "': " + std::string(e.what()).substr(path.size() + 2));
      }
    }
    return out;
  }
  if (l.nodes.size() <= 1) {
    out.push_back(prepared(std::move(l), opt));
    return out;
  }
  for (std::size_t k = 0; k < l.nodes.size(); ++k) {
    // The faces of node k, with the vertices they use renumbered.
    Loaded sub;
    sub.part = l.part;
    sub.part.node = l.nodes[k];
    std::vector<int> remap(std::size_t(l.raw.vertices.cols()), -1);
    std::vector<Eigen::Vector3i> faces;
    std::vector<Eigen::Index> used;
    for (Eigen::Index f = 0; f < l.raw.faces.cols(); ++f) {
      if (l.face_node[std::size_t(f)] != int(k)) continue;
      Eigen::Vector3i t;
      for (int c = 0; c < 3; ++c) {
        int& r = remap[std::size_t(l.raw.faces(c, f))];
        if (r < 0) r = int(used.size()), used.push_back(l.raw.faces(c, f));
        t(c) = r;
      }
      faces.push_back(t);
    }
    if (faces.empty()) continue;  // a node whose meshes hold only points or lines
    sub.raw.vertices.resize(3, Eigen::Index(used.size()));
    for (std::size_t i = 0; i < used.size(); ++i) sub.raw.vertices.col(Eigen::Index(i)) = l.raw.vertices.col(used[i]);
    sub.raw.faces.resize(3, Eigen::Index(faces.size()));
    for (std::size_t i = 0; i < faces.size(); ++i) sub.raw.faces.col(Eigen::Index(i)) = faces[i];
    try {
      out.push_back(prepared(std::move(sub), opt));
    } catch (const LoadError& e) {
      throw LoadError(path, "node '" + l.nodes[k] + "': " + std::string(e.what()).substr(path.size() + 2));
    }
  }
  return out;
}

std::vector<Part> split_bodies(const Part& part, const PartOptions& options) {
  if (part.kind != PartKind::mesh || part.cad) return {part};
  const TriangleMesh& m = part.mesh;
  // Union-find over the vertices the faces join.
  std::vector<int> root(std::size_t(m.vertices.cols()));
  for (std::size_t v = 0; v < root.size(); ++v) root[v] = int(v);
  std::function<int(int)> find = [&](int v) { return root[std::size_t(v)] == v ? v : root[std::size_t(v)] = find(root[std::size_t(v)]); };
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f)
    for (int c = 1; c < 3; ++c) root[std::size_t(find(m.faces(c, f)))] = find(m.faces(0, f));
  std::map<int, std::vector<Eigen::Index>> bodies;
  for (Eigen::Index f = 0; f < m.faces.cols(); ++f) bodies[find(m.faces(0, f))].push_back(f);
  if (bodies.size() <= 1) return {part};
  std::vector<std::vector<Eigen::Index>> list;
  for (auto& [r, faces] : bodies) list.push_back(std::move(faces));
  std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::vector<Part> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    TriangleMesh sub;
    sub.vertices = m.vertices;
    sub.faces.resize(3, Eigen::Index(list[k].size()));
    for (std::size_t i = 0; i < list[k].size(); ++i) sub.faces.col(Eigen::Index(i)) = m.faces.col(list[k][i]);
    Part p = mesh_part(std::move(sub), options, part.path);  // unused vertices are dropped by the repair
    p.format = part.format, p.unit_in_metres = part.unit_in_metres;
    p.node = (part.node.empty() ? "" : part.node + " / ") + "body " + std::to_string(k + 1);
    out.push_back(std::move(p));
  }
  return out;
}

Analysis analyze_part(const Part& part, const AnalysisOptions& options, double* analysis_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  Analysis a;
  if (part.cad) {
    // The exact samples: their moment matrix has the B-rep's own null space. The check moves them
    // and measures back to the tessellation, which lies within the deflection of them.
    SurfaceSamples samples = part.cad->samples;
    const MomentMatrix moments = moment_matrix(samples);
    samples.position_noise = part.cad->deflection;
    a = analyze(moments, samples, spatial::mesh_distance(part.mesh), options);
  } else if (part.kind == PartKind::mesh) {
    // Moving a coarse tessellation along its smooth surface's symmetry lands it up to a sagitta
    // away from itself: the check must allow for that, as it allows for scan noise.
    // The moment matrix is accumulated from the same quadrature samples the check moves, so they
    // are made once. (The sagitta is set after: it is not noise to subtract from C.)
    SurfaceSamples samples = quadrature_samples(part.mesh);
    MomentMatrix moments = moment_matrix(samples);
    samples.position_noise = tessellation_deviation(part.mesh);
    a = analyze(moments, samples, spatial::mesh_distance(part.mesh), options);
    // A swept helix's facets bias the continuous screw's pitch; the sweep's own step does not.
    take_tessellated_screw(part.mesh, a);
  } else if (part.samples.structured_noise > 1) {
    // A depth camera's: no noise-floor comparison. It takes the unmoved samples' distances from a
    // surface averaged over a few spacings as what a moved sample would show under a true
    // symmetry, which holds when the error is independent from sample to sample; a depth camera's
    // is correlated over a few pixels, so the unmoved samples see their white noise alone (0.18 mm
    // RMS on mOSD's pots) and a moved one the correlated error too (0.47 mm for their true spin:
    // ratios of 5-7 where the comparison allows 1.25).
    a = analyze(moment_matrix(part.samples), part.samples, spatial::sample_distance(part.samples), options);
  } else {
    const spatial::AveragedSurface surface = spatial::averaged_surface(part.samples);
    a = analyze(moment_matrix(part.samples), part.samples, spatial::sample_distance(part.samples), options, surface.floor);
  }
  if (analysis_ms) *analysis_ms = ms_since(t0);
  return a;
}

}  // namespace reuleaux::pipeline
