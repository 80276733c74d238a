#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/spatial/mesh_distance.hpp>
#include <reuleaux/spatial/sample_distance.hpp>

#include <chrono>

namespace reuleaux::pipeline {

SymmetryGroup symmetry_group(const Part& part, const Analysis& analysis, const GroupOptions& options, const Segmentation* segmentation,
                             double* group_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  GroupHints hints;
  std::vector<Eigen::Index> face_of_sample;
  // A mesh's faces sampled densely (at least 60 000 points, 2 per face; no noise: the measure is of
  // the mesh itself, facets included); a cloud's own samples with their estimated noise.
  const SurfaceSamples samples =
      part.kind == PartKind::mesh ? spread_samples(part.mesh, std::max<std::size_t>(60000, 2 * std::size_t(part.mesh.faces.cols())), &face_of_sample)
                                  : part.samples;
  if (segmentation) {
    for (const Patch& p : segmentation->patches) {
      const LowerPair pair = p.symmetry.pair;
      if (p.area_fraction < 0.02 || hints.axes.size() >= 6) continue;
      if (pair == LowerPair::revolute || pair == LowerPair::cylindrical || pair == LowerPair::helical)
        hints.axes.emplace_back(p.symmetry.axis_point, p.symmetry.axis_direction);
    }
    const std::vector<int>& labels = segmentation->labels;
    hints.sample_patch.resize(samples.size(), -1);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const std::size_t element = part.kind == PartKind::mesh ? std::size_t(face_of_sample[i]) : i;
      if (element < labels.size()) hints.sample_patch[i] = labels[element];
    }
  }
  // Screening and refinement query the k-d tree of (at most 10⁵) samples: fast also for points a
  // wrong candidate throws far off the surface, where the AABB tree's exact distance is slow.
  const SurfaceNearest nearest = spatial::sample_nearest(samples.thinned(100000));
  const SurfaceDistance distance = part.kind == PartKind::mesh ? spatial::mesh_distance(part.mesh) : spatial::sample_distance(samples);
  const Eigen::Matrix3Xd no_vertices;
  SymmetryGroup group =
      find_symmetry_group(samples, part.kind == PartKind::mesh ? part.mesh.vertices : no_vertices, analysis, distance, nearest, options, hints);
  if (group_ms) *group_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return group;
}

}  // namespace reuleaux::pipeline
