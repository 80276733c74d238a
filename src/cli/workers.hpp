// Batch isolation: each file is analysed in a worker process of its own, so that a crash, an
// abort inside a third-party library, a hang or runaway memory costs that file only.
#pragma once

#include <reuleaux/pipeline/pipeline.hpp>

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace reuleaux::cli {

struct WorkerLimits {
  double timeout_s = 900;     ///< per file, wall clock; 0: none
  double max_memory_mib = 0;  ///< per worker address space (RLIMIT_AS); 0: none
};

/// Analyses files[i] for every i in worker processes, at most `jobs` at once, and hands each
/// result (schema reuleaux/analysis-1) to `done` in the parent as it arrives, in completion order.
/// A worker that dies by a signal, outlives the timeout or exceeds the memory limit yields an
/// `ok: false` result naming the cause. The parent stays single-threaded, so forking is safe.
///
/// For tests of the isolation itself, REULEAUX_FAULT_INJECTION="segv:NAME,abort:NAME,hang:NAME,
/// alloc:NAME" makes a worker whose file path contains NAME raise SIGSEGV, abort, sleep forever or
/// allocate without end; it is read only here, in the workers.
///
/// What the workers write beside the results, each in its folder when set: the HTML page of each
/// part (as report::page_name(file), loading the viewer from report::kViewerScriptsName beside
/// it) and its patch labels (<name>.labels.txt). A file that cannot be written is named on
/// standard error.
struct WorkerOutputs {
  std::string page_dir, labels_dir;
  std::string index_name;  ///< the batch index's file name beside the pages, which link back to it
};

void run_isolated(const std::vector<std::string>& files, int jobs, const WorkerLimits& limits, const pipeline::PipelineOptions& options,
                  const std::function<void(std::size_t, const nlohmann::json&)>& done, const WorkerOutputs& outputs = {});

}  // namespace reuleaux::cli
