#pragma once
// Private to src/io: the readers whose text ends up in JSON, KML and figures (names,
// descriptions), which all require UTF-8, refuse other encodings up front.
#include <cstddef>
#include <string_view>

namespace uavplan::io_detail {

/// Offset of the first byte that breaks UTF-8, or npos.
inline std::size_t first_invalid_utf8(std::string_view text) noexcept {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + len > text.size()) return i;
    for (std::size_t k = 1; k < len; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

}  // namespace uavplan::io_detail
