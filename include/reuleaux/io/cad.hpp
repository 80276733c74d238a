// CAD files as engineers keep them: STEP (AP203/214/242) and IGES through OpenCASCADE. What the
// engine needs of a B-rep, in Eigen types: samples drawn from every face's own surface (points and
// normals exact to the kernel's precision, weighted by quadrature of the surface's area element
// over the face's trimmed parameter domain), every face's surface type and parameters, a
// tessellation for display, grasps and distances, the file's length unit and its product structure.
// Only src/io/cad_occt.cpp includes OpenCASCADE; the sandbox runs it in a child process.
#pragma once

#include <reuleaux/geometry/surface.hpp>
#include <reuleaux/io/errors.hpp>

#include <optional>
#include <string>
#include <vector>

namespace reuleaux::io {

/// The geometric surface a B-rep face lies on, by OpenCASCADE's GeomAbs_SurfaceType.
enum class CadSurfaceType { plane, cylinder, cone, sphere, torus, revolution, extrusion, bspline, bezier, offset, other };
/// "plane", "cylinder", "cone", "sphere", "torus", "revolution", "extrusion", "bspline", "bezier",
/// "offset", "other": the JSON schema's `cad_type`.
const char* to_string(CadSurfaceType t);

/// One B-rep face, in the model's coordinates (placements applied) and output units.
struct CadFace {
  CadSurfaceType type = CadSurfaceType::other;
  /// plane: a point and the unit normal (outward when the face is reversed accordingly);
  /// cylinder, cone, torus, revolution: a point on the axis and its direction; sphere: the centre;
  /// extrusion: the direction of extrusion (location unused).
  Eigen::Vector3d location = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::Zero();
  double radius = 0;        ///< cylinder, sphere; cone: at `location`; torus: major
  double minor_radius = 0;  ///< torus
  double half_angle = 0;    ///< cone: between the surface and its axis, rad
  double area = 0;          ///< by the samples' quadrature
  int part = 0;             ///< index into CadModel::parts
  /// Faces on one geometric surface (a cylinder split at its seam, a plane cut by a slot) share
  /// this id: the same type and parameters within 1e-9 of the model's size.
  int surface = 0;
};

/// One instance of a part in the product structure.
struct CadPart {
  std::string name;                                         ///< the instance's name, else its product's; "" when the file names none
  Eigen::Matrix4d placement = Eigen::Matrix4d::Identity();  ///< of the instance in the model (composed through the assembly tree)
  int prototype = 0;                                        ///< instances of one product share this index
};

struct CadModel {
  std::string format;  ///< "step" or "iges"
  std::vector<CadFace> faces;
  std::vector<CadPart> parts;
  /// The exact samples: on face `sample_face[i]`, area weights by quadrature (output units²),
  /// drawn over the parameter-plane triangle of mesh triangle `sample_triangle[i]` (ascending).
  Eigen::Matrix3Xd points, normals;
  Eigen::VectorXd weights;
  std::vector<int> sample_face, sample_triangle;
  /// OpenCASCADE's tessellation at `deflection`, with the face of every triangle.
  TriangleMesh mesh;
  std::vector<int> triangle_face;
  double deflection = 0;                 ///< the chord deflection used, output units
  std::optional<double> unit_in_metres;  ///< of the output (the file's unless converted)
  std::string file_unit;                 ///< the length unit the file declares, as it names it ("MILLIMETRE", "INCH", …)
};

struct CadOptions {
  /// Chord deflection of the tessellation, in output units; 0: 0.1 % of the model's bounding-box
  /// diagonal. (The samples do not depend on it beyond the trimmed domain's boundary.)
  double deflection = 0;
  double angular_deflection = 0.25;  ///< rad, of the tessellation
  /// Convert to this unit (metres per unit); empty: keep the file's.
  std::optional<double> unit_in_metres;
};

/// Whether `path` is read as IGES (.iges, .igs in any case); every other CAD path is STEP.
bool is_iges(const std::string& path);
/// "the STEP reader (OpenCASCADE)" or "the IGES reader (OpenCASCADE)", as errors name it.
std::string cad_reader_name(const std::string& path);

/// Reads a STEP or IGES file. Throws LoadError with the reason: unreadable, not STEP/IGES,
/// no shape transferred, or no face with area.
CadModel read_cad(const std::string& path, const CadOptions& options = {}, const LoadLimits& limits = {});

/// read_cad in a forked child (OpenCASCADE can abort or loop on a damaged file): the same result,
/// or a LoadError naming how the reader failed. `timeout_s` ≤ 0: no limit.
CadModel read_cad_isolated(const std::string& path, const CadOptions& options, const LoadLimits& limits, double timeout_s);

/// Metres per unit for "mm", "cm", "m", "in", "ft", "um", "km" and their long names in either
/// spelling and any case (as STEP and IGES files name their units: "MILLIMETRE", "INCH"); empty
/// when unknown.
std::optional<double> length_unit(const std::string& name);

}  // namespace reuleaux::io
