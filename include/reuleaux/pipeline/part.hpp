// Loading a part from any supported file into what the engine analyses, and running the engine
// with the right distance for the finite-motion check: the glue of the pipeline
// load → sample with normals → moment matrix → spectrum → classify → check.
#pragma once

#include <reuleaux/io/cad.hpp>
#include <reuleaux/io/errors.hpp>
#include <reuleaux/segmentation.hpp>
#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/symmetry/group.hpp>

#include <optional>
#include <string>
#include <vector>

namespace reuleaux::pipeline {

enum class NormalMode { automatic, face, smooth, given, estimate };
/// The modes by the names of `--normals` ("auto", "face", "smooth", "given", "estimate"), for the
/// command line and the Python package alike.
const std::vector<std::pair<std::string, NormalMode>>& normal_modes();

/// What made a cloud's points, for the noise model of its normals. `automatic`: a depth camera
/// when the file says so (an organised PCD, WIDTH × HEIGHT, or a VIEWPOINT away from the
/// origin), else independent noise.
/// `depth_camera`: the error is measured on the cloud's flat regions (NormalOptions::viewpoint),
/// the camera at the given viewpoint, the file's, or the origin. `independent`: the PCA model of
/// independent position noise (laser scans, samples of a CAD part).
enum class Sensor { automatic, depth_camera, independent };
/// The sensors by the names of `--sensor` ("auto", "depth", "independent").
const std::vector<std::pair<std::string, Sensor>>& sensors();

struct PartOptions {
  /// auto: crease-aware smooth normals for meshes; the file's normals for clouds that have them,
  /// estimated ones otherwise.
  NormalMode normals = NormalMode::automatic;
  double crease_angle_deg = 40;       ///< smooth mesh normals are not averaged across sharper edges
  spatial::NormalOptions estimation;  ///< its viewpoint, when set, overrides the file's
  Sensor sensor = Sensor::automatic;
  io::LoadLimits limits;
  /// STEP and IGES: chord deflection of the tessellation used for display, grasps and distances,
  /// in output units (0: 0.1 % of the model's diagonal). The analysis samples the exact faces.
  double deflection = 0;
  /// Metres per output unit: a file that states its unit (STEP, IGES, 3MF, glTF, COLLADA) is
  /// converted to it; a file that states none is taken to be in it. Empty: the file's own.
  std::optional<double> unit_in_metres;
};

enum class PartKind { mesh, points };
/// Where the normals the engine uses came from (exact: a CAD face's own surface).
enum class NormalSource { face, smooth, given, estimated, exact };
/// "mesh", "points"; "face", "smooth", "given", "estimated", "exact": the JSON schema's words.
const char* to_string(PartKind k);
const char* to_string(NormalSource n);

/// A STEP or IGES part's exact surface beside its tessellation (Part::mesh): samples drawn from the
/// B-rep faces' own surfaces, grouped by the mesh triangle over whose parameter-plane image they
/// were drawn, the B-rep face of every triangle, and the faces' CAD types and parameters.
struct CadSurface {
  SurfaceSamples samples;                     ///< exact points and normals, quadrature weights; no noise
  std::vector<Eigen::Index> sample_triangle;  ///< the mesh triangle of each sample (ascending)
  std::vector<int> triangle_face;             ///< the B-rep face (index into `faces`) of each mesh triangle
  std::vector<io::CadFace> faces;
  std::vector<io::CadPart> parts;  ///< the instances the faces belong to (CadFace::part)
  double deflection = 0;           ///< of the tessellation, output units
  std::string file_unit;           ///< as the file names it
};

struct Part {
  std::string path;
  std::string node;  ///< the scene node, for a part read by load_parts from a file of several
  PartKind kind = PartKind::mesh;
  std::string format;      ///< lower-case extension
  TriangleMesh mesh;       ///< meshes: welded, cleaned, with normals for the chosen mode
  SurfaceSamples samples;  ///< clouds: the weighted samples; meshes: empty
  std::size_t vertices = 0, faces = 0, points = 0;
  std::size_t degenerate_faces = 0;  ///< dropped at load: zero area, or a non-finite or absurd corner
  std::size_t dropped_vertices = 0;  ///< used by no usable face
  std::size_t dropped_points = 0;    ///< non-finite or absurd coordinates, or unusable normals
  /// Clouds: each analysed point's index among the file's points (which number points +
  /// dropped_points); empty when not known.
  std::vector<Eigen::Index> source_index;
  std::size_t faces_flipped = 0;      ///< re-wound to agree with their neighbours and face outward
  std::size_t t_junctions_split = 0;  ///< cracks at T-junctions closed
  std::size_t boundary_edges = 0;     ///< edges with one face (0 for a closed mesh)
  std::string largest_gap;            ///< where the longest open edge is, when there is one
  NormalSource normals = NormalSource::smooth;
  /// Clouds whose normals were estimated under the depth-camera model: where the camera stood
  /// (samples.structured_noise is what was measured).
  std::optional<Eigen::Vector3d> viewpoint;
  std::optional<double> unit_in_metres;
  std::optional<CadSurface> cad;  ///< STEP and IGES
  bool closed = false;            ///< meshes: every edge has two faces
  double load_ms = 0, normals_ms = 0;
};

/// Whether `load_part` takes the file, by its extension (io/file_types.hpp).
bool is_supported(const std::string& path);

/// Reads and prepares a part. Throws io::LoadError (one line, naming the file) for anything unusable:
/// missing or unreadable file, unknown extension, over the limits, a header that declares more
/// data than the file holds, truncated data, no triangles or points, all points identical.
Part load_part(const std::string& path, const PartOptions& options = {});

/// A part from geometry already in memory, prepared exactly as load_part prepares a file's: a mesh
/// repaired, wound outward and given normals by `options`; points cleaned and given normals (the
/// `normals` given, one per point, or estimated when empty). `name` stands for the path in messages.
/// Throws LoadError as load_part does.
Part mesh_part(TriangleMesh mesh, const PartOptions& options = {}, const std::string& name = "mesh");
Part cloud_part(Eigen::Matrix3Xd points, Eigen::Matrix3Xd normals = {}, const PartOptions& options = {}, const std::string& name = "points");

/// The parts of an assembly stored in one file: every scene node that holds meshes (glTF, COLLADA,
/// 3MF objects, … with node transforms applied) as a part of its own; any other file is one part.
/// Throws LoadError as load_part does.
std::vector<Part> load_parts(const std::string& path, const PartOptions& options = {});

/// The bodies of a mesh part: its connected components (faces sharing a vertex after welding), each
/// a part of its own prepared as mesh_part prepares one, named "body 1", "body 2", … (largest first)
/// after the part's node; a cloud, or a mesh of one body, comes back as it is. For an assembly
/// exported as one STL or PLY.
std::vector<Part> split_bodies(const Part& part, const PartOptions& options = {});

/// The engine on a loaded part; the finite-motion check measures distances with CGAL's AABB tree
/// (meshes) or the k-d tree of the samples (clouds). `analysis_ms` receives the time taken.
Analysis analyze_part(const Part& part, const AnalysisOptions& options = {}, double* analysis_ms = nullptr);

/// The part as a graph for segmentation: mesh faces joined across edges whose dihedral angle is
/// under `crease_angle_deg` (the same angle that splits the smooth normals) and to nearby faces across
/// gaps and steps whose normals agree within it, cloud points joined to
/// their 8 nearest neighbours (both ways) whose normals agree within `neighbour_angle_deg` (or the
/// crease angle if smaller). Elements are the mesh's faces in order, or the part's samples in order.
SurfaceGraph surface_graph(const Part& part, double crease_angle_deg, double neighbour_angle_deg);

/// Segments a loaded part into patches and features (symmetry/patches.hpp); `segment_ms`
/// receives the time taken.
Segmentation segment_part(const Part& part, const PatchOptions& options, double crease_angle_deg, double* segment_ms = nullptr);

/// The part's symmetry group up to details (symmetry/group.hpp), measured with CGAL's distance to
/// the mesh (and refined onto its nearest faces), or the k-d tree of a cloud's samples. With a
/// `segmentation`, the patches' axes join the candidates and breaking regions name their patch.
/// `group_ms` receives the time taken.
SymmetryGroup symmetry_group(const Part& part, const Analysis& analysis, const GroupOptions& options = {}, const Segmentation* segmentation = nullptr,
                             double* group_ms = nullptr);

}  // namespace reuleaux::pipeline
