// Frictionless grasps (docs/maths.md §4). A point contact pushes along the inward surface normal, so it
// exerts the wrench of that normal line, w = (p × n / L, n): torques are taken about a stated
// origin and divided by a stated length L, which makes ε dimensionless. First-order form closure:
// the contact wrenches positively span R⁶ (at least 7 contacts); equivalently, rank 6 and the
// origin strictly inside their convex hull. The Ferrari–Canny quality ε is the radius of the
// largest origin-centred ball in that hull: the least signed distance from the origin to a facet.
//
// With exactly 7 contacts in general position the hull is a 6-simplex and one 7×7 solve gives
// everything: [W; 1ᵀ] λ = [x; 1] yields the barycentric coordinates λ(x); closure ⇔ λ(0) > 0, and
// ε = min_j λ_j(0) / |∇λ_j|. With more contacts the facets are enumerated (wrench_hull_facets).
// The exact LP certificate with multipliers k ≥ 1 is in grasp_certificate.hpp (CGAL), the
// continuous refinement in grasp_refine.hpp (Ipopt).
#pragma once

#include <reuleaux/symmetry/decision.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/symmetry/moment_matrix.hpp>
#include <reuleaux/geometry/surface.hpp>

#include <array>
#include <string>
#include <vector>

namespace reuleaux {

struct Contact {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  ///< unit, pointing into the part (the direction the finger pushes)
  int face = -1;           ///< mesh face, when known
};

using WrenchMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Columns (( p − origin) × n / L, n), one per contact.
WrenchMatrix contact_wrenches(const std::vector<Contact>& contacts, double torque_scale, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// A twist found against the scaled wrenches (it pairs with them by the dot product) as a unit
/// twist in input coordinates: ω = ω̃ / L, and ṽ is the velocity of the point at `origin`, so
/// v = ṽ − ω × origin.
Twist<double> unscaled_twist(const Vector6<double>& scaled, double torque_scale, const Eigen::Vector3d& origin);

/// Numerical rank of W (rank-revealing QR, pivots above 1e-9 of the largest).
int wrench_rank(const WrenchMatrix& W);

/// A unit twist orthogonal to every column of W, in input coordinates: a motion every contact
/// allows both ways. Meaningful when wrench_rank(W) < 6 (else it is the least constrained one).
Twist<double> null_twist(const WrenchMatrix& W, double torque_scale, const Eigen::Vector3d& origin);

/// The hyperplane u·x = h, |u| = 1, through the six rows of A (points of R⁶). Usually it misses
/// the origin and A y = 1 gives it as u = y/|y|, h = 1/|y|; when A is near singular (a plane
/// through the origin, or six affinely dependent points) the kernel of [A  −1] decides. False when
/// the six are affinely dependent (numerically) and span no hyperplane.
bool hyperplane_through(const Eigen::Matrix<double, 6, 6>& A, Vector6<double>& u, double& h);

/// A facet of the convex hull of the columns of W: the hyperplane through six of them.
struct WrenchFacet {
  std::array<int, 6> vertices{};  ///< the columns spanning it
  Vector6<double> normal;         ///< unit and outward: every column w has normal · w ≤ offset
  double offset = 0;              ///< signed distance from the origin; > 0 when the origin is inside
};

/// Every facet of conv(W), by testing all C(k, 6) six-subsets (exact up to rounding, and cheap for
/// the few contacts of a hand: 924 subsets for 12). Precondition: W has full affine rank (else the
/// hull has no facets in R⁶ and the result may be empty); at most `max_fingers` columns.
std::vector<WrenchFacet> wrench_hull_facets(const WrenchMatrix& W);

/// The facet's offset recomputed from W and its gradient with respect to its six wrenches:
/// column s of `gradient` is ∂offset/∂w_{vertices[s]}. With A the matrix of the six wrenches as rows
/// and A y = 1, the offset is ±1/|y| and ∂(1/|y|)/∂w_s = (yᵀA⁻¹e_s) y / |y|³ (implicit
/// differentiation of A y = 1). Precondition: the facet does not pass through the origin.
double facet_offset(const WrenchMatrix& W, const WrenchFacet& facet, Eigen::Matrix<double, 6, 6>* gradient = nullptr);

/// Most fingers supported (facet enumeration is C(k, 6)).
constexpr int max_fingers = 12;

struct GraspQuality {
  bool form_closure = false;
  int rank = 0;                 ///< of the 6 × k contact wrench matrix
  double epsilon = 0;           ///< Ferrari–Canny L1 ε (≤ 0 without closure)
  Eigen::VectorXd multipliers;  ///< 7 contacts: λ(0), Σλ = 1, Wλ = 0; strictly positive ⇔ closure
  Twist<double> escape;         ///< without closure: a twist that every contact allows (w·s ≥ 0)
};

/// Quality of 1 to `max_fingers` contacts (more throw std::invalid_argument), torques about
/// `origin` divided by `torque_scale`. Without closure, `escape` is set whenever a twist allowed
/// by every contact exists (always, for fewer than 7).
GraspQuality grasp_quality(const std::vector<Contact>& contacts, double torque_scale, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

struct GraspOptions {
  int fingers = 7;                  ///< 7 … max_fingers
  int candidates = 2000;            ///< surface points drawn by area as contact candidates
  int random_sets = 1000;           ///< random sets tried before the local search
  int starts = 3;                   ///< the best random sets the local search starts from
  int refine_rounds = 40;           ///< local search rounds over neighbouring candidates
  double min_distance = 0;          ///< between fingers, input units
  std::vector<int> excluded_faces;  ///< faces no finger may touch (exclusion zones)
  /// No finger nearer than this (input units) to a sharp edge (faces meeting at more than
  /// `sharp_edge_deg`) or an open one: a fingertip on an edge or a corner has no normal to push along.
  double edge_clearance = 0;
  double sharp_edge_deg = 30;
  unsigned seed = 1;
};

struct Grasp {
  bool found = false;
  std::vector<Contact> contacts;
  GraspQuality quality;
  double torque_scale = 1;
  Eigen::Vector3d torque_origin = Eigen::Vector3d::Zero();  ///< the point torques are taken about
  double best_random_epsilon = 0;                           ///< the best of the random sets
  double searched_epsilon = 0;                              ///< after the discrete local search (before any refinement)
  std::string reason;                                       ///< when not found
  /// Where fingers may go: the share of the surface that is neither excluded nor within the edge
  /// clearance (estimated from the candidates drawn).
  double allowed_area_fraction = 1;
};

/// The mesh's sharp edges (faces meeting at more than `angle_deg`) and open ones, as segments.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> sharp_edges(const TriangleMesh& mesh, double angle_deg);

/// `mask[f]` true for the listed faces (indices outside the mesh are ignored).
std::vector<bool> face_mask(const TriangleMesh& mesh, const std::vector<int>& faces);

/// True when every two contacts are at least `min_distance` apart.
bool fingers_apart(const std::vector<Contact>& contacts, double min_distance);

/// Contact at a surface point, pushing along the inward normal (normal_at with the mesh's winding
/// made outward by `inward` = −1, or inward-wound meshes by +1).
Contact contact_at(const TriangleMesh& mesh, const SurfacePoint& s, double inward);

/// −1 when the mesh's winding points out (positive signed volume), +1 when it points in.
double inward_sign(const TriangleMesh& mesh);

/// Synthesises a frictionless grasp on a closed mesh: the best `starts` of `random_sets` random
/// sets of candidates, each improved by local search that moves one finger at a time to a nearby
/// candidate while ε grows; the best result wins. Torques are taken about `torques.centroid` and divided by `torques.scale` (pass the
/// part's moment-matrix frame: its area centroid and RMS radius). A part with a continuous
/// symmetry has none (its symmetry twist defeats every grasp); `symmetry` is checked first and
/// named in `reason`.
Grasp synthesise_grasp(const TriangleMesh& mesh, const Symmetry& symmetry, const Frame& torques, const GraspOptions& options = {});

}  // namespace reuleaux
