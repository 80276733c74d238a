// Bytes and text: UTF-8 validity and the percent-encoding that carries a non-UTF-8 file name
// through JSON exactly. Standard library only, so that the store and the reports share it
// without pulling in the geometry.
#pragma once

#include <string>
#include <string_view>

namespace reuleaux::util {

bool valid_utf8(std::string_view s);
/// The bytes of s with '%', controls and every byte ≥ 0x80 as %XX, so that a non-UTF-8 file name
/// survives JSON exactly (the `file_bytes` field); `percent_decoded` inverts it.
std::string percent_encoded(std::string_view s);
std::string percent_decoded(std::string_view s);

}  // namespace reuleaux::util
