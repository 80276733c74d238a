#include <reuleaux/pipeline/pipeline.hpp>

#include <new>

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

void analyse(Result& r, const util::Progress& progress) {
  const PipelineOptions& options = r.options;
  r.timing.load = r.part->load_ms;
  r.timing.normals = r.part->normals_ms;
  util::report(progress, "analysing the surface");
  AnalysisOptions analysis = options.analysis;
  analysis.classify = for_samples(analysis.classify, r.part->samples);
  r.analysis = analyze_part(*r.part, analysis, &r.timing.analysis);
  if (options.patches) {
    util::report(progress, "segmenting into patches");
    PatchOptions po = options.patch;
    po.classify = analysis.classify;
    r.segmentation = segment_part(*r.part, po, options.load.crease_angle_deg, &r.timing.patches);
  }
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
