#include <reuleaux/pipeline/pipeline.hpp>

#include <reuleaux/segmentation/surface_fit.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>
#include <string>

namespace reuleaux::pipeline {

using io::LoadError;

namespace {

/// Runs `stages` into r, turning every failure into r.error (one line naming r.file).
template <class F>
void guarded(Result& r, F&& stages) {
  try {
    stages();
  } catch (const LoadError& e) {
    r.error = e.what();
  } catch (const std::bad_alloc&) {
    r.error = r.file + ": out of memory";  // batch workers name their --max-memory instead
  } catch (const std::exception& e) {
    r.error = r.file + ": " + e.what();
  }
}

/// Whether every patch of at least `min_area` of the part allows each motion of `sym` on its own
/// (its samples' corrected sqrt(λ) for the twist within their tolerance). The whole's sqrt(λ) is an
/// RMS over the area: on a depth camera's scene of objects on a table, whose normals are the
/// patches' surfaces', the table's plane allows a spin about any upright axis and the objects'
/// sides, a tenth of the area, refuse it by less than the tolerance over the whole; the moved
/// objects land off the sampled support, where the finite check cannot judge them.
bool every_patch_allows(const Symmetry& sym, const SurfaceSamples& samples, const Segmentation& seg, double min_area,
                        const ClassifyOptions& options) {
  if (sym.dof() == 0) return true;
  std::vector<std::vector<Eigen::Index>> members(seg.patches.size());
  for (std::size_t i = 0; i < seg.labels.size() && i < samples.size(); ++i)
    if (seg.labels[i] >= 0 && samples.usable(Eigen::Index(i))) members[std::size_t(seg.labels[i])].push_back(Eigen::Index(i));
  for (std::size_t p = 0; p < seg.patches.size(); ++p) {
    if (seg.patches[p].area_fraction < min_area || members[p].size() < 10) continue;
    const MomentMatrix m = moment_matrix(samples.select(members[p]));
    const double tolerance = effective_tolerance(m, options);
    for (const Twist<double>& t : sym.twists)
      if (twist_rms_angle(t, m, options) > tolerance) return false;
  }
  return true;
}

void analyse(Result& r, const util::Progress& progress) {
  const PipelineOptions& options = r.options;
  r.timing.load = r.part->load_ms;
  r.timing.normals = r.part->normals_ms;
  AnalysisOptions analysis = options.analysis;
  analysis.classify = for_samples(analysis.classify, r.part->samples);
  // A depth camera's cloud is segmented first: its normals scatter by 0.05 rad even from fits
  // centimetres wide, and its whole decision is made on the normals of the surfaces its patches
  // fit (fitted_normals) when those hold 80 % of its area.
  const bool depth_camera = r.part->kind == PartKind::points && r.part->samples.structured_noise > 1;
  if (options.patches || depth_camera) {
    util::report(progress, "segmenting into patches");
    PatchOptions po = options.patch;
    po.classify = analysis.classify;
    r.segmentation = segment_part(*r.part, po, options.load.crease_angle_deg, &r.timing.patches);
  }
  util::report(progress, "analysing the surface");
  if (depth_camera && r.segmentation) {
    FittedNormals fitted = fitted_normals(r.part->samples, *r.segmentation);
    if (fitted.share >= 0.8) {
      Part surfaces = *r.part;
      surfaces.samples = std::move(fitted.samples);
      AnalysisOptions on_surfaces = options.analysis;
      on_surfaces.classify = for_samples(on_surfaces.classify, surfaces.samples);
      // No noise-floor comparison, as for a depth camera's own normals (analyze_part): its error
      // is in the positions still, correlated over a few pixels.
      on_surfaces.check.floor_displacements.clear();
      on_surfaces.check.floor_turn = 0;
      // Nor the regression of the profile's offsets on the angle, which assumes independent
      // noise: a can cut out of a ray-cast scene scored 7.4 against 7 (CheckOptions::profile_coherence).
      on_surfaces.check.profile_coherence = 0;
      Analysis on_patches = analyze_part(surfaces, on_surfaces, &r.timing.analysis);
      if (every_patch_allows(on_patches.symmetry(), surfaces.samples, *r.segmentation, options.patch.min_area_fraction, on_surfaces.classify))
        r.analysis = std::move(on_patches);
    }
    if (r.analysis) {
      const double scatter = std::sqrt(std::max(0.0, moment_matrix(r.part->samples).normal_variance));  // the camera's own, RMS
      char line[200];
      std::snprintf(line, sizeof line,
                    "decided on the normals of its %zu patches' surfaces (%.0f %% of its area), not on the camera's own (%.2g rad RMS)",
                    r.segmentation->patches.size(), 100 * fitted.share, scatter);
      Symmetry& sym = r.analysis->classification.symmetry;
      sym.reason += std::string(sym.reason.empty() ? "" : "; ") + line;
    }
  }
  if (!r.analysis) {
    r.analysis = analyze_part(*r.part, analysis, &r.timing.analysis);
    // A depth camera's own decision is held to the same test: what one of its patches refuses, it
    // does not claim.
    if (depth_camera && r.segmentation &&
        !every_patch_allows(r.analysis->symmetry(), r.part->samples, *r.segmentation, options.patch.min_area_fraction, analysis.classify)) {
      Symmetry& sym = r.analysis->classification.symmetry;
      r.analysis->demoted_from = to_string(sym.pair);
      sym = Symmetry{};
      sym.reason = "a patch of it refuses the " + r.analysis->demoted_from + " motion its whole allows within the tolerance";
    }
  }
  if (!options.patches) r.segmentation.reset();
  if (options.group) {
    util::report(progress, "searching the symmetry group");
    r.group = symmetry_group(*r.part, *r.analysis, options.group_options, r.segmentation ? &*r.segmentation : nullptr, &r.timing.group);
  }
}

}  // namespace

Result run_pipeline(const std::string& file, const PipelineOptions& options, const util::Progress& progress) {
  Result r;
  r.file = file;
  r.options = options;
  guarded(r, [&] {
    util::report(progress, "reading the file and preparing its surface");
    r.part = load_part(file, options.load);
    analyse(r, progress);
  });
  return r;
}

Result run_pipeline(Part part, const PipelineOptions& options, const util::Progress& progress) {
  Result r;
  r.file = part.path;
  r.options = options;
  r.part = std::move(part);
  guarded(r, [&] { analyse(r, progress); });
  return r;
}

}  // namespace reuleaux::pipeline
