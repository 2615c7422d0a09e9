// ROS 1 bag v2.0 linear scan: record framing, connection records, chunk decompression.
#include "io/rosbag2/ros1_scan.hpp"

#include <bzlib.h>
#include <lz4frame.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

#include "io/rosbag2/issue_log.hpp"

namespace frlio::io::rosbag2 {
namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";

enum Op : uint8_t {
  kOpMessageData = 0x02,
  kOpBagHeader = 0x03,
  kOpIndexData = 0x04,
  kOpChunk = 0x05,
  kOpChunkInfo = 0x06,
  kOpConnection = 0x07,
};

uint32_t u32_at(std::span<const uint8_t> b, size_t at) {
  return uint32_t{b[at]} | (uint32_t{b[at + 1]} << 8) | (uint32_t{b[at + 2]} << 16) |
         (uint32_t{b[at + 3]} << 24);
}

uint64_t u64_at(std::span<const uint8_t> b, size_t at) {
  return uint64_t{u32_at(b, at)} | (uint64_t{u32_at(b, at + 4)} << 32);
}

using Field = std::pair<std::string_view, std::span<const uint8_t>>;

/// Splits `name=value` fields (each `u32 len` + bytes) filling exactly `bytes`. Returns the
/// problem with its position relative to `bytes`, or empty.
std::string parse_fields(std::span<const uint8_t> bytes, std::vector<Field>& fields) {
  fields.clear();
  for (size_t f = 0; f < bytes.size();) {
    if (bytes.size() - f < 4) return "header field length cut at +" + std::to_string(f);
    const size_t len = u32_at(bytes, f);
    if (len > bytes.size() - f - 4) {
      return "header field at +" + std::to_string(f) + " claims " + std::to_string(len) +
             " bytes, " + std::to_string(bytes.size() - f - 4) + " remain in the header";
    }
    const auto field = bytes.subspan(f + 4, len);
    const auto* chars = reinterpret_cast<const char*>(field.data());
    const void* eq = std::memchr(chars, '=', field.size());
    if (eq == nullptr) return "header field at +" + std::to_string(f) + " has no '='";
    const size_t name_len = static_cast<size_t>(static_cast<const char*>(eq) - chars);
    fields.emplace_back(std::string_view(chars, name_len), field.subspan(name_len + 1));
    f += 4 + len;
  }
  return {};
}

std::optional<std::span<const uint8_t>> find_field(const std::vector<Field>& fields,
                                                   std::string_view name) {
  for (const Field& f : fields) {
    if (f.first == name) return f.second;
  }
  return std::nullopt;
}

std::optional<uint64_t> uint_field(const std::vector<Field>& fields, std::string_view name,
                                   size_t bytes) {
  const auto v = find_field(fields, name);
  if (!v || v->size() != bytes) return std::nullopt;
  if (bytes == 1) return (*v)[0];
  if (bytes == 4) return u32_at(*v, 0);
  return u64_at(*v, 0);
}

std::string text_field(const std::vector<Field>& fields, std::string_view name) {
  const auto v = find_field(fields, name);
  return v ? std::string(reinterpret_cast<const char*>(v->data()), v->size()) : std::string();
}

/// One record `u32 header_len, header, u32 data_len, data` at `pos` of `region`.
struct Record {
  std::vector<Field> fields;
  uint8_t op = 0;
  size_t data_at = 0;       ///< relative to the region
  uint64_t data_len = 0;    ///< as the record claims
  uint64_t data_avail = 0;  ///< what the region holds (< data_len when cut)
  size_t next = 0;          ///< position after the record (valid when not cut)
  bool data_cut = false;    ///< header complete, data runs past the region's end
};

/// Returns the problem (framing cut or corrupt), or empty. With data_cut set the header is
/// usable and the problem describes the cut.
std::string parse_record(std::span<const uint8_t> region, size_t pos, Record& r) {
  r.fields.clear();
  r.op = 0;
  r.data_at = r.next = 0;
  r.data_len = r.data_avail = 0;
  r.data_cut = false;
  const size_t end = region.size();
  if (end - pos < 4) {
    return "record header length cut (" + std::to_string(end - pos) + " of 4 bytes present)";
  }
  const size_t header_len = u32_at(region, pos);
  const size_t header_at = pos + 4;
  if (header_len > end - header_at) {
    return "record header claims " + std::to_string(header_len) + " bytes, " +
           std::to_string(end - header_at) + " remain";
  }
  if (std::string problem = parse_fields(region.subspan(header_at, header_len), r.fields);
      !problem.empty()) {
    return problem;
  }
  const auto op = uint_field(r.fields, "op", 1);
  if (!op) return "record header has no 1-byte 'op' field";
  r.op = static_cast<uint8_t>(*op);
  const size_t data_len_at = header_at + header_len;
  if (end - data_len_at < 4) {
    r.data_cut = true;
    r.data_at = end;
    r.data_len = 0;
    r.data_avail = 0;
    return "record data length cut (" + std::to_string(end - data_len_at) + " of 4 bytes present)";
  }
  r.data_len = u32_at(region, data_len_at);
  r.data_at = data_len_at + 4;
  r.data_avail = std::min<uint64_t>(r.data_len, end - r.data_at);
  r.next = r.data_at + r.data_avail;
  if (r.data_len > end - r.data_at) {
    r.data_cut = true;
    return "record data claims " + std::to_string(r.data_len) + " bytes, " +
           std::to_string(end - r.data_at) + " remain";
  }
  return {};
}

std::string op_name(uint8_t op) {
  switch (op) {
    case kOpMessageData:
      return "message data";
    case kOpBagHeader:
      return "bag header";
    case kOpIndexData:
      return "index data";
    case kOpChunk:
      return "chunk";
    case kOpChunkInfo:
      return "chunk info";
    case kOpConnection:
      return "connection";
    default:
      return "op " + std::to_string(op);
  }
}

/// Output grows with what the stream really produces (a small hostile chunk cannot make us
/// allocate its claimed size), up to size + 1 so an overrun is detected.
size_t next_capacity(size_t current, uint64_t size, size_t input_bytes) {
  const uint64_t cap = size + 1;
  if (current == 0)
    return static_cast<size_t>(
        std::min<uint64_t>(cap, std::max<uint64_t>(64 << 10, uint64_t{input_bytes} * 4)));
  return static_cast<size_t>(std::min<uint64_t>(cap, uint64_t{current} * 2));
}

std::string inflate_bz2(std::span<const uint8_t> in, uint64_t size, std::vector<uint8_t>& out) {
  bz_stream s{};
  out.clear();
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) return "cannot start the bz2 decoder";
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(in.data()));
  s.avail_in = static_cast<unsigned>(in.size());
  size_t produced = 0;
  std::string problem;
  out.resize(next_capacity(0, size, in.size()));
  for (;;) {
    s.next_out = reinterpret_cast<char*>(out.data() + produced);
    s.avail_out = static_cast<unsigned>(out.size() - produced);
    const unsigned in_before = s.avail_in;
    const int rc = BZ2_bzDecompress(&s);
    const size_t now = out.size() - s.avail_out;
    const bool progress = now != produced || s.avail_in != in_before;
    produced = now;
    if (rc == BZ_STREAM_END) break;
    if (rc != BZ_OK) {
      problem = "bz2 data error (code " + std::to_string(rc) + ")";
      break;
    }
    if (s.avail_out == 0) {
      if (out.size() > size) {
        problem = "bz2 data decompresses to more than the " + std::to_string(size) +
                  " bytes its header says";
        break;
      }
      out.resize(next_capacity(out.size(), size, in.size()));
      continue;
    }
    if (s.avail_in == 0) {
      problem = "bz2 stream is cut (compressed data ends early)";
      break;
    }
    if (!progress) {
      problem = "bz2 decoder makes no progress";
      break;
    }
  }
  BZ2_bzDecompressEnd(&s);
  if (problem.empty() && produced != size) {
    problem = "bz2 data decompresses to " + std::to_string(produced) + " bytes, its header says " +
              std::to_string(size);
  }
  out.resize(std::min<uint64_t>(produced, size));
  return problem;
}

std::string inflate_lz4_frame(std::span<const uint8_t> in, uint64_t size,
                              std::vector<uint8_t>& out) {
  LZ4F_dctx* ctx = nullptr;
  out.clear();
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    return "cannot start the lz4 decoder";
  }
  size_t consumed = 0;
  size_t produced = 0;
  std::string problem;
  out.resize(next_capacity(0, size, in.size()));
  for (;;) {
    size_t dst = out.size() - produced;
    size_t src = in.size() - consumed;
    const size_t rc =
        LZ4F_decompress(ctx, out.data() + produced, &dst, in.data() + consumed, &src, nullptr);
    produced += dst;
    consumed += src;
    if (LZ4F_isError(rc)) {
      problem = std::string("lz4 frame error: ") + LZ4F_getErrorName(rc);
      break;
    }
    if (rc == 0) break;  // frame complete
    if (produced == out.size()) {
      if (out.size() > size) {
        problem = "lz4 data decompresses to more than the " + std::to_string(size) +
                  " bytes its header says";
        break;
      }
      out.resize(next_capacity(out.size(), size, in.size()));
      continue;
    }
    if (consumed == in.size()) {
      problem = "lz4 frame is cut (compressed data ends early)";
      break;
    }
    if (dst == 0 && src == 0) {
      problem = "lz4 decoder makes no progress";
      break;
    }
  }
  LZ4F_freeDecompressionContext(ctx);
  if (problem.empty() && produced != size) {
    problem = "lz4 data decompresses to " + std::to_string(produced) + " bytes, its header says " +
              std::to_string(size);
  }
  out.resize(std::min<uint64_t>(produced, size));
  return problem;
}

/// Fills `c` from a connection record (header: conn, topic; data: the connection header).
std::string parse_connection(const Record& r, std::span<const uint8_t> data, Ros1Connection& c) {
  const auto id = uint_field(r.fields, "conn", 4);
  if (!id) return "connection record without a 4-byte 'conn' field";
  c.id = static_cast<uint32_t>(*id);
  c.topic = text_field(r.fields, "topic");
  std::vector<Field> header;
  if (std::string problem = parse_fields(data, header); !problem.empty()) {
    return "connection " + std::to_string(c.id) + " header: " + problem;
  }
  c.type = text_field(header, "type");
  c.md5sum = text_field(header, "md5sum");
  c.definition = text_field(header, "message_definition");
  if (c.topic.empty()) c.topic = text_field(header, "topic");
  if (c.topic.empty() || c.type.empty()) {
    return "connection " + std::to_string(c.id) + " has no topic or no type";
  }
  return {};
}

class Scanner {
 public:
  Scanner(std::span<const uint8_t> file, const std::string& name, const Ros1ScanLimits& limits)
      : file_(file), name_(name), limits_(limits) {}

  Ros1Scan run() {
    if (file_.size() < kMagic.size() ||
        std::memcmp(file_.data(), kMagic.data(), kMagic.size()) != 0) {
      stop(0, "not a ROS 1 bag v2.0 (the magic line is not \"#ROSBAG V2.0\")");
      return finish();
    }
    Record r;
    std::vector<uint8_t> scratch;
    for (size_t pos = kMagic.size(); pos < file_.size();) {
      const std::string problem = parse_record(file_, pos, r);
      if (!problem.empty() && !r.data_cut) {
        // A damaged record header (flipped bytes, a wrong length before it): what follows is
        // still readable from the next chunk record on.
        if (const std::optional<size_t> next = find_next_chunk(pos + 1)) {
          log_.add(name_, pos, "",
                   "record at byte " + std::to_string(pos) + ": " + problem + "; skipped " +
                       std::to_string(*next - pos) + " bytes to the next chunk at byte " +
                       std::to_string(*next));
          pos = *next;
          continue;
        }
        stop(pos, "record at byte " + std::to_string(pos) + ": " + problem +
                      " (file ends at byte " + std::to_string(file_.size()) +
                      "); reading stops here");
        break;
      }
      if (r.op == kOpChunk && r.data_cut && r.data_at < file_.size()) {
        chunk(pos, r, scratch);
        stop(pos, "the file ends inside the chunk at byte " + std::to_string(pos) + " (" +
                      std::to_string(r.data_avail) + " of " + std::to_string(r.data_len) +
                      " data bytes present): kept " + std::to_string(kept_in_chunk_) +
                      " message(s) from the readable part; reading stops here");
        break;
      }
      if (r.data_cut) {
        stop(pos, op_name(r.op) + " record at byte " + std::to_string(pos) + ": " + problem +
                      " (file ends at byte " + std::to_string(file_.size()) +
                      "); reading stops here");
        break;
      }
      const auto data = file_.subspan(r.data_at, r.data_len);
      switch (r.op) {
        case kOpBagHeader:
          bag_header(pos, r);
          break;
        case kOpConnection:
          connection(pos, r, data);
          break;
        case kOpChunk:
          chunk(pos, r, scratch);
          break;
        case kOpIndexData:
        case kOpChunkInfo:
          break;  // the index is what we do without
        case kOpMessageData:
          log_.add(name_, pos, "", "message data record outside a chunk ignored");
          break;
        default:
          log_.add(name_, pos, "", "unknown record " + op_name(r.op) + " skipped");
          break;
      }
      if (index_pos_ != 0 && pos >= index_pos_) {
        if (r.op == kOpConnection) ++seen_connections_;
        if (r.op == kOpChunkInfo) ++seen_chunk_infos_;
      }
      pos = r.next;
    }
    if (index_pos_ != 0 && !scan_.stopped_early &&
        (seen_connections_ < index_connections_ || seen_chunk_infos_ < index_chunk_infos_)) {
      // Cut at a record boundary inside the index: every chunk is there, the index is not.
      log_.add(name_, index_pos_, "",
               "the index at byte " + std::to_string(index_pos_) + " is cut: " +
                   std::to_string(seen_connections_) + " of " + std::to_string(index_connections_) +
                   " connection and " + std::to_string(seen_chunk_infos_) + " of " +
                   std::to_string(index_chunk_infos_) + " chunk-info records before the file " +
                   "ends at byte " + std::to_string(file_.size()));
    }
    return finish();
  }

 private:
  void stop(uint64_t offset, const std::string& problem) {
    log_.add(name_, offset, "", problem);
    scan_.stopped_early = true;
  }

  /// The start of the next chunk record at or after `from` whose header parses and whose data
  /// fits in the file. Candidates are found by their op field (length 4, "op=", 0x05); the record
  /// start is tried at every offset up to kMaxResyncHeaderBytes before it, since the header's
  /// fields come in any order. Only chunks: connection and message records also occur inside
  /// chunk data, and chunks never nest.
  [[nodiscard]] std::optional<size_t> find_next_chunk(size_t from) const {
    static constexpr uint8_t kOpField[] = {4, 0, 0, 0, 'o', 'p', '=', kOpChunk};
    constexpr size_t kMaxResyncHeaderBytes = 4096;
    Record r;
    for (size_t at = from; at < file_.size();) {
      const auto hit = std::search(file_.begin() + static_cast<std::ptrdiff_t>(at), file_.end(),
                                   std::begin(kOpField), std::end(kOpField));
      if (hit == file_.end()) return std::nullopt;
      const size_t field = static_cast<size_t>(hit - file_.begin());
      const size_t lowest =
          field >= from + kMaxResyncHeaderBytes + 4 ? field - kMaxResyncHeaderBytes - 4 : from;
      for (size_t start = lowest; start + 4 <= field; ++start) {
        const size_t header_len = u32_at(file_, start);
        if (header_len > kMaxResyncHeaderBytes || field + sizeof kOpField > start + 4 + header_len)
          continue;  // the op field would not lie inside this header
        if (parse_record(file_, start, r).empty() && r.op == kOpChunk) return start;
      }
      at = field + 1;
    }
    return std::nullopt;
  }

  Ros1Scan finish() {
    scan_.issues = log_.issues();
    return std::move(scan_);
  }

  void bag_header(size_t pos, const Record& r) {
    const auto index_pos = uint_field(r.fields, "index_pos", 8);
    if (index_pos && *index_pos != 0 && *index_pos < file_.size()) {
      index_pos_ = *index_pos;
      index_connections_ = uint_field(r.fields, "conn_count", 4).value_or(0);
      index_chunk_infos_ = uint_field(r.fields, "chunk_count", 4).value_or(0);
    }
    if (!index_pos || *index_pos == 0) {
      log_.add(name_, pos, "", "bag header has no index position: the recording was not closed");
    } else if (*index_pos >= file_.size()) {
      log_.add(name_, pos, "",
               "bag header puts the index at byte " + std::to_string(*index_pos) +
                   ", beyond the file end (" + std::to_string(file_.size()) +
                   " bytes): the file is truncated");
    }
  }

  void connection(uint64_t offset, const Record& r, std::span<const uint8_t> data) {
    Ros1Connection c;
    if (std::string problem = parse_connection(r, data, c); !problem.empty()) {
      log_.add(name_, offset, "", problem + "; connection ignored");
      return;
    }
    scan_.connections.try_emplace(c.id, std::move(c));
  }

  void chunk(size_t pos, const Record& r, std::vector<uint8_t>& scratch) {
    kept_in_chunk_ = 0;
    const std::string where = "chunk at byte " + std::to_string(pos) + ": ";
    Ros1Chunk c;
    c.record_offset = pos;
    c.data_offset = r.data_at;
    c.data_len = r.data_avail;
    c.cut = r.data_cut;
    const std::string compression = text_field(r.fields, "compression");
    if (compression == "none") {
      c.compression = Ros1Compression::kNone;
    } else if (compression == "bz2") {
      c.compression = Ros1Compression::kBz2;
    } else if (compression == "lz4") {
      c.compression = Ros1Compression::kLz4;
    } else {
      log_.add(name_, pos, "", where + "unknown compression '" + compression + "'; chunk skipped");
      return;
    }
    const auto size = uint_field(r.fields, "size", 4);
    if (!size) {
      log_.add(name_, pos, "", where + "no 4-byte 'size' field; chunk skipped");
      return;
    }
    const uint64_t max_bytes = std::min<uint64_t>(limits_.max_chunk_bytes, UINT32_MAX);
    if (*size > max_bytes) {
      log_.add(name_, pos, "",
               where + "claims an uncompressed size of " + std::to_string(*size) +
                   " bytes (limit " + std::to_string(max_bytes) + "); chunk skipped");
      return;
    }
    c.size = *size;
    if (scan_.chunks.size() >= UINT32_MAX) return;
    const Ros1ChunkBytes bytes = read_ros1_chunk(file_, c, scratch);
    if (!bytes.problem.empty() && !c.cut) {
      log_.add(name_, pos, "", where + bytes.problem + "; chunk skipped");
      return;
    }
    const auto chunk_index = static_cast<uint32_t>(scan_.chunks.size());
    scan_.chunks.push_back(c);
    // Offsets inside an uncompressed chunk are file offsets; inside a compressed one they are
    // reported relative to the decompressed chunk.
    const bool raw = c.compression == Ros1Compression::kNone;
    auto at = [&](size_t inner) {
      return raw ? "record at byte " + std::to_string(c.data_offset + inner)
                 : "record at +" + std::to_string(inner) + " of the decompressed chunk";
    };
    Record inner;
    for (size_t p = 0; p < bytes.bytes.size();) {
      const std::string problem = parse_record(bytes.bytes, p, inner);
      if (!problem.empty()) {
        // In a cut chunk the readable part simply ends mid-record.
        if (!c.cut) {
          log_.add(name_, raw ? c.data_offset + p : pos, "",
                   where + at(p) + ": " + problem + "; rest of the chunk skipped");
        }
        break;
      }
      const auto data = bytes.bytes.subspan(inner.data_at, inner.data_len);
      if (inner.op == kOpConnection) {
        connection(raw ? c.data_offset + p : pos, inner, data);
      } else if (inner.op == kOpMessageData) {
        message(raw ? c.data_offset + p : pos, where + at(p), inner, chunk_index);
      }
      p = inner.next;
    }
  }

  void message(uint64_t offset, const std::string& where, const Record& r, uint32_t chunk_index) {
    const auto conn = uint_field(r.fields, "conn", 4);
    const auto time = uint_field(r.fields, "time", 8);
    if (!conn || !time) {
      log_.add(name_, offset, "",
               where + ": message without 4-byte 'conn' or 8-byte 'time'; skipped");
      return;
    }
    const auto id = static_cast<uint32_t>(*conn);
    if (scan_.connections.find(id) == scan_.connections.end()) {
      log_.add(name_, offset, "",
               where + ": message on connection " + std::to_string(id) +
                   " before its connection record; skipped");
      return;
    }
    Ros1MessageEntry e;
    const uint64_t sec = *time & 0xFFFFFFFFu;
    const uint64_t nsec = *time >> 32;
    e.time_ns = static_cast<int64_t>(sec * 1'000'000'000 + nsec);
    e.chunk = chunk_index;
    e.data_offset = static_cast<uint32_t>(r.data_at);
    e.data_len = static_cast<uint32_t>(r.data_len);
    scan_.messages[id].push_back(e);
    ++kept_in_chunk_;
  }

  std::span<const uint8_t> file_;
  const std::string& name_;
  Ros1ScanLimits limits_;
  Ros1Scan scan_;
  IssueLog log_;
  uint64_t kept_in_chunk_ = 0;
  uint64_t index_pos_ = 0;  ///< from the bag header, when inside the file
  uint64_t index_connections_ = 0;
  uint64_t index_chunk_infos_ = 0;
  uint64_t seen_connections_ = 0;
  uint64_t seen_chunk_infos_ = 0;
};

}  // namespace

Ros1ChunkBytes read_ros1_chunk(std::span<const uint8_t> file, const Ros1Chunk& chunk,
                               std::vector<uint8_t>& scratch) {
  Ros1ChunkBytes r;
  if (chunk.data_offset > file.size() || chunk.data_len > file.size() - chunk.data_offset) {
    r.problem = "chunk data lies outside the file";
    return r;
  }
  const auto in = file.subspan(chunk.data_offset, chunk.data_len);
  switch (chunk.compression) {
    case Ros1Compression::kNone:
      r.bytes = in.first(std::min<uint64_t>(in.size(), chunk.size));
      if (in.size() != chunk.size) {
        r.problem = "uncompressed chunk holds " + std::to_string(in.size()) +
                    " bytes, its header says " + std::to_string(chunk.size);
      }
      return r;
    case Ros1Compression::kBz2:
      r.problem = inflate_bz2(in, chunk.size, scratch);
      break;
    case Ros1Compression::kLz4:
      r.problem = inflate_lz4_frame(in, chunk.size, scratch);
      break;
  }
  r.bytes = scratch;
  return r;
}

Ros1Scan scan_ros1_bag(std::span<const uint8_t> file, const std::string& name,
                       const Ros1ScanLimits& limits) {
  return Scanner(file, name, limits).run();
}

}  // namespace frlio::io::rosbag2
