// Features: patches grouped by a symmetry they share, and the common subalgebra of symmetries.
#pragma once

#include <reuleaux/segmentation/patch.hpp>

#include <vector>

namespace reuleaux {

/// What find_features looks at: the patches (ids are indices), the graph they label, the options'
/// feature tolerances and the part's RMS radius (offsets are fractions of it).
struct FeatureContext {
  const std::vector<Patch>& patches;
  const SurfaceGraph& g;
  const PatchOptions& o;
  double size;
};

/// Coaxial patches (and threads: helical flanks with the cylinders they touch), coplanar,
/// cospherical, prisms (planes and extrusions along one direction) and patterns (congruent
/// patches repeating about an axis, with their order).
std::vector<Feature> find_features(const FeatureContext& context);

/// The common subalgebra of several symmetries (the motions every one of them allows): a basis
/// of ∩ span(twists), empty when it is {0}. Twists compare in the metric of `frame`, so that the
/// answer does not depend on the units (a rotation and a translation weigh alike at the scale L).
std::vector<Twist<double>> common_motions(const std::vector<const Symmetry*>& symmetries, const Frame& frame, double tolerance = 1e-3);

}  // namespace reuleaux
