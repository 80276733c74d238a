// Grasp a part: seven frictionless fingers synthesised on a closed mesh, refined on the surface
// and certified by the exact form-closure LP.   grasp_part MESH
#include <reuleaux/pipeline/grasp_part.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: grasp_part MESH\n");
    return 2;
  }
  using namespace reuleaux;
  const pipeline::Result r = pipeline::run_pipeline(argv[1], pipeline::PipelineOptions{});
  if (!r.ok()) {
    std::fprintf(stderr, "%s\n", r.error.c_str());
    return 1;
  }
  const pipeline::GraspRun run = pipeline::grasp_part(r, pipeline::GraspRequest{});
  if (!run.grasp.found) {
    std::printf("%s: no grasp: %s\n", argv[1], run.grasp.reason.c_str());
    return 1;
  }
  std::printf("%s: form closure with %zu fingers, epsilon %.3f, certified with rank %d\n", argv[1], run.grasp.contacts.size(),
              run.grasp.quality.epsilon, run.certificate.rank);
  return 0;
}
