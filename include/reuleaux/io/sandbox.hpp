// Third-party readers in a child process. assimp (as Debian builds it, with assertions on) and
// OpenCASCADE abort on some damaged files and loop forever on others; what a file costs there must not cost
// the caller its process. The child reads the file, sends what it read back over a pipe
// and exits; a signal, an early exit or the time limit becomes a LoadError.
#pragma once

#include <reuleaux/io/mesh_file.hpp>

#include <functional>

namespace reuleaux::io {

/// "SIGSEGV", "SIGABRT", … for a signal number ("unknown" for none glibc names).
std::string signal_name(int signal);

/// Runs `work` in a forked child that dies with its parent and keeps none of its descriptors but
/// the pipe its result comes back on. Returns work's bytes; a LoadError (or other exception) in
/// the child comes back as a LoadError with its reason; a signal, an early exit or the time
/// limit as a LoadError naming `reader` ("the STEP reader (OpenCASCADE)").
std::string run_isolated(const std::string& path, const std::string& reader, double timeout_s, const std::function<std::string()>& work);

/// read_mesh (assimp) in a forked child. Throws LoadError with read_mesh's reasons, or naming how
/// the reader failed: "the COLLADA reader (assimp) crashed on this file: signal 6 (SIGABRT)" or
/// "… did not finish within 10 s". `timeout_s` ≤ 0: no limit.
MeshFile read_mesh_isolated(const std::string& path, const LoadLimits& limits, double timeout_s);

}  // namespace reuleaux::io
