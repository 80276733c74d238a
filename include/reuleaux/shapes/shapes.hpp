// Analytic test surfaces with known symmetry: the ground truth behind the tests, the bundled
// sample parts and the evaluation harness. Every shape is tessellated from its parametrisation,
// with the exact surface normal at each corner, and placed by a rigid motion and a scale.
#pragma once

#include <reuleaux/lie/se3.hpp>
#include <reuleaux/geometry/surface.hpp>
#include <reuleaux/symmetry/classify.hpp>
#include <reuleaux/segmentation.hpp>

#include <random>
#include <string>
#include <vector>

namespace reuleaux::shapes {

/// What a shape is, in the coordinates of its mesh.
struct Truth {
  LowerPair pair = LowerPair::none;
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero(), axis_direction = Eigen::Vector3d::UnitZ();
  double pitch = 0;                                      ///< helical: per full turn, signed
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< prismatic
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(), point = Eigen::Vector3d::Zero();
  double size = 0;  ///< bounding-box diagonal
};

struct Shape {
  std::string name;
  TriangleMesh mesh;  ///< with exact corner normals
  Truth truth;
};

/// Tessellation density: segments per full turn of any periodic parameter, and per unit length.
struct Resolution {
  int segments_per_turn = 96;
  int segments_per_unit = 24;
};

/// The names of all shapes, in a fixed order.
const std::vector<std::string>& names();

/// A shape by name, in canonical position. Throws std::invalid_argument for an unknown name.
Shape make(const std::string& name, const Resolution& res = {});

/// Two grippable parts (no continuous symmetry) that are not parametric patches, for the grasp
/// tests and benchmark: a regular tetrahedron (corners (±1, ±1, ±1) with an even number of minus
/// signs), and a bolt-like part, a hexagonal head (across corners 2, height 0.6) on a round shank
/// (radius 0.5, length 2) as one closed, welded surface with crease-aware normals; `segments` (a
/// multiple of 6) per turn.
Shape tetrahedron();
Shape hex_bolt(int segments = 48);
/// A random blob with no symmetry: a sphere of radius 1 (an icosahedron subdivided four times,
/// 5120 faces) whose radius grows by six Gaussian bumps of random centres, heights 0.15–0.4 and
/// widths 0.3–0.6 rad, drawn from `seed`; smooth normals. Truth: none.
Shape blob(std::uint64_t seed);

/// Closed solids with a known finite symmetry group, the truth of the symmetry-group tests:
/// centred at the origin, main axis z, flat faces (face normals), not welded across pieces.
/// The profile (counter-clockwise, star-shaped about the origin) swept from z = −h/2 to h/2 in
/// `layers` bands, turned by `twist` (rad) from bottom to top, capped by fans: a regular n-gon
/// gives D_n (proper rotations) and, untwisted, the mirrors of D_nh; twisted, D_n and no mirror.
TriangleMesh extruded(const std::vector<Eigen::Vector2d>& profile, double height, int layers = 1, double twist = 0);
/// The regular n-gon of circumradius r, one corner on +x.
std::vector<Eigen::Vector2d> regular_polygon(int n, double r);
/// A regular n-gonal antiprism (top turned by π/n against the bottom): D_n proper, D_nd in all.
TriangleMesh antiprism(int n, double radius, double height);
/// A box of the given edge lengths (D2; a cube: O).
TriangleMesh box(double x, double y, double z);
/// The regular icosahedron with corners (0, ±1, ±φ) and their cyclic shifts, scaled to `radius` (I).
TriangleMesh icosahedron(double radius = 1);
/// A spur gear: `teeth` trapezoidal teeth between radii `inner` and `outer` (D_teeth); its profile
/// (four corners per tooth) for extruded().
TriangleMesh gear(int teeth, double outer, double inner, double height);
std::vector<Eigen::Vector2d> gear_profile(int teeth, double outer, double inner);
/// A wheel rim: a ring (radii 1 and 0.9, width 0.3), a hub and `spokes` bars joining them (D_spokes).
TriangleMesh spoked_rim(int spokes);
/// Several meshes as one (faces re-indexed; nothing welded).
TriangleMesh merged(const std::vector<TriangleMesh>& parts);
/// x ↦ R x + t applied to a mesh (normals turned alike).
TriangleMesh moved(const TriangleMesh& m, const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

/// Moves a shape (mesh and truth) by g after scaling it by `scale` about the origin.
Shape place(const Shape& s, const SE3<double>& g, double scale);

/// `count` points drawn uniformly by area with their exact (interpolated) normals and equal
/// area weights; `position_noise` (input units, per coordinate, Gaussian) is added to the points.
/// `faces`, when given, receives the face each point was drawn on.
SurfaceSamples sample(const Shape& s, std::size_t count, double position_noise, std::mt19937_64& rng, std::vector<Eigen::Index>* faces = nullptr);

/// The truth of a shape with respect to a classified Symmetry: angle between axes (deg, for
/// revolute/helical/cylindrical/prismatic/planar), offset of the axis, centre or plane relative to
/// the size, relative pitch and radius errors. Unused fields are 0, and so are those the truth
/// does not know (NaN in it). The one comparison with ground truth: tests, the evaluation and
/// `batch --labels` all use it.
struct Errors {
  bool class_ok = false;
  double axis_deg = 0, offset = 0, pitch = 0, radius = 0;
};
Errors compare(const Truth& truth, const Symmetry& found);

/// One analytic piece of a composite part.
struct PatchTruth {
  std::string name;  ///< e.g. "shank", "upper flank"
  SurfaceType surface = SurfaceType::free;
  Truth truth;                              ///< its own lower pair and parameters; size = the part's diagonal
  double half_angle = 0, minor_radius = 0;  ///< cone, torus
};

/// A part made of analytic pieces with the truth of each: the ground truth of the segmentation.
/// Pieces that meet along a ring share its vertices (the mesh welds into one surface there); the
/// mesh has the exact normal of its piece at every corner.
struct Composite {
  std::string name;
  TriangleMesh mesh;
  std::vector<int> face_piece;  ///< index into `pieces` of every face
  std::vector<PatchTruth> pieces;
  double size = 0;  ///< bounding-box diagonal
};

/// stepped_shaft (with a chamfer), hex_bolt (a V-thread of pitch 0.2 below a hex head), nut (an
/// internal thread in a hex prism), flanged_bushing, box_with_pins (pins on two faces), pulley (a
/// torus groove), capped_extrusion, cone_on_cylinder.
const std::vector<std::string>& composite_names();
Composite make_composite(const std::string& name, const Resolution& res = {});
/// Moves a composite (mesh and every piece's truth) by g after scaling it about the origin.
Composite place(const Composite& c, const SE3<double>& g, double scale);

/// Parts that touch along mating surfaces, all in one frame, with the joint each touching pair
/// forms: the ground truth of `reuleaux joints`. Every part is a closed mesh except the threads.
struct JointTruth {
  int parent = 0, child = 0;
  Truth truth;  ///< pair none: rigid
};
struct Assembly {
  std::string name;
  std::vector<TriangleMesh> parts;
  std::vector<JointTruth> joints;  ///< every touching pair, parent < child
};

/// hinge (a pin with a head in a bushing: revolute), sleeve (a plain shaft: cylindrical),
/// ball_in_cup (spherical), screw_and_nut and left_screw_and_nut (helical, pitch ±0.2),
/// block_on_plate (planar), peg_in_hole (a square peg: prismatic), cone_in_seat (revolute),
/// cube_in_pocket (rigid), base_pin_arm (a pin sliding and turning in a base, an arm turning on
/// the pin: two joints), key_in_keyway and dovetail (slides: prismatic), box_in_corner (a cube
/// against a floor and two walls: rigid), two_pins (a base with two headed pins: a tree of two
/// revolute joints), four_bar (a parallelogram linkage: four revolute joints in a loop), apart
/// (two spheres that do not touch: no joint). `clearance` opens the mating surfaces by that much
/// (radially, along the axis for threads, cones and blocks, along each flank's normal for slides).
const std::vector<std::string>& assembly_names();
Assembly make_assembly(const std::string& name, double clearance = 0, const Resolution& res = {});

}  // namespace reuleaux::shapes
