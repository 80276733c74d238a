// libFuzzer target for one format reader (REULEAUX_FUZZ_READER names it), followed for meshes by
// the clean-up every loaded mesh gets and the crease-aware normals. A FormatError is the expected
// answer to bad bytes; anything else escaping, a sanitizer report or a hang is a finding.
#include <reuleaux/io/formats.hpp>
#include <reuleaux/geometry/mesh.hpp>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reuleaux;
  io::LoadLimits limits;
  limits.max_elements = 1'000'000;  // the fuzzer's memory, not the format, sets this bound
  try {
    const io::RawGeometry g = io::REULEAUX_FUZZ_READER(std::string_view(reinterpret_cast<const char*>(data), size), limits);
    if (g.faces.cols() > 0) {
      TriangleMesh m{g.vertices, g.faces, {}};
      repair_mesh(m);
      if (m.faces.cols() > 0) compute_crease_normals(m);
    }
  } catch (const io::FormatError&) {
  }
  return 0;
}
