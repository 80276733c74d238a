// What a camera or scanner at a given pose cannot see move (docs/maths.md §8).
//
// A camera watching optical flow sees a motion only through the normal component of the
// velocity of the surface it sees; ICP point-to-plane registration is constrained by exactly the
// same normal lines (Gelfand et al. 2003). So a view's invisible motions are the null space of the
// moment matrix of its visible normal lines, and its weakly observable ones are the small
// eigenvalues. This module finds the visible surface of a mesh by ray casting (CGAL's AABB tree,
// only in src/visibility/visibility_cgal.cpp), runs the engine on it, combines views, and plans where to
// put cameras so that as little as possible stays invisible.
#pragma once

#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/util/progress.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace reuleaux::visibility {

/// A perspective camera, or a scanner's origin. Either it looks at `target` (look-at form; without
/// one, at the part's area-weighted centroid), or `orientation` (camera to world) gives its pose and
/// its optical axis is the camera's +z (the optical-frame convention of OpenCV and ROS).
struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> target;
  std::optional<Eigen::Quaterniond> orientation;
  /// Full apex angle of the circular cone of view about the optical axis, degrees. 0 (the default):
  /// 180, a camera sees what is in front of it, the half-space its optical axis points into, and
  /// nothing behind it; ≥ 360: every direction (an omnidirectional scanner).
  double fov_deg = 0;

  /// Unit; a look-at camera without a target looks at `default_target`; +z when it is at the eye.
  Eigen::Vector3d optical_axis(const Eigen::Vector3d& default_target) const {
    if (orientation) return (orientation->normalized() * Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d d = target.value_or(default_target) - eye;
    return d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
  }
};

/// Fine samples of a mesh's surface, with which cameras see them. Each face is cut into k² equal
/// sub-triangles (k from the face's share of `target_samples`, and at least its longest edge over
/// twice the target's spacing sqrt(A / target), at most 64), and
/// each sub-triangle is one sample at its centroid with the mesh's normal there (Phong on smooth
/// meshes) and its area: the visible region is resolved to a sub-triangle, however large the faces.
class ViewSampler {
 public:
  /// `closed`: the mesh bounds a solid and its winding faces outward, so only the outer side of a
  /// face can be seen; otherwise (a sheet, an open scan) either side can.
  ViewSampler(const TriangleMesh& mesh, bool closed, std::size_t target_samples = 60000);

  const SurfaceSamples& samples() const;  ///< all of them, input coordinates
  double area() const;                    ///< of the whole surface
  Eigen::Vector3d centroid() const;       ///< area-weighted: where a look-at camera without a target looks
  /// One flag per sample: the sample faces the eye, lies in the cone of view, and the segment from it
  /// to the eye meets no other part of the surface. Rays are cast in parallel (OpenMP).
  std::vector<char> visible(const Camera& camera) const;
  /// Whether p lies inside the solid (closed meshes only; false for an open one): an odd number of
  /// crossings of the surface along each of three rays in general directions, by majority.
  bool inside(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// What views add to the analysis options (which the functions take apart, from their one owner,
/// the pipeline's options).
struct VisibilityOptions {
  /// Registration is called degenerate along every motion whose noise-corrected sqrt(λ) is below
  /// this (radians, the units of --tolerance): point-to-plane ICP constrains such a motion at less than
  /// this fraction of the surface's speed, the eigenvalue test of Zhang, Kaess & Singh (2016).
  double registration_threshold = 0.1;
  std::size_t samples = 60000;  ///< ViewSampler's target
};

/// What one view (or several together) shows.
struct ViewAnalysis {
  std::vector<Camera> cameras;  ///< the views combined here (one for a single view; none for a scan)
  double visible_area = 0;      ///< input units²
  double visible_area_fraction = 0;
  std::size_t visible_samples = 0;
  Analysis analysis;  ///< of the visible surface: its symmetry is the view's invisible motions
  /// The eigen-motions that registration cannot fix, weakest first: the invisible ones (as many as the
  /// symmetry's degrees of freedom) and every other whose corrected sqrt(λ) is below the threshold.
  std::vector<WeakMotion> degenerate;
  bool degenerate_registration() const { return !degenerate.empty(); }
};

/// The engine on the samples flagged visible. The finite-motion check measures how far moved samples land
/// from the visible samples only, and ignores those that leave the seen region (sample_distance), so that a
/// partial view keeps the symmetries its visible surface has. `total_area` gives the visible fraction;
/// `position_noise` (input units) is what the samples stray from the true surface (a tessellation's sagitta).
ViewAnalysis analyze_visible(const SurfaceSamples& all, const std::vector<char>& visible, double total_area, const AnalysisOptions& analysis,
                             const VisibilityOptions& options, double position_noise = 0);

/// `count` eyes spread evenly over the sphere of radius `distance` about `center` (a Fibonacci lattice),
/// each looking at the centre.
std::vector<Camera> sphere_of_eyes(const Eigen::Vector3d& center, double distance, int count);

/// Views chosen from candidates to reveal every motion they can.
struct ViewPlan {
  std::vector<Camera> cameras;
  /// The objective, sqrt(λ) of the weakest motion other than the unrevealable ones, with λ measured
  /// against the whole surface, λ(s) = ∫_seen (n·v)² / ∫_whole |v|² (a view's own spectrum divides by
  /// its own area instead, and is not monotone in what is seen): for the chosen views, for all
  /// candidates together (the most any choice can reach), and for the whole surface.
  double smallest = 0, all_candidates = 0, whole_surface = 0;
  /// The motions no set of these views reveals: the symmetry of what all candidates together see.
  Symmetry unrevealable;
};

/// Chooses `n` of `candidates` greedily (each pick maximises the objective of the union of the visible
/// samples), then swaps any chosen view for any other candidate while that improves it.
/// `progress` is told the plan's stages (ray casting the candidates, each pick).
ViewPlan plan_views(const ViewSampler& sampler, const std::vector<Camera>& candidates, int n, const AnalysisOptions& analysis,
                    const VisibilityOptions& options, const util::Progress& progress = {});

/// What `reuleaux visibility` asks for one part.
struct VisibilityRequest {
  std::vector<Camera> views;
  int plan = 0;          ///< views to choose (0: none)
  int candidates = 100;  ///< eyes on the sphere the plan chooses from
  double distance = 0;   ///< of the candidate eyes from the centroid, input units; 0: 3 × the bounding radius
  VisibilityOptions options;
};

/// Every view, all views together, and the plan when asked.
struct VisibilityReport {
  std::vector<ViewAnalysis> views;
  ViewAnalysis combined;
  std::optional<ViewPlan> plan;
  std::optional<ViewAnalysis> planned;  ///< the plan's views together
  AnalysisOptions analysis;             ///< what it ran with
  double total_area = 0;
  double ms = 0;
};

/// The views of a loaded part. A mesh is ray cast from each view, once. A point cloud is already one
/// view (a scan): its points are what was seen, so it is analysed as it is, once, under the first
/// view's camera if one is given; a plan needs a mesh (throws std::invalid_argument for a cloud), and
/// so does an eye inside a closed part (it sees nothing of its surface: std::invalid_argument naming
/// the eye). The reported cameras have their targets filled in (the centroid where none was given).
VisibilityReport analyze_views(const pipeline::Part& part, const VisibilityRequest& request, const AnalysisOptions& analysis = {},
                               const util::Progress& progress = {});

}  // namespace reuleaux::visibility
