#include <reuleaux/io/mesh_distance.hpp>
#include <reuleaux/io/mesh_file.hpp>
#include <reuleaux/io/part.hpp>
#include <reuleaux/mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace reuleaux::io {
namespace {

namespace fs = std::filesystem;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string extension_of(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty()) ext = ext.substr(1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

/// The lines of a text header up to (and including) `terminator`, at most 64 KiB.
std::vector<std::string> header_lines(const std::string& path, const std::string& terminator) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;
  std::string line;
  std::size_t total = 0;
  while (total < 65536 && std::getline(in, line)) {
    total += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
    if (line.rfind(terminator, 0) == 0) break;
  }
  return lines;
}

/// Element counts that headers declare, checked against the file size before any reader sees
/// them (a reader trusting "element vertex 4000000000" would try to allocate it).
void check_declared_sizes(const std::string& path, const std::string& ext, std::uintmax_t size,
                          const LoadLimits& limits, bool& ply_has_faces) {
  auto too_many = [&](std::uint64_t n, std::uint64_t min_bytes_each, const std::string& what) {
    if (n > limits.max_elements)
      throw LoadError(path, "the header declares " + std::to_string(n) + " " + what + ", over the limit of " +
                                std::to_string(limits.max_elements) + " (see --max-elements)");
    if (n > 0 && n * min_bytes_each > size)
      throw LoadError(path, "truncated or corrupt: the header declares " + std::to_string(n) + " " + what +
                                " but the file has only " + std::to_string(size) + " bytes");
  };
  if (ext == "stl") {
    std::ifstream in(path, std::ios::binary);
    char head[84] = {};
    in.read(head, 84);
    const bool ascii = std::strncmp(head, "solid", 5) == 0;
    std::uint32_t n = 0;
    std::memcpy(&n, head + 80, 4);
    // An ASCII STL starts with "solid"; some binary ones do too, and then the size tells.
    const bool binary = !ascii || (in.gcount() == 84 && size == 84 + 50ull * n);
    if (binary) {
      if (in.gcount() < 84) throw LoadError(path, "truncated binary STL: shorter than its 84-byte header");
      if (std::uint64_t(n) > limits.max_elements) too_many(n, 50, "triangles");
      if (size < 84 + 50ull * n)
        throw LoadError(path, "truncated binary STL: the header declares " + std::to_string(n) + " triangles (" +
                                  std::to_string(84 + 50ull * n) + " bytes) but the file has " + std::to_string(size));
    }
  } else if (ext == "ply") {
    const auto lines = header_lines(path, "end_header");
    if (lines.empty() || lines[0] != "ply") throw LoadError(path, "not a PLY file (no 'ply' magic line)");
    bool binary = false;
    for (const auto& l : lines) {
      std::istringstream ss(l);
      std::string a, b;
      std::uint64_t n = 0;
      ss >> a >> b;
      if (a == "format") binary = b != "ascii";
      if (a == "element" && (ss >> n)) {
        too_many(n, binary ? 1 : 2, b + " elements");
        if (b == "face" && n > 0) ply_has_faces = true;
      }
    }
  } else if (ext == "off") {
    const auto lines = header_lines(path, "\x01");  // no terminator: the first lines suffice
    std::size_t i = 0;
    while (i < lines.size() && (lines[i].empty() || lines[i][0] == '#')) ++i;
    if (i < lines.size() && lines[i].find("OFF") != std::string::npos) {
      std::istringstream ss(lines[i].size() > 3 ? lines[i].substr(lines[i].find("OFF") + 3) : "");
      std::uint64_t nv = 0, nf = 0;
      if (!(ss >> nv >> nf)) {
        ++i;
        while (i < lines.size() && (lines[i].empty() || lines[i][0] == '#')) ++i;
        if (i < lines.size()) std::istringstream(lines[i]) >> nv >> nf;
      }
      too_many(nv, 6, "vertices");
      too_many(nf, 8, "faces");
    }
  } else if (ext == "pcd") {
    bool binary = false;
    std::uint64_t n = 0;
    for (const auto& l : header_lines(path, "DATA")) {
      std::istringstream ss(l);
      std::string key;
      ss >> key;
      if (key == "POINTS") ss >> n;
      if (key == "DATA") {
        std::string kind;
        ss >> kind;
        binary = kind == "binary";
      }
    }
    too_many(n, binary ? 12 : 2, "points");
  }
}

void prepare_mesh(Part& part, MeshFile&& file, const PartOptions& opt) {
  part.format = file.format;
  part.unit_in_metres = file.unit_in_metres;
  part.mesh = std::move(file.mesh);
  const auto t0 = std::chrono::steady_clock::now();
  weld_vertices(part.mesh);
  part.degenerate_faces = remove_degenerate_faces(part.mesh);
  if (part.mesh.faces.cols() == 0) throw LoadError(part.path, "every face is degenerate (zero area or non-finite)");
  part.vertices = std::size_t(part.mesh.vertices.cols());
  part.faces = std::size_t(part.mesh.faces.cols());
  part.closed = is_closed(part.mesh);
  switch (opt.normals) {
    case NormalMode::face: compute_face_normals(part.mesh), part.normals = "face"; break;
    case NormalMode::given:
    case NormalMode::estimate:
      throw LoadError(part.path, "--normals given/estimate apply to point clouds; use face or smooth for meshes");
    default: compute_crease_normals(part.mesh, opt.crease_angle_deg), part.normals = "smooth"; break;
  }
  part.normals_ms = ms_since(t0);
}

void prepare_cloud(Part& part, PointCloudFile&& file, const PartOptions& opt) {
  part.format = file.format;
  part.dropped_points = file.dropped;
  if (file.points.cols() == 0) throw LoadError(part.path, "no finite points");
  const Eigen::Vector3d lo = file.points.rowwise().minCoeff(), hi = file.points.rowwise().maxCoeff();
  if (!((hi - lo).norm() > 0)) throw LoadError(part.path, "all points are identical");
  const auto t0 = std::chrono::steady_clock::now();
  const bool has = file.normals.cols() == file.points.cols() && file.normals.cols() > 0;
  NormalMode mode = opt.normals;
  if (mode == NormalMode::automatic) mode = has ? NormalMode::given : NormalMode::estimate;
  if (mode == NormalMode::face || mode == NormalMode::smooth)
    throw LoadError(part.path, "--normals face/smooth apply to meshes; use given or estimate for point clouds");
  if (mode == NormalMode::given) {
    if (!has) throw LoadError(part.path, "--normals given, but the file has no normals");
    part.samples = with_given_normals(file.points, file.normals);
    part.normals = "given";
  } else {
    part.samples = estimate_normals(file.points, opt.estimation);
    part.normals = "estimated";
  }
  part.dropped_points += std::size_t(file.points.cols()) - part.samples.size();
  if (part.samples.size() == 0) throw LoadError(part.path, "no point has a usable normal (zero-length or non-finite)");
  part.points = part.samples.size();
  part.normals_ms = ms_since(t0);
}

}  // namespace

std::optional<NormalMode> parse_normal_mode(const std::string& s) {
  if (s == "auto") return NormalMode::automatic;
  if (s == "face") return NormalMode::face;
  if (s == "smooth") return NormalMode::smooth;
  if (s == "given") return NormalMode::given;
  if (s == "estimate" || s == "estimated") return NormalMode::estimate;
  return std::nullopt;
}

const std::vector<std::string>& mesh_extensions() {
  static const std::vector<std::string> e = {"stl", "obj", "ply", "off", "gltf", "glb", "3mf", "dae", "fbx", "3ds", "amf"};
  return e;
}
const std::vector<std::string>& cloud_extensions() {
  static const std::vector<std::string> e = {"pcd", "xyz", "pwn", "txt", "ply"};
  return e;
}
bool is_supported(const std::string& path) {
  const std::string ext = extension_of(path);
  auto in = [&](const std::vector<std::string>& v) { return std::find(v.begin(), v.end(), ext) != v.end(); };
  return in(mesh_extensions()) || in(cloud_extensions());
}

Part load_part(const std::string& path, const PartOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  Part part;
  part.path = path;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw LoadError(path, "no such file");
  if (fs::is_directory(status)) throw LoadError(path, "is a directory (use `reuleaux batch` for folders)");
  if (!fs::is_regular_file(status)) throw LoadError(path, "not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw LoadError(path, "cannot read the file (" + ec.message() + ")");
  if (size == 0) throw LoadError(path, "the file is empty");
  if (size > opt.limits.max_file_bytes)
    throw LoadError(path, "file of " + std::to_string(size) + " bytes is over the limit of " +
                              std::to_string(opt.limits.max_file_bytes) + " (see --max-bytes)");
  if (!std::ifstream(path).good()) throw LoadError(path, "cannot open the file (permission denied?)");
  const std::string ext = extension_of(path);
  if (!is_supported(path))
    throw LoadError(path, ext.empty() ? "no file extension, so no known format" : "unknown extension '." + ext + "'");

  bool ply_has_faces = false;
  check_declared_sizes(path, ext, size, opt.limits, ply_has_faces);
  const bool cloud = ext == "pcd" || ext == "xyz" || ext == "pwn" || ext == "txt" || (ext == "ply" && !ply_has_faces);
  if (cloud) {
    part.kind = "points";
    PointCloudFile f = (ext == "pcd" || ext == "ply") ? read_pcl_cloud(path, opt.limits) : read_text_cloud(path, opt.limits);
    part.load_ms = ms_since(t0);
    prepare_cloud(part, std::move(f), opt);
  } else {
    part.kind = "mesh";
    MeshFile f = read_mesh(path, opt.limits);
    part.load_ms = ms_since(t0);
    prepare_mesh(part, std::move(f), opt);
  }
  return part;
}

Analysis analyze_part(const Part& part, const AnalysisOptions& options, double* analysis_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  Analysis a;
  if (part.kind == "mesh") {
    // Moving a coarse tessellation along its smooth surface's symmetry lands it up to a sagitta
    // away from itself: the check must allow for that, as it allows for scan noise.
    // The moment matrix is accumulated from the same quadrature samples the check moves, so they
    // are made once. (The sagitta is set after: it is not noise to subtract from C.)
    SurfaceSamples samples = quadrature_samples(part.mesh);
    MomentMatrix moments = moment_matrix(samples);
    samples.position_noise = tessellation_deviation(part.mesh);
    a = analyze(moments, samples, mesh_distance(part.mesh), options);
  } else {
    a = analyze(moment_matrix(part.samples), part.samples, sample_distance(part.samples), options);
  }
  if (analysis_ms) *analysis_ms = ms_since(t0);
  return a;
}

}  // namespace reuleaux::io
