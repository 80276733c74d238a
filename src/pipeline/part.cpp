#include <reuleaux/io/file_types.hpp>
#include <reuleaux/lie/describe.hpp>
#include <reuleaux/spatial/mesh_distance.hpp>
#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/io/mesh_file.hpp>
#include <reuleaux/io/sandbox.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/geometry/mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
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

void prepare_mesh(Part& part, TriangleMesh&& mesh, const PartOptions& opt) {
  part.mesh = std::move(mesh);
  const auto t0 = std::chrono::steady_clock::now();
  const MeshRepairs repairs = repair_mesh(part.mesh, opt.limits.max_coordinate);
  part.degenerate_faces = repairs.degenerate_faces;
  part.dropped_vertices = repairs.unused_vertices;
  part.t_junctions_split = repairs.t_junctions_split;
  part.faces_flipped = repairs.faces_flipped;
  if (part.mesh.faces.cols() == 0) throw LoadError(part.path, "every face is degenerate (zero area, non-finite or absurd coordinates)");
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
  switch (opt.normals) {
    case NormalMode::face: compute_face_normals(part.mesh), part.normals = NormalSource::face; break;
    case NormalMode::given:
    case NormalMode::estimate:
      throw LoadError(part.path, "normals given or estimate apply to point clouds; use face or smooth for meshes (option normals)");
    default: compute_crease_normals(part.mesh, opt.crease_angle_deg), part.normals = NormalSource::smooth; break;
  }
  part.normals_ms = ms_since(t0);
}

void prepare_cloud(Part& part, RawGeometry&& raw, const PartOptions& opt) {
  // Non-finite and absurd points are dropped and counted before PCL's k-d tree sees them.
  PointCloudFile file;
  const bool with_normals = raw.normals.cols() == raw.vertices.cols();
  file.points.resize(3, raw.vertices.cols());
  if (with_normals) file.normals.resize(3, raw.vertices.cols());
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < raw.vertices.cols(); ++i) {
    if (!bounded_point(raw.vertices.col(i), opt.limits.max_coordinate)) continue;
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
    part.samples = spatial::estimate_normals(file.points, opt.estimation);
    part.normals = NormalSource::estimated;
  }
  part.dropped_points += std::size_t(file.points.cols()) - part.samples.size();
  if (part.samples.size() == 0) throw LoadError(part.path, "no point has a usable normal (zero-length or non-finite)");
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

const char* to_string(NormalSource n) {
  switch (n) {
    case NormalSource::face: return "face";
    case NormalSource::smooth: return "smooth";
    case NormalSource::given: return "given";
    case NormalSource::estimated: return "estimated";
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
  if (type->reader != Reader::scene) {
    const std::string bytes = read_bytes(path, size);
    try {
      raw = io::read_bytes_as(type->reader, bytes, opt.limits);
    } catch (const FormatError& e) {
      throw LoadError(path, e.what());
    }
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
  part.load_ms = ms_since(t0);
  return l;
}

Part prepared(Loaded&& l, const PartOptions& opt) {
  Part& part = l.part;
  const FileType* type = io::file_type(part.path);
  const bool cloud_format = type && type->cloud && !type->mesh;
  if (cloud_format || (type && type->cloud && l.raw.faces.cols() == 0)) {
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

Analysis analyze_part(const Part& part, const AnalysisOptions& options, double* analysis_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  Analysis a;
  if (part.kind == PartKind::mesh) {
    // Moving a coarse tessellation along its smooth surface's symmetry lands it up to a sagitta
    // away from itself: the check must allow for that, as it allows for scan noise.
    // The moment matrix is accumulated from the same quadrature samples the check moves, so they
    // are made once. (The sagitta is set after: it is not noise to subtract from C.)
    SurfaceSamples samples = quadrature_samples(part.mesh);
    MomentMatrix moments = moment_matrix(samples);
    samples.position_noise = tessellation_deviation(part.mesh);
    a = analyze(moments, samples, spatial::mesh_distance(part.mesh), options);
  } else {
    a = analyze(moment_matrix(part.samples), part.samples, spatial::sample_distance(part.samples), options);
  }
  if (analysis_ms) *analysis_ms = ms_since(t0);
  return a;
}

}  // namespace reuleaux::pipeline
