// Bytes and text: UTF-8 validity and the percent-encoding that carries a non-UTF-8 file name
// through JSON exactly. Standard library only, so that the store and the reports share it
// without pulling in the geometry.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

namespace reuleaux::util {

bool valid_utf8(std::string_view s);
/// The bytes of s with '%', controls and every byte ≥ 0x80 as %XX, so that a non-UTF-8 file name
/// survives JSON exactly (the `file_bytes` field); `percent_decoded` inverts it.
std::string percent_encoded(std::string_view s);
std::string percent_decoded(std::string_view s);

/// s with every occurrence of each `from` replaced by its `to`, the pairs in turn (how the program
/// and the Python module say the library's option names in their own words).
std::string replaced(std::string s, std::initializer_list<std::pair<std::string_view, std::string_view>> pairs);

}  // namespace reuleaux::util
