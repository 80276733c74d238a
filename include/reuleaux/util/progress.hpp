// Progress of long work, as the library reports it to whoever asked: the program draws it as one
// line on a terminal, a library user as they like. Standard library only.
#pragma once

#include <functional>
#include <string>

namespace reuleaux::util {

/// Called with what is being done ("estimating normals", "ray casting candidate views") and how
/// far along it is, in [0, 1], or a negative number when that is not known. Called from the
/// thread that does the work; an empty function is not called.
using Progress = std::function<void(const std::string& stage, double fraction)>;

/// Calls `p` when it is set.
inline void report(const Progress& p, const std::string& stage, double fraction = -1) {
  if (p) p(stage, fraction);
}

}  // namespace reuleaux::util
