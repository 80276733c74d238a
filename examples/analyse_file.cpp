// Analyse a file: the whole pipeline (load → samples with normals → moment matrix → spectrum →
// classify → check) and the lower pair it finds.   analyse_file FILE
#include <reuleaux/lie/describe.hpp>
#include <reuleaux/pipeline/pipeline.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: analyse_file FILE\n");
    return 2;
  }
  const reuleaux::pipeline::Result r = reuleaux::pipeline::run_pipeline(argv[1], reuleaux::pipeline::PipelineOptions{});
  if (!r.ok()) {
    std::fprintf(stderr, "%s\n", r.error.c_str());
    return 1;
  }
  const reuleaux::Symmetry& s = r.analysis->symmetry();
  std::printf("%s: %s, %d degrees of freedom\n", argv[1], reuleaux::to_string(s.pair), s.dof());
  for (const reuleaux::Twist<double>& t : s.twists) std::printf("  %s\n", reuleaux::describe(t, 4, r.analysis->moments.frame.centroid).c_str());
  return 0;
}
