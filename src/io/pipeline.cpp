#include <reuleaux/io/pipeline.hpp>

#include <new>

namespace reuleaux::io {

Result run_pipeline(const std::string& file, const PipelineOptions& options) {
  Result r;
  r.file = file;
  try {
    r.part = load_part(file, options.load);
    r.timing.load = r.part->load_ms;
    r.timing.normals = r.part->normals_ms;
    r.analysis = analyze_part(*r.part, options.analysis, &r.timing.analysis);
    if (options.patches) {
      PatchOptions po = options.patch;
      po.classify = options.analysis.classify;
      r.segmentation = segment_part(*r.part, po, options.load.crease_angle_deg, &r.timing.patches);
    }
  } catch (const LoadError& e) {
    r.error = e.what();
  } catch (const std::bad_alloc&) {
    r.error = file + ": out of memory";  // batch workers name their --max-memory instead
  } catch (const std::exception& e) {
    r.error = file + ": " + e.what();
  }
  return r;
}

}  // namespace reuleaux::io
