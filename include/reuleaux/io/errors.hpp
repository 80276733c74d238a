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
  std::uint64_t max_elements = 200'000'000;                  ///< vertices, faces or points
};

}  // namespace reuleaux::io
