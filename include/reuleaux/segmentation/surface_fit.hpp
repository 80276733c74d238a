// A patch's surface beyond its lower pair: the profile of a surface of revolution (cone, torus),
// a vast sphere taken as a plane, and a helix found from positions (faceted threads).
#pragma once

#include <reuleaux/segmentation/patch.hpp>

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

/// A patch of fewer motions than a plane's whose fitted surface (p.sums: the elements its fit
/// kept) lies within `within` (RMS, length units) of its plane becomes that plane, its normal the
/// way its `samples`' normals point; returns whether it did. For depth cameras, whose low-frequency distortion bends a flat face by
/// millimetres over its width: the normals then tilt beyond the angular tolerance, and the face
/// passes as a cylinder of a metre's radius (mOSD's boxes), while a can's side stands off its
/// chord plane by far more than the noise. (Judged region by region while growing, the same test
/// cuts a can into flat strips: it is for whole patches.)
bool flatten_if_flat(Patch& p, const SurfaceSamples& s, const std::vector<Eigen::Index>& samples, double within);

}  // namespace reuleaux
