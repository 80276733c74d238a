// The vocabulary of segmentation: the surface as a graph of elements, patches (connected regions
// with one continuous symmetry each) and features (patches that share a symmetry).
#pragma once

#include <reuleaux/symmetry/classify.hpp>

#include <string>
#include <vector>

namespace reuleaux {

/// The surface as a graph of elements (mesh faces or cloud points). Element e owns the samples
/// [first_sample[e], first_sample[e + 1]) and its neighbours are
/// adjacency[adjacency_offsets[e] … adjacency_offsets[e + 1]); edges across which the normal turns
/// by more than the crease angle are already left out (they bound patches).
struct SurfaceGraph {
  SurfaceSamples samples;
  std::vector<Eigen::Index> first_sample;       ///< size elements + 1
  std::vector<Eigen::Index> adjacency_offsets;  ///< size elements + 1
  std::vector<Eigen::Index> adjacency;          ///< symmetric: e ∈ N(f) ⇔ f ∈ N(e)
  /// Elements that touch, creases included (optional, the same layout; empty: `adjacency`):
  /// which patches are neighbours, and where stray elements go.
  std::vector<Eigen::Index> touching_offsets, touching;
  /// Meshes (optional): each element's flat when that flat is a face of its own (own_flats in
  /// geometry/mesh.hpp), else −1. A seed region does not reach across such a flat's edge.
  std::vector<int> own_flat;
  std::size_t size() const { return first_sample.empty() ? 0 : first_sample.size() - 1; }
};

/// What a patch's surface is, from its pair and, for surfaces of revolution, its profile.
enum class SurfaceType { plane, sphere, cylinder, cone, torus, revolution, extrusion, helical, free };
/// "plane", "sphere", …, as in the JSON schema.
const char* to_string(SurfaceType s);

struct PatchOptions {
  /// The decision for each region (ClassifyOptions::cylinder_over_narrow_sphere is turned on by
  /// segment()).
  ClassifyOptions classify;
  /// An element joins a growing region when no sample's normal line deviates from the region's
  /// motions by more than this many times the classification tolerance (plus twice the sample's
  /// own normal noise): wide enough that a region can outgrow a locally planar start and see its
  /// curvature, narrow enough to stop at any real crease.
  double growth = 3;
  /// Samples in a seed region before its first classification (at least 8 elements): enough that
  /// a noisy cloud's seed is not a coin toss between plane, sphere and cylinder.
  int seed_samples = 128;
  /// Patches smaller than this fraction of the area are folded into the neighbour they fit best.
  /// A depth camera's patch whose points lie on its plane (or the surface its positions were split
  /// into) within 1.5 × the measured position noise keeps down to half of it: the camera's normals
  /// straddle a narrow face's edges and their weights, the area counted, drop to nothing there.
  double min_area_fraction = 0.005;
  /// Clouds: neighbouring points whose normals differ by more than this (deg) are not joined.
  double cloud_neighbour_angle_deg = 12;
  /// Features: axes or normals within this angle (deg), offsets within this fraction of the size.
  double feature_angle_deg = 1.5;
  double feature_offset = 0.01;
};

struct Patch {
  int id = 0;
  Symmetry symmetry;  ///< the patch's own lower pair and parameters, input coordinates
  SurfaceType surface = SurfaceType::free;
  double half_angle = 0;    ///< cone: angle between the surface and the axis, rad
  double minor_radius = 0;  ///< torus: radius of the profile circle
  double major_radius = 0;  ///< torus: distance of the profile circle's centre from the axis
  double area = 0;          ///< of the elements labelled with this patch
  double area_fraction = 0;
  std::size_t count = 0;  ///< elements (faces or points) labelled with this patch
  double rms_angle = 0;   ///< corrected sqrt(λ) of the pair's worst motion (of the weakest motion for `none`)
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<int> neighbors;  ///< patch ids sharing an edge or a neighbourhood
  MomentSums sums;             ///< of the samples the patch was fitted to
  /// STEP and IGES: the B-rep faces the patch is the union of (indices into the part's faces), and
  /// their CAD surface types, "+"-joined when several ("plane", "bspline+cylinder"); else empty.
  std::vector<int> cad_faces;
  std::string cad_type;
};

/// Patches that share a symmetry.
struct Feature {
  /// "coaxial" (cylinders, cones, tori, flanks… on one axis), "thread" (the helical flanks of one
  /// pitch with the crest and root cylinders they touch),
  /// "coplanar", "cospherical", "prism" (planes and extrusions along one direction) or
  /// "pattern" (congruent patches repeating about an axis).
  std::string relation;
  Symmetry symmetry;  ///< of the union of the members: the intersection of their algebras
  std::vector<int> patches;
  /// The order N of the discrete rotation about `order_axis_*` that maps the members onto each
  /// other (a hex head's faces: 6); 1 when none was found.
  int rotational_order = 1;
  Eigen::Vector3d order_axis_point = Eigen::Vector3d::Zero(), order_axis_direction = Eigen::Vector3d::Zero();
};

struct Segmentation {
  std::vector<Patch> patches;  ///< largest first; ids are indices
  std::vector<int> labels;     ///< patch id of every element (−1: none, e.g. a stray point)
  std::vector<Feature> features;
};

}  // namespace reuleaux
