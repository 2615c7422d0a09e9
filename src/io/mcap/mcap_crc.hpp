// CRC-32 (zlib, the polynomial MCAP uses) over byte ranges of any length.
#pragma once

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <span>

namespace frlio::io::mcap {

/// Continues `crc` over `bytes` (start with 0). zlib takes 32-bit lengths: feed in pieces.
inline uint32_t crc32_update(uint32_t crc, std::span<const uint8_t> bytes) {
  const uint8_t* p = bytes.data();
  size_t n = bytes.size();
  uLong c = crc;
  while (n > 0) {
    const auto piece = static_cast<uInt>(std::min<size_t>(n, size_t{1} << 30));
    c = ::crc32(c, p, piece);
    p += piece;
    n -= piece;
  }
  return static_cast<uint32_t>(c);
}

}  // namespace frlio::io::mcap
