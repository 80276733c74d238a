// Segmentation by local slippage: a composite part split into patches, each a connected region with
// one continuous symmetry (a lower pair of its own), and the patches grouped into features that
// share a symmetry (coaxial cylinders and cones, coplanar planes, the flanks of one thread, a
// circular pattern of congruent faces). The same engine as the whole part, applied to regions:
// their moment sums add, so growing and merging never revisits a sample (Gelfand & Guibas 2004,
// "Shape segmentation using local slippage analysis"; docs/maths.md §6).
#pragma once

#include <reuleaux/segmentation/patch.hpp>

namespace reuleaux {

/// Segments the surface (precondition: a consistent graph: symmetric adjacency, sample ranges in
/// order). Patches grow from the smoothest unclaimed elements, planes, spheres and cylinders
/// first: an element joins when its normal lines slip along the region's motions; the region is
/// rechecked each time it grows by 30 % (its class may change as it sees more of its surface)
/// and goes back to its last checkpoint when nothing passes any more. Adjacent patches whose union
/// keeps their class are merged, small ones folded, stray elements labelled by their neighbours.
/// docs/maths.md §6.
Segmentation segment(const SurfaceGraph& graph, const PatchOptions& options = {});

/// Segments a surface whose elements come in given regions (`region[e]`, −1 for none): a B-rep's
/// faces, whose boundaries are the model's own. Each region is classified whole; adjacent regions
/// whose union keeps their class and motions merge (a plane cut by a slot, a cylinder split at its
/// seam, a B-spline face on the cylinder beside it); nothing is split or folded, so every patch is a
/// union of regions. Patches and features otherwise as segment(). Throws std::invalid_argument
/// when `region` is not one per element.
Segmentation segment_regions(const SurfaceGraph& graph, const std::vector<int>& region, const PatchOptions& options = {});

}  // namespace reuleaux
