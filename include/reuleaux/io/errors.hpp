// Stage 1 of the pipeline, loading: the one error type every loader throws, and the limits
// that keep a hostile or broken file from exhausting memory.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace reuleaux::io {

/// A file that cannot be used. what() is one line: "<path>: <reason>".
struct LoadError : std::runtime_error {
  LoadError(const std::string& path, const std::string& reason) : std::runtime_error(path + ": " + reason) {}
};

/// Refuse inputs beyond these before reading them (checked against the file size and the
/// element counts a header declares).
struct LoadLimits {
  std::uintmax_t max_file_bytes = std::uintmax_t(4) << 30;  ///< 4 GiB
  std::uint64_t max_elements = 200'000'000;                 ///< vertices, faces or points
  /// Coordinates beyond ±this are not a part's (a corrupt number, or 1e308 written for "none"):
  /// their points and faces are dropped and counted, as non-finite ones are, before any sum, grid
  /// or single-precision k-d tree sees them (squared distances of 1e19 already overflow a float).
  double max_coordinate = 1e15;
};

}  // namespace reuleaux::io
