// Joints from mating surfaces: which lower pair two touching parts form (the symmetry shared by
// their contact surfaces, the lecture's §4), its range of motion, and the chain it makes.
#pragma once

#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/kinematics/chain.hpp>

#include <optional>
#include <string>
#include <vector>

namespace reuleaux::assembly {

struct JointOptions {
  /// Samples of one part within this distance of the other, facing it, are in contact. 0: found
  /// from the data: the gaps of the facing surfaces within 5 % of the smaller part's RMS radius (a
  /// loose running fit's 2 % of a feature's diameter, with room) are grouped into levels [g, 1.25 g + 0.5 %
  /// of that radius]; every level holding 1 % of the smaller part's area is a fit, and the
  /// distance reaches the highest. Parts with no such level are apart. Input units.
  double contact_distance = 0;
  /// Range of motion of each factor of a joint (joint_factors): the moving part may not sink
  /// deeper than this into the other (0: twice the contact distance); rotations are followed
  /// around the whole turn, translations to the larger part's diagonal, screws to ±4 turns.
  double penetration = 0;
  /// Steps over each direction's reach before bisecting the first collision (an obstacle
  /// narrower than one step, 7.5° of a turn, can be stepped over).
  int range_steps = 24;
};

/// A closed interval of the joint variable (rad, or input units for translations); an open end is
/// ±infinity.
struct Range {
  double min = 0, max = 0;
};

/// The gap between the contact surfaces (input units), over the contact samples by area.
struct Clearance {
  double mean = 0, min = 0, max = 0;
};

/// Two closed parts whose solids overlap: not a joint.
struct Interference {
  double depth = 0;   ///< deepest point of either part inside the other, input units
  double volume = 0;  ///< of the overlap, estimated by points spread over the two boxes' intersection, input units³
  /// The overlap is a thin shell over a cylindrical or revolute contact (depth under 5 % of the
  /// smaller part's RMS radius): a press fit, a rigid connection.
  bool press_fit = false;
};

struct JointFound {
  int parent = 0, child = 0;    ///< part indices; the child moves relative to the parent
  Symmetry symmetry;            ///< of the contact surfaces; LowerPair::none means rigid
  double contact_area = 0;      ///< the smaller of the two sides' contact areas (the one side's, when the other's samples miss it)
  double contact_distance = 0;  ///< the one used (given, or found from the gaps)
  Clearance clearance;
  /// Per factor of the joint (joint_factors' order), when the parts are closed: each factor
  /// followed alone from the assembled pose, the others held at 0. Empty for rigid joints and
  /// interference. A revolute factor free over the whole turn is unbounded both ways.
  std::vector<Range> ranges;
  std::optional<Interference> interference;  ///< the parts overlap: symmetry none, no range
  const char* joint_class() const {
    return interference                       ? (interference->press_fit ? "press fit" : "interference")
           : symmetry.pair == LowerPair::none ? "rigid"
                                              : to_string(symmetry.pair);
  }
};

/// Joints between every pair of parts that touch (all in one frame).
/// `classify` decides the pair of each contact as analyze decides a part's (the tolerance of the
/// pipeline's options: one owner for both).
std::vector<JointFound> find_joints(const std::vector<pipeline::Part>& parts, const ClassifyOptions& classify = {}, const JointOptions& options = {});

/// Parts already loaded as an assembly: each must be a mesh (LoadError naming it otherwise), each
/// split into its bodies when `split_bodies`; std::invalid_argument for fewer than two.
std::vector<pipeline::Part> assembly_of(std::vector<pipeline::Part> parts, const pipeline::PartOptions& options = {}, bool split_bodies = false);

/// The parts of an assembly for find_joints: every scene node of every file (load_parts), meshes
/// only, two or more in all. Throws LoadError (a file that cannot be read, or is a point cloud)
/// or std::invalid_argument (fewer than two parts), each one line for the user.
/// With `split_bodies`, each mesh's connected components are parts of their own (an assembly
/// exported as one STL or PLY).
std::vector<pipeline::Part> load_assembly(const std::vector<std::string>& files, const pipeline::PartOptions& options = {},
                                          bool split_bodies = false);

/// The 1-dof joints a lower pair is the product of, in the chain's convention
/// (kinematics/chain.hpp): revolute, prismatic and helical pairs are themselves; cylindrical a
/// rotation then a slide along the axis; spherical rotations about z, y, x through the centre;
/// planar two slides in the plane then the rotation about its normal. Rigid: none.
std::vector<Joint> joint_factors(const Symmetry& pair, const std::string& name);

/// A joint that closes a loop of the joint graph, and the loop: its parts from the closing
/// joint's parent through the tree to its child.
struct JointLoop {
  std::size_t closing = 0;  ///< index into the joints
  std::vector<int> parts;
};

/// How the joints connect the parts, from a base part: the spanning tree a depth-first walk finds
/// (the order chain_from_joints and joints_urdf use; at each part its joints in their order),
/// every joint outside it as the loop it closes, and the parts no joint reaches. Interference is
/// never an edge; rigid joints are (fixed).
/// A joint of the spanning tree as the walk from the base meets it: from the part already reached
/// to the part it reaches.
struct TreeJoint {
  std::size_t joint = 0;  ///< index into the joints
  int from = 0, to = 0;
};
struct JointGraph {
  int base = 0;
  std::vector<TreeJoint> tree;  ///< in the walk's order (depth first: each part's first child right after it)
  std::vector<int> reached_by;  ///< per part, the tree joint that reaches it; −1 for the base and the unreached
  std::vector<JointLoop> loops;
  std::vector<int> unreached;
};
JointGraph joint_graph(std::size_t parts, const std::vector<JointFound>& joints, int base = 0);

/// Where a serial chain of the joints goes: from `base` to `tip` along the joint graph's tree;
/// `tip` −1 follows each part's first joint to a new part (a serial assembly's whole chain).
/// Throws std::invalid_argument naming a part out of range or not reached from the base.
struct ChainPath {
  int base = 0, tip = -1;
};

/// A serial chain from the joints along `path` (all in the base's frame at the assembled pose).
/// Multi-dof joints become their factors (joint_factors), each with its range; a joint walked from
/// its child to its parent has its ranges reversed; rigid joints add nothing. The tool is the tip
/// part's centroid. `left_out`, when given, receives the joints the chain does not hold (the
/// other branches of a tree, the joints that close a loop; interference is never a joint).
Chain chain_from_joints(const std::vector<pipeline::Part>& parts, const std::vector<JointFound>& joints, std::vector<std::size_t>* left_out = nullptr,
                        const ChainPath& path = {});

/// chain_from_joints in the JSON chain format that `reuleaux fk` and `ik` read
/// (kinematics/parsers/chain_json.hpp).
std::string joints_chain_json(const std::vector<pipeline::Part>& parts, const std::vector<JointFound>& joints,
                              std::vector<std::size_t>* left_out = nullptr, const ChainPath& path = {});

/// A URDF of the parts as links and the joints of the joint graph's tree between them (from part
/// 0): revolute (continuous when unbounded), prismatic with limits from the range, fixed for
/// rigid; multi-dof joints as chains of massless links; helical as revolute with a comment giving
/// the pitch. URDF holds trees only: each joint that closes a loop is named in the file's comment.
/// `meshes`: each part's mesh file (urdf_meshes), the part's own file when not given.
std::string joints_urdf(const std::vector<pipeline::Part>& parts, const std::vector<JointFound>& joints, const std::vector<std::string>& meshes = {});

/// The mesh file of each part for a URDF written at `urdf_path`: the part's own file when it is an
/// STL or COLLADA file holding that part alone, otherwise the part's mesh (in the common frame,
/// input units, as the joints) written as a binary STL beside the URDF, named after it and the
/// link (a STEP instance, an OBJ group, a split body, any other format). Throws io::LoadError when
/// one cannot be written.
std::vector<std::string> urdf_meshes(const std::vector<pipeline::Part>& parts, const std::string& urdf_path);

}  // namespace reuleaux::assembly
