// Chunk compression for MCAP: zstd (libzstd) and LZ4 frame format (liblz4), with reusable contexts.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/bag/bag_types.hpp"

namespace frlio::io::mcap {

/// The MCAP compression string for a BagCompression ("", "zstd", "lz4").
std::string_view compression_name(BagCompression compression);

/// Compresses chunk record bytes. Holds the library contexts so repeated chunks reuse them.
class ChunkCompressor {
 public:
  /// `level`: zstd level (0 = library default) or LZ4 acceleration level (0 = default).
  ChunkCompressor(BagCompression compression, int level);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;

  /// Replaces `out` with the compressed form of `in`. Throws BagError on a library failure.
  void compress(std::span<const uint8_t> in, std::vector<uint8_t>& out);

 private:
  struct Contexts;
  BagCompression compression_;
  int level_;
  std::unique_ptr<Contexts> ctx_;
};

/// Decompresses chunk records into a caller-sized buffer, never writing past it.
class ChunkDecompressor {
 public:
  ChunkDecompressor();
  ~ChunkDecompressor();
  ChunkDecompressor(const ChunkDecompressor&) = delete;
  ChunkDecompressor& operator=(const ChunkDecompressor&) = delete;

  /// Decodes `in` (compression "zstd" or "lz4") into exactly `out.size()` bytes.
  /// Returns an empty string on success, otherwise the problem (unknown compression,
  /// corrupt stream, output larger or smaller than declared).
  std::string decompress(std::string_view compression, std::span<const uint8_t> in,
                         std::span<uint8_t> out);
  /// Cheap check before the output buffer is allocated: the compression is known and the
  /// frame header's content size (when the frame stores one) equals `declared`.
  std::string check_declared_size(std::string_view compression, std::span<const uint8_t> in,
                                  uint64_t declared) const;

 private:
  struct Contexts;
  std::unique_ptr<Contexts> ctx_;
};

}  // namespace frlio::io::mcap
