// SHA-256 (FIPS 180-4), for a store's content identity: a file that is moved, renamed or copied
// keeps its hash, so its analysis is found again instead of repeated.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace reuleaux::store {

/// Incremental SHA-256: feed bytes with `update` in any pieces, then `hex` once.
class Sha256 {
 public:
  Sha256();
  void update(const void* data, std::size_t size);
  void update(std::string_view s) { update(s.data(), s.size()); }
  /// The digest as 64 lower-case hex digits. Ends the computation (call once).
  std::string hex();

 private:
  void compress(const unsigned char* block);
  std::array<std::uint32_t, 8> h_;
  std::array<unsigned char, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  ///< bytes seen
};

std::string sha256_hex(std::string_view bytes);

/// The hash of a file's content, read in pieces; nullopt when it cannot be read.
std::optional<std::string> sha256_of_file(const std::string& path);

}  // namespace reuleaux::store
