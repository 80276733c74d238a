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
  /// Range of motion of 1-dof joints: the moving part may not sink deeper than this into the
  /// other (0: twice the contact distance); rotations are followed to ±π, translations to the
  /// larger part's diagonal, screws to ±4 turns.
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
  std::optional<Range> range;                ///< 1-dof joints whose parts are closed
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

/// The parts of an assembly for find_joints: every scene node of every file (load_parts), meshes
/// only, two or more in all. Throws LoadError (a file that cannot be read, or is a point cloud)
/// or std::invalid_argument (fewer than two parts), each one line for the user.
/// With `split_bodies`, each mesh's connected components are parts of their own (an assembly
/// exported as one STL or PLY).
std::vector<pipeline::Part> load_assembly(const std::vector<std::string>& files, const pipeline::PartOptions& options = {},
                                          bool split_bodies = false);

/// A serial chain from the joints, part 0 the base: each joint is found on the path from the base
/// through the parts (a tree is walked depth first; parts not reached are left out). Multi-dof
/// joints become their 1-dof factors about the same axis or centre (cylindrical: rotation then
/// slide; spherical: rotations about x, y, z; planar: two slides then the rotation about the
/// normal); rigid joints are skipped. The tool is the last part's centroid. `left_out`, when
/// given, receives the indices of the joints the serial chain does not hold (the other branches of
/// a tree, the joint that closes a loop; interference is never a joint).
Chain chain_from_joints(const std::vector<pipeline::Part>& parts, const std::vector<JointFound>& joints,
                        std::vector<std::size_t>* left_out = nullptr);

/// chain_from_joints in the JSON chain format that `reuleaux fk` and `ik` read
/// (kinematics/parsers/chain_json.hpp).
std::string joints_chain_json(const std::vector<pipeline::Part>& parts, const std::vector<JointFound>& joints,
                              std::vector<std::size_t>* left_out = nullptr);

/// A URDF of the parts as links (their files as meshes) and the joints between them: revolute
/// (continuous when unbounded), prismatic with limits from the range, fixed for rigid; multi-dof
/// joints as chains of massless links; helical as revolute with a comment giving the pitch.
std::string joints_urdf(const std::vector<pipeline::Part>& parts, const std::vector<JointFound>& joints);

}  // namespace reuleaux::assembly
