// B-rep solids built with OpenCASCADE's modelling API and written as STEP or IGES: the truth by
// construction behind the CAD reader's tests and the STEP-against-STL evaluation. Each is placed
// by a rigid motion that is not axis-aligned, so that an axis error cannot hide in a coordinate.
// Only src/shapes/cad_solids.cpp includes OpenCASCADE.
#pragma once

#include <reuleaux/shapes/shapes.hpp>

#include <string>
#include <vector>

namespace reuleaux::io {
struct CadModel;
}

namespace reuleaux::shapes::cad {

/// What a built solid is: its lower pair and parameters (Truth, in model units), and how many
/// B-rep faces of each CAD type (io::to_string names) it has.
struct Solid {
  std::string name;
  Truth truth;
  std::vector<std::pair<std::string, int>> face_types;
};

/// The names: "box", "cylinder", "cone", "sphere", "torus", "revolved_spline", "extruded_spline"
/// (an open extrusion of a closed spline profile: no caps), "filleted_block", "chamfered_block",
/// "thread" (an open screw surface: the ruled surface between two helices of one pitch), "bracket"
/// (an L-bracket with a filleted inner corner and three holes), "stepped_shaft" (three diameters,
/// chamfered ends: planes, cylinders, cones).
const std::vector<std::string>& names();

/// Builds solid `name` and writes it to `path` (.step/.stp: STEP AP214; .iges/.igs: IGES, B-rep
/// mode) in `unit` ("MM", "INCH", "M"; the coordinates are in that unit). Throws
/// std::runtime_error when OpenCASCADE fails.
Solid write(const std::string& name, const std::string& path, const std::string& unit = "MM");

/// A two-level assembly written as STEP with its product structure: "plate" (a box 40 × 30 × 5)
/// once and "pin" (a cylinder of radius 2, height 12) twice, each instance named, at the
/// placements returned (in the order plate, pin 1, pin 2; model units, mm).
std::vector<std::pair<std::string, Eigen::Matrix4d>> write_assembly(const std::string& path);

/// A prism of `teeth` square teeth about z (outer radius 50, inner 45, height 10; two planar side
/// faces per tooth flank and land: 4 × teeth side faces and two caps), written as STEP: a part of
/// many faces for timing the reader. Returns its face count.
int write_toothed_prism(const std::string& path, int teeth);

/// A B-rep tessellation (io::read_cad) as a composite whose truth is the B-rep: one piece per face,
/// with the face's CAD type and parameters (planes, cylinders and spheres as such; cones, tori and
/// surfaces of revolution as revolute; extrusions as prismatic; any other face of unknown truth),
/// each triangle's piece its face's, and the size the mesh's bounding-box diagonal.
Composite composite_of(const io::CadModel& model, const std::string& name);
/// The STEP or IGES file at `path` read by io::read_cad, tessellated at a chord deflection of
/// `relative_deflection` × its bounding-box diagonal, as composite_of that tessellation.
Composite tessellated(const std::string& path, double relative_deflection, const std::string& name);

/// The rigid motion every solid is placed by (rotation about (1, 2, 3) by 0.7 rad, then a shift
/// of (3, −2, 5)).
Eigen::Matrix4d placement();

}  // namespace reuleaux::shapes::cad
