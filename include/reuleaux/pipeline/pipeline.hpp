// The pipeline for one file, load → samples with normals → moment matrix → decision → check, with
// the one set of options that `analyze`, `batch`, `grasp` and the Python module all take.
#pragma once

#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/util/progress.hpp>

#include <optional>
#include <string>

namespace reuleaux::pipeline {

/// Every option of the pipeline, each in one place: the command line binds its flags to these
/// fields (--normals, --crease-angle, --neighbours, --max-elements, --max-bytes to `load`;
/// --tolerance and --no-check to `analysis`).
struct PipelineOptions {
  PartOptions load;
  AnalysisOptions analysis;
  /// Segment into patches and features as well (--patches); the classification options of the
  /// patches are those of `analysis` (one --tolerance for both), their crease angle `load`'s.
  bool patches = false;
  PatchOptions patch;
  /// Search the symmetry group up to details too (symmetry/group.hpp; on by default for
  /// `analyze` and `symmetries`, --no-group turns it off; --max-deviation sets its bound).
  bool group = false;
  GroupOptions group_options;
};

struct Timing {
  double load = 0, normals = 0, analysis = 0, patches = 0, group = 0;  ///< milliseconds
};

/// One file's result: the part and its analysis, or the error that stopped it.
struct Result {
  std::string file;         ///< as given
  PipelineOptions options;  ///< what it ran with: the reports read the tolerance and the rest here
  std::optional<Part> part;
  std::optional<Analysis> analysis;
  std::optional<Segmentation> segmentation;  ///< with PipelineOptions::patches
  std::optional<SymmetryGroup> group;        ///< with PipelineOptions::group
  std::string error;                         ///< "<file>: <reason>", one line; empty when ok
  Timing timing;
  bool ok() const { return error.empty(); }
};

/// Loads and analyses one file. Never throws: every failure lands in Result::error. `progress` is
/// told each stage as it starts (reading, analysing, segmenting).
Result run_pipeline(const std::string& file, const PipelineOptions& options, const util::Progress& progress = {});
/// The same for a part already loaded or made in memory (mesh_part, cloud_part); the result's
/// `file` is the part's path (its name).
Result run_pipeline(Part part, const PipelineOptions& options, const util::Progress& progress = {});

}  // namespace reuleaux::pipeline
