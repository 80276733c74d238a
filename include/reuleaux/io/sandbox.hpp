// Third-party readers in a child process. assimp (as Debian builds it, with assertions on) aborts
// on some damaged scene files and loops forever on others; what a file costs there must not cost
// the caller its process. The child reads the scene, sends the merged triangles back over a pipe
// and exits; a signal, an early exit or the time limit becomes a LoadError.
#pragma once

#include <reuleaux/io/mesh_file.hpp>

namespace reuleaux::io {

/// read_mesh (assimp) in a forked child. Throws LoadError with read_mesh's reasons, or naming how
/// the reader failed: "the COLLADA reader (assimp) crashed on this file: signal 6 (SIGABRT)" or
/// "… did not finish within 10 s". `timeout_s` ≤ 0: no limit.
/// "SIGSEGV", "SIGABRT", … for a signal number ("unknown" for none glibc names).
std::string signal_name(int signal);

MeshFile read_mesh_isolated(const std::string& path, const LoadLimits& limits, double timeout_s);

}  // namespace reuleaux::io
