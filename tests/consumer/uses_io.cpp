// The README's library snippet: the whole pipeline on a file, through the installed package.
#include <reuleaux/pipeline/pipeline.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const reuleaux::pipeline::Result r = reuleaux::pipeline::run_pipeline(argv[1], reuleaux::pipeline::PipelineOptions{});
  if (!r.ok()) {
    std::fprintf(stderr, "%s\n", r.error.c_str());
    return 1;
  }
  const std::string found = reuleaux::to_string(r.analysis->symmetry().pair);
  std::printf("%s: %s\n", argv[1], found.c_str());
  return found == argv[2] ? 0 : 1;
}
