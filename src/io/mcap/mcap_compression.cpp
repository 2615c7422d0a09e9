// zstd / LZ4-frame chunk compression for the hand-written MCAP module.
#include "io/mcap/mcap_compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>

#include "io/mcap/mcap_format.hpp"

namespace frlio::io::mcap {

std::string_view compression_name(BagCompression compression) {
  switch (compression) {
    case BagCompression::kZstd:
      return kCompressionZstd;
    case BagCompression::kLz4:
      return kCompressionLz4;
    case BagCompression::kNone:
      break;
  }
  return kCompressionNone;
}

struct ChunkCompressor::Contexts {
  ZSTD_CCtx* zstd = nullptr;
  ~Contexts() { ZSTD_freeCCtx(zstd); }
};

ChunkCompressor::ChunkCompressor(BagCompression compression, int level)
    : compression_(compression), level_(level), ctx_(std::make_unique<Contexts>()) {
  if (compression_ == BagCompression::kZstd) {
    ctx_->zstd = ZSTD_createCCtx();
    if (ctx_->zstd == nullptr) throw BagError("mcap: cannot create a zstd compression context");
  }
}

ChunkCompressor::~ChunkCompressor() = default;

void ChunkCompressor::compress(std::span<const uint8_t> in, std::vector<uint8_t>& out) {
  switch (compression_) {
    case BagCompression::kNone:
      out.assign(in.begin(), in.end());
      return;
    case BagCompression::kZstd: {
      out.resize(ZSTD_compressBound(in.size()));
      const size_t n = ZSTD_compressCCtx(ctx_->zstd, out.data(), out.size(), in.data(), in.size(),
                                         level_ == 0 ? ZSTD_CLEVEL_DEFAULT : level_);
      if (ZSTD_isError(n) != 0u) {
        throw BagError(std::string("mcap: zstd compression failed: ") + ZSTD_getErrorName(n));
      }
      out.resize(n);
      return;
    }
    case BagCompression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = in.size();  // lets readers check the declared size
      prefs.compressionLevel = level_;
      out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
      const size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n) != 0u) {
        throw BagError(std::string("mcap: lz4 compression failed: ") + LZ4F_getErrorName(n));
      }
      out.resize(n);
      return;
    }
  }
}

struct ChunkDecompressor::Contexts {
  ZSTD_DCtx* zstd = nullptr;
  LZ4F_dctx* lz4 = nullptr;
  ~Contexts() {
    ZSTD_freeDCtx(zstd);
    if (lz4 != nullptr) LZ4F_freeDecompressionContext(lz4);
  }
};

ChunkDecompressor::ChunkDecompressor() : ctx_(std::make_unique<Contexts>()) {}
ChunkDecompressor::~ChunkDecompressor() = default;

std::string ChunkDecompressor::check_declared_size(std::string_view compression,
                                                   std::span<const uint8_t> in,
                                                   uint64_t declared) const {
  uint64_t stored = 0;
  bool known = false;
  if (compression == kCompressionZstd) {
    const unsigned long long n = ZSTD_getFrameContentSize(in.data(), in.size());
    if (n == ZSTD_CONTENTSIZE_ERROR) return "not a zstd frame";
    known = n != ZSTD_CONTENTSIZE_UNKNOWN;
    stored = n;
  } else if (compression == kCompressionLz4) {
    // LZ4 frame header: magic 0x184D2204, FLG (bit 3 = content size present), BD, [size u64].
    constexpr uint32_t kLz4Magic = 0x184D2204;
    uint32_t magic = 0;
    if (in.size() < 7) return "lz4 frame shorter than its header";
    std::memcpy(&magic, in.data(), 4);
    if (magic != kLz4Magic) return "not an lz4 frame";
    if ((in[4] & 0x08) != 0) {
      if (in.size() < 14) return "lz4 frame shorter than its header";
      std::memcpy(&stored, in.data() + 6, 8);
      known = true;
    }
  } else {
    return "unknown chunk compression '" + std::string(compression) + "'";
  }
  if (!known) {
    // No size in the frame header: reject sizes no valid stream of this length can produce
    // (zstd: a 4-byte RLE block yields at most 128 KiB; LZ4: under 256 bytes per input byte),
    // so hostile headers cannot make the reader reserve huge buffers.
    const uint64_t bound = compression == kCompressionZstd
                               ? (in.size() / 3 + 1) * uint64_t{128 * 1024}
                               : in.size() * uint64_t{256} + 65536;
    if (declared > bound) {
      return "chunk declares " + std::to_string(declared) + " bytes, more than " +
             std::to_string(in.size()) + " compressed bytes can hold";
    }
  }
  if (known && stored != declared) {
    return "compressed frame holds " + std::to_string(stored) + " bytes, chunk declares " +
           std::to_string(declared);
  }
  return {};
}

std::string ChunkDecompressor::decompress(std::string_view compression, std::span<const uint8_t> in,
                                          std::span<uint8_t> out) {
  if (compression == kCompressionZstd) {
    if (ctx_->zstd == nullptr) ctx_->zstd = ZSTD_createDCtx();
    if (ctx_->zstd == nullptr) return "cannot create a zstd decompression context";
    const unsigned long long declared = ZSTD_getFrameContentSize(in.data(), in.size());
    if (declared == ZSTD_CONTENTSIZE_ERROR) return "not a zstd frame";
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != out.size()) {
      return "zstd frame holds " + std::to_string(declared) + " bytes, chunk declares " +
             std::to_string(out.size());
    }
    const size_t n = ZSTD_decompressDCtx(ctx_->zstd, out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n) != 0u) return std::string("zstd: ") + ZSTD_getErrorName(n);
    if (n != out.size()) {
      return "zstd produced " + std::to_string(n) + " bytes, chunk declares " +
             std::to_string(out.size());
    }
    return {};
  }
  if (compression == kCompressionLz4) {
    if (ctx_->lz4 == nullptr) {
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx_->lz4, LZ4F_VERSION)) != 0u) {
        ctx_->lz4 = nullptr;
        return "cannot create an lz4 decompression context";
      }
    }
    LZ4F_resetDecompressionContext(ctx_->lz4);
    size_t in_pos = 0;
    size_t out_pos = 0;
    while (true) {
      size_t in_n = in.size() - in_pos;
      size_t out_n = out.size() - out_pos;
      const size_t hint = LZ4F_decompress(ctx_->lz4, out.data() + out_pos, &out_n,
                                          in.data() + in_pos, &in_n, nullptr);
      if (LZ4F_isError(hint) != 0u) return std::string("lz4: ") + LZ4F_getErrorName(hint);
      in_pos += in_n;
      out_pos += out_n;
      if (hint == 0) break;  // frame complete
      if (in_n == 0 && out_n == 0) {
        // No progress: either the input ended mid-frame or the output is full.
        return out_pos == out.size()
                   ? "lz4 frame decodes to more than the declared " + std::to_string(out.size()) +
                         " bytes"
                   : "lz4 frame truncated after " + std::to_string(out_pos) + " bytes";
      }
    }
    if (out_pos != out.size()) {
      return "lz4 produced " + std::to_string(out_pos) + " bytes, chunk declares " +
             std::to_string(out.size());
    }
    return {};
  }
  return "unknown chunk compression '" + std::string(compression) + "'";
}

}  // namespace frlio::io::mcap
