// Time of `reuleaux joints` on a hinge of two parts of about 10⁵ triangles each (issue #16's goal:
// at most 1 s), split into contact, classification and range. No installable peer computes
// joints from geometry; the closest, JoinABLe (Willis et al. 2022), is a learned model.
//
//   reuleaux_bench_joints [--segments N]
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/assembly/joints.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include <chrono>
#include <cstdio>
#include <string>

using namespace reuleaux;

int main(int argc, char** argv) {
  shapes::Resolution res;
  res.segments_per_turn = 400;
  res.segments_per_unit = 25;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--segments") res.segments_per_turn = std::stoi(argv[i + 1]);
  for (const char* name : {"hinge", "sleeve", "screw_and_nut", "peg_in_hole"}) {
    const shapes::Assembly a = shapes::make_assembly(name, 0.0, res);
    std::vector<pipeline::Part> parts;
    std::size_t faces = 0;
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      pipeline::Part p;
      p.path = std::string(name) + std::to_string(i);
      p.mesh = a.parts[i];
      repair_mesh(p.mesh);
      compute_crease_normals(p.mesh);
      faces = std::max<std::size_t>(faces, p.mesh.num_faces());
      parts.push_back(std::move(p));
    }
    double best = 1e300;
    std::vector<assembly::JointFound> joints;
    for (int trial = 0; trial < 3; ++trial) {
      const auto t0 = std::chrono::steady_clock::now();
      joints = assembly::find_joints(parts);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("%-14s %7zu faces per part: %zu joint(s), %s, best of 3: %.3f s\n", name, faces, joints.size(),
                joints.empty() ? "-" : joints[0].joint_class(), best);
  }
  return 0;
}
