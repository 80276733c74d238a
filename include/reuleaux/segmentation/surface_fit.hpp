// A patch's surface beyond its lower pair: the profile of a surface of revolution (cone, torus),
// a vast sphere taken as a plane, and a helix found from positions (faceted threads).
#pragma once

#include <reuleaux/segmentation/patch.hpp>
#include <reuleaux/segmentation/segment.hpp>

#include <optional>
#include <vector>

namespace reuleaux {

/// The surface type of a lower pair alone (planar: plane, revolute: revolution, …).
SurfaceType surface_of(LowerPair pair);

/// Sets p.surface and refines p.symmetry from the patch's `samples` (indices into `s`): a plane's
/// normal points the way its samples' normals do (outward on a mesh wound outward), a sphere
/// of radius over ten times `patch_radius` (the patch's RMS radius) becomes a plane; a surface
/// of revolution whose positions advance along the axis as they turn becomes helical; a
/// remaining one is a cone when its distance from the axis is affine in the height, a torus when
/// (height, distance) lie on a circle, within 1 % of the patch's size or `allowance` (length
/// units, the tessellation error), whichever is larger. With `mesh_samples` (a mesh's samples:
/// points on its facets, normals interpolated across them) a cylinder's axis and radius are
/// refitted to the positions.
void fit_surface(Patch& p, const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, double patch_radius, double allowance,
                 bool mesh_samples = false);

/// The RMS distance (length units) of `samples` from the surface of `sym`, a plane, sphere or
/// cylinder, the cylinder refitted to the positions first as fit_surface does for a mesh; NaN for
/// any other pair.
double position_misfit(const Symmetry& sym, const SurfaceSamples& s, const std::vector<Eigen::Index>& samples);

/// The least-squares plane of the samples summed in `sums`: their centroid, the least eigenvector of their
/// positions' second moment about the centroid, and the RMS distance (length units) from it (the
/// root of that eigenvalue, scaled back).
struct SumsPlane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
  double rms = 0;
};
SumsPlane plane_of(const MomentSums& sums);

/// A patch of fewer motions than a plane's (none included) whose fitted surface (p.sums: the elements its fit
/// kept) lies within `within` (RMS, length units) of its plane becomes that plane, its normal the
/// way its `samples`' normals point; returns whether it did. For depth cameras, whose low-frequency distortion bends a flat face by
/// millimetres over its width: the normals then tilt beyond the angular tolerance, and the face
/// passes as a cylinder of a metre's radius (mOSD's boxes), while a can's side stands off its
/// chord plane by far more than the noise. (Judged region by region while growing, the same test
/// cuts a can into flat strips: it is for whole patches.)
bool flatten_if_flat(Patch& p, const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, double within);

/// A piece of surface as 2 to `max_planes` planes, the fewest that fit: for each of `samples`
/// (indices into `s`) its plane, 0 … k − 1, when the samples of every plane lie within `within`
/// (RMS, length units) of it and every two planes are at least `min_angle` (rad) apart (a crease,
/// not one plane's low-frequency warp) or parallel and each off the other by over 10 × `within`;
/// empty when no k does. A plane may be small: which planes
/// are large enough to keep is the caller's to judge. The
/// planes start from k-means of the normals (seeded farthest apart) and are then fitted by
/// positions (k-planes: each sample to the nearest plane of those within 45° of its normal), so
/// the normals only say which face a sample may be on, the positions which it is. For depth
/// cameras, whose normals are fitted over neighbourhoods centimetres wide and turn smoothly round
/// a box's edge: the two faces then grow as one extrusion or surface of revolution, while their
/// points lie on two planes within the noise. A curved surface cut into planes leaves each its
/// sagitta: an arc of half-angle α and radius r stands about 0.15 α² r (RMS) off its chord.
std::vector<int> planes_within(const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, int max_planes, double within, double min_angle);

/// A piece of surface as a cylinder and a plane across its axis (a can's side and its lid).
struct CapAndSide {
  std::vector<int> part;  ///< for each sample: 0 on the cap, 1 on the side; empty when they do not fit
  Symmetry side;          ///< the side's cylinder (axis, radius, motions)
  Eigen::Vector3d cap_normal = Eigen::Vector3d::Zero(), cap_point = Eigen::Vector3d::Zero();
};

/// `samples` (at least 60, indices into `s`) as a cap and a side: the cap's plane by least
/// squares, the side's cylinder by a circle across the axis (Kåsa) refitted to the positions, the
/// samples split first by their normals (within 45° of `axis`: the cap), then by which surface
/// they lie nearer (the cap only within its rim), until none moves. Found when both hold 30
/// samples, both fit within `within` (RMS, length units) and the cap is across the axis within 5°.
/// For depth cameras: a can's blurred rim lets its lid and side grow as one surface of revolution,
/// or its narrow side fold into its lid's plane, while their points lie on the two surfaces within
/// the noise.
CapAndSide cap_and_side(const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, const Eigen::Vector3d& axis, double within);

/// The cylinder about an axis along `axis` (a region's slide or spin) that `samples` (at least 60)
/// lie on within `within` (RMS, length units): Kåsa's circle across the axis, refitted to the
/// positions; nullopt when they do not. For depth cameras, whose normals scatter by 0.05 rad: a
/// can 8 cm across grows as an extrusion that never settles over its few refits, while its points
/// lie on its cylinder within the noise.
std::optional<Symmetry> cylinder_within(const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, const Eigen::Vector3d& axis,
                                        double within);

/// A cloud's samples with the normals of the surfaces its patches fit: on a plane patch the plane's
/// normal, on a cylinder's the radial direction from its axis, on a sphere's from its centre (each
/// the way the sample's own normal points), their normal variance 0; other samples as they were.
/// `share` is the area of the samples so replaced over the whole. For depth cameras, whose normals
/// scatter by 0.05 rad even from fits centimetres wide: the whole part's moment matrix from its
/// patches' surfaces, which its points lie on within the noise, sees the symmetry those surfaces
/// have over their visible extent (a can's side and lid: the spin about its axis). `segmentation`
/// must be of these samples (one label per sample).
struct FittedNormals {
  SurfaceSamples samples;
  double share = 0;
};
FittedNormals fitted_normals(const SurfaceSamples& s, const Segmentation& segmentation);

}  // namespace reuleaux
