// McapReader: summary/footer parsing, linear-scan fallback, chunk decoding and a log-time merge
// of chunks that may overlap in time.
#include "io/mcap/mcap_reader.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>
#include <unordered_map>

#include "io/mcap/mapped_file.hpp"
#include "io/mcap/mcap_bytes.hpp"
#include "io/mcap/mcap_compression.hpp"
#include "io/mcap/mcap_crc.hpp"
#include "io/mcap/mcap_format.hpp"

namespace frlio::io {

using mcap::ByteCursor;
using mcap::Opcode;

namespace {

constexpr size_t kChannelSlots = 65536;
constexpr int64_t kNoTime = std::numeric_limits<int64_t>::max();

std::string hex_op(uint8_t opcode) {
  static constexpr char kDigits[] = "0123456789abcdef";
  return std::string("0x") + kDigits[opcode >> 4] + kDigits[opcode & 15];
}

/// MCAP stores u64 nanoseconds; fr-lio uses int64. Values past int64 are clamped.
int64_t to_ns(uint64_t t) {
  return t > static_cast<uint64_t>(kNoTime - 1) ? kNoTime - 1 : static_cast<int64_t>(t);
}

/// One top-level record located in a byte range.
struct RecordView {
  uint8_t opcode = 0;
  uint64_t offset = 0;  ///< of the opcode byte, relative to the range start
  std::span<const uint8_t> body;
};

enum class RecordStatus { kOk, kEnd, kDamaged };

/// A message as the merge sees it: where its payload sits in its source buffer.
struct MsgRef {
  int64_t log_time = 0;
  int64_t publish_time = 0;
  uint64_t data_offset = 0;
  uint32_t data_size = 0;
  int32_t topic = 0;
  uint64_t order = 0;  ///< file order for ties (record offset)
};

struct ChunkRef {
  uint64_t offset = 0;  ///< of the Chunk record in the file
  uint64_t length = 0;  ///< whole record, 0 = unknown (trust the record prefix)
  int64_t start = 0;
  int64_t end = 0;
  bool channels_known = false;  ///< `channels` lists every channel in the chunk
  std::vector<uint16_t> channels;
  std::vector<uint64_t> index_offsets;  ///< MessageIndex record per channel (from ChunkIndex)
  std::vector<std::pair<uint16_t, uint64_t>> index_counts;  ///< from MessageIndex records
};

struct SchemaRec {
  std::string name;
  std::string encoding;
  std::string data;
};

struct ChannelRec {
  uint16_t schema_id = 0;
  std::string topic;
  std::string encoding;
  std::string qos;
  std::string type_hash;
};

/// A decoded chunk (or the file's loose messages) being merged.
struct Source {
  std::unique_ptr<uint8_t[]> buffer;  // decompressed records (unused for mapped data)
  uint64_t capacity = 0;
  const uint8_t* base = nullptr;
  std::vector<MsgRef> refs;
  size_t pos = 0;
};

}  // namespace

struct McapReader::Impl {
  std::string name;
  McapReadOptions options;
  std::unique_ptr<mcap::MappedFile> mapping;
  std::span<const uint8_t> file;

  std::string profile, library;
  std::unordered_map<uint16_t, SchemaRec> schemas;
  std::unordered_map<uint16_t, ChannelRec> channels;
  std::vector<int32_t> channel_topic = std::vector<int32_t>(kChannelSlots, -1);
  std::vector<TopicInfo> topics;
  std::vector<McapMetadata> metadata;
  std::vector<BagIssue> issues;
  size_t suppressed_issues = 0;

  std::vector<ChunkRef> chunks;  // sorted by (start, offset) before iteration
  std::vector<MsgRef> loose;     // messages outside chunks, sorted by time
  bool indexed = false;
  bool have_statistics = false;
  std::unordered_map<uint16_t, uint64_t> counts;
  int64_t start_time = 0, end_time = 0;

  mcap::ChunkDecompressor decompressor;

  // Iteration state.
  std::vector<char> topic_enabled;
  int64_t seek_time = std::numeric_limits<int64_t>::min();
  size_t next_chunk = 0;
  size_t loose_pos = 0;
  std::vector<std::unique_ptr<Source>> active;
  std::vector<std::unique_ptr<Source>> spare;
  bool reported_budget = false;

  // ---------------------------------------------------------------- issues
  void issue(uint64_t offset, std::string problem, std::string topic = {}) {
    if (issues.size() < options.max_issues) {
      issues.push_back({name, offset, std::move(topic), std::move(problem)});
      return;
    }
    // Bounded memory on hostile input: one trailing entry counts the rest.
    if (++suppressed_issues == 1) issues.push_back({name, offset, {}, {}});
    issues.back().problem = std::to_string(suppressed_issues) + " further issues not listed";
  }

  // ---------------------------------------------------------------- records
  /// Reads the record at `pos` of `range` (whose first byte is at file offset `base`).
  RecordStatus read_record(std::span<const uint8_t> range, uint64_t pos, uint64_t base,
                           RecordView& out, const char* where) {
    if (pos == range.size()) return RecordStatus::kEnd;
    const uint64_t left = range.size() - pos;
    if (left < mcap::kRecordPrefixBytes) {
      issue(base + pos, std::string(where) + ": truncated record header (" + std::to_string(left) +
                            " of 9 bytes)");
      return RecordStatus::kDamaged;
    }
    ByteCursor c(range.data() + pos, left);
    out.opcode = c.u8();
    const uint64_t len = c.u64();
    if (len > left - mcap::kRecordPrefixBytes) {
      issue(base + pos, std::string(where) + ": record " + hex_op(out.opcode) + " claims " +
                            std::to_string(len) + " bytes but only " +
                            std::to_string(left - mcap::kRecordPrefixBytes) + " remain");
      return RecordStatus::kDamaged;
    }
    out.offset = pos;
    out.body = c.bytes(len);
    return RecordStatus::kOk;
  }

  void parse_schema(std::span<const uint8_t> body, uint64_t at) {
    ByteCursor c(body);
    const uint16_t id = c.u16();
    SchemaRec s;
    s.name = c.string();
    s.encoding = c.string();
    const auto data = c.bytes32();
    if (!c.ok()) return issue(at, "Schema record too short for its fields");
    if (id == 0) return issue(at, "Schema with reserved id 0 ignored");
    s.data.assign(reinterpret_cast<const char*>(data.data()), data.size());
    schemas.try_emplace(id, std::move(s));
  }

  bool parse_string_map(ByteCursor& c, std::vector<std::pair<std::string, std::string>>& out) {
    ByteCursor m(c.bytes32());
    while (c.ok() && m.ok() && m.remaining() > 0) {
      std::string k(m.string());
      std::string v(m.string());
      if (m.ok()) out.emplace_back(std::move(k), std::move(v));
    }
    return c.ok() && m.ok();
  }

  /// Registers a channel. Channels are frozen once open() finishes (topics() hands out pointers).
  void parse_channel(std::span<const uint8_t> body, uint64_t at, bool frozen) {
    ByteCursor c(body);
    const uint16_t id = c.u16();
    ChannelRec ch;
    ch.schema_id = c.u16();
    ch.topic = c.string();
    ch.encoding = c.string();
    std::vector<std::pair<std::string, std::string>> meta;
    if (!parse_string_map(c, meta)) return issue(at, "Channel record too short for its fields");
    if (frozen || channels.count(id) != 0) return;
    for (auto& [k, v] : meta) {
      if (k == mcap::kChannelKeyQos) ch.qos = std::move(v);
      if (k == mcap::kChannelKeyTypeHash) ch.type_hash = std::move(v);
    }
    channels.emplace(id, std::move(ch));
  }

  void parse_metadata(std::span<const uint8_t> body, uint64_t at) {
    ByteCursor c(body);
    McapMetadata m;
    m.name = c.string();
    if (!parse_string_map(c, m.entries)) return issue(at, "Metadata record too short");
    metadata.push_back(std::move(m));
  }

  /// Parses a Message body; false when it is too short.
  static bool parse_message(std::span<const uint8_t> body, uint16_t& channel, MsgRef& ref) {
    if (body.size() < mcap::kMessageHeaderBytes ||
        body.size() - mcap::kMessageHeaderBytes > std::numeric_limits<uint32_t>::max()) {
      return false;
    }
    ByteCursor c(body);
    channel = c.u16();
    c.skip(4);  // sequence
    ref.log_time = to_ns(c.u64());
    ref.publish_time = to_ns(c.u64());
    ref.data_size = static_cast<uint32_t>(c.remaining());
    return true;
  }

  struct ChunkHeader {
    int64_t start = 0, end = 0;
    uint64_t uncompressed_size = 0;
    uint32_t crc = 0;
    std::string_view compression;
    std::span<const uint8_t> records;
  };

  bool parse_chunk_header(std::span<const uint8_t> body, uint64_t at, ChunkHeader& h) {
    ByteCursor c(body);
    h.start = to_ns(c.u64());
    h.end = to_ns(c.u64());
    h.uncompressed_size = c.u64();
    h.crc = c.u32();
    h.compression = c.string();
    const uint64_t n = c.u64();
    if (!c.ok()) {
      issue(at, "Chunk record too short for its header");
      return false;
    }
    if (n > c.remaining()) {
      issue(at, "Chunk records claim " + std::to_string(n) + " bytes but the record holds " +
                    std::to_string(c.remaining()));
      return false;
    }
    h.records = c.bytes(n);
    return true;
  }

  // ---------------------------------------------------------------- chunk decoding
  std::unique_ptr<Source> take_source() {
    if (spare.empty()) return std::make_unique<Source>();
    auto s = std::move(spare.back());
    spare.pop_back();
    s->refs.clear();
    s->pos = 0;
    s->base = nullptr;
    return s;
  }
  void give_back(std::unique_ptr<Source> s) {
    if (spare.size() < 4) spare.push_back(std::move(s));
  }

  /// Locates, checks and (if needed) decompresses a chunk into `src`; returns its record bytes.
  std::optional<std::span<const uint8_t>> open_chunk(const ChunkRef& ref, Source& src) {
    RecordView rec;
    if (ref.offset >= file.size()) {
      issue(ref.offset, "chunk index points past the end of the file");
      return std::nullopt;
    }
    if (read_record(file, ref.offset, 0, rec, "chunk") != RecordStatus::kOk) return std::nullopt;
    if (rec.opcode != static_cast<uint8_t>(Opcode::kChunk)) {
      issue(ref.offset, "chunk index points at record " + hex_op(rec.opcode) + ", not a Chunk");
      return std::nullopt;
    }
    if (ref.length != 0 && ref.length != rec.body.size() + mcap::kRecordPrefixBytes) {
      issue(ref.offset, "Chunk record length " + std::to_string(rec.body.size() + 9) +
                            " differs from its index (" + std::to_string(ref.length) + ")");
      return std::nullopt;
    }
    ChunkHeader h;
    if (!parse_chunk_header(rec.body, ref.offset, h)) return std::nullopt;
    std::span<const uint8_t> records;
    if (h.compression.empty()) {
      if (h.uncompressed_size != h.records.size()) {
        issue(ref.offset, "uncompressed Chunk declares " + std::to_string(h.uncompressed_size) +
                              " bytes but holds " + std::to_string(h.records.size()));
        return std::nullopt;
      }
      records = h.records;
    } else {
      if (h.uncompressed_size > options.max_chunk_bytes) {
        issue(ref.offset, "Chunk claims " + std::to_string(h.uncompressed_size) +
                              " uncompressed bytes, above the limit of " +
                              std::to_string(options.max_chunk_bytes));
        return std::nullopt;
      }
      const std::string precheck =
          decompressor.check_declared_size(h.compression, h.records, h.uncompressed_size);
      if (!precheck.empty()) {
        issue(ref.offset, "Chunk rejected: " + precheck);
        return std::nullopt;
      }
      if (src.capacity < h.uncompressed_size) {
        // Not value-initialised: pages are only committed as the decoder writes them.
        src.buffer.reset(new uint8_t[h.uncompressed_size]);
        src.capacity = h.uncompressed_size;
      }
      const std::span<uint8_t> out(src.buffer.get(), h.uncompressed_size);
      const std::string problem = decompressor.decompress(h.compression, h.records, out);
      if (!problem.empty()) {
        issue(ref.offset, "Chunk decompression failed: " + problem);
        return std::nullopt;
      }
      records = out;
    }
    if (options.verify_crcs && h.crc != 0 && mcap::crc32_update(0, records) != h.crc) {
      issue(ref.offset, "Chunk CRC mismatch: chunk skipped");
      return std::nullopt;
    }
    return records;
  }

  /// Walks the records inside a chunk: calls on_message(channel, ref, record_offset) and, when
  /// not frozen, registers Schema/Channel records found inside.
  template <typename OnMessage>
  void walk_chunk(std::span<const uint8_t> records, uint64_t chunk_offset, bool frozen,
                  OnMessage&& on_message) {
    uint64_t pos = 0;
    RecordView rec;
    bool reported_unknown = false;
    while (true) {
      const RecordStatus st = read_record(records, pos, chunk_offset, rec, "inside chunk");
      if (st != RecordStatus::kOk) break;
      pos = rec.offset + mcap::kRecordPrefixBytes + rec.body.size();
      switch (static_cast<Opcode>(rec.opcode)) {
        case Opcode::kMessage: {
          uint16_t channel = 0;
          MsgRef ref;
          if (!parse_message(rec.body, channel, ref)) {
            issue(chunk_offset, "Message record too short inside chunk (inner offset " +
                                    std::to_string(rec.offset) + ")");
            break;
          }
          ref.data_offset = rec.offset + mcap::kRecordPrefixBytes + mcap::kMessageHeaderBytes;
          ref.order = rec.offset;
          if (!on_message(channel, ref) && !reported_unknown) {
            reported_unknown = true;
            issue(chunk_offset, "message on unknown channel " + std::to_string(channel) +
                                    " inside chunk skipped");
          }
          break;
        }
        case Opcode::kSchema:
          if (!frozen) parse_schema(rec.body, chunk_offset);
          break;
        case Opcode::kChannel:
          parse_channel(rec.body, chunk_offset, frozen);
          break;
        default:
          break;  // other records inside chunks are not meaningful to us: skip
      }
    }
  }

  // ---------------------------------------------------------------- open: summary path
  /// Reads Footer + summary. True when the chunk indexes can drive reading.
  bool read_summary() {
    const uint64_t size = file.size();
    if (size < mcap::kMagic.size() * 2 + mcap::kFooterTailBytes - mcap::kMagic.size()) {
      return false;
    }
    const uint8_t* tail = file.data() + size - mcap::kMagic.size();
    if (std::memcmp(tail, mcap::kMagic.data(), mcap::kMagic.size()) != 0) {
      issue(size, "no trailing magic: file truncated or not closed; scanning linearly");
      return false;
    }
    const uint64_t footer_at = size - mcap::kFooterTailBytes;
    ByteCursor f(file.data() + footer_at, mcap::kFooterTailBytes);
    const uint8_t fop = f.u8();
    const uint64_t flen = f.u64();
    const uint64_t summary_start = f.u64();
    const uint64_t summary_offset_start = f.u64();
    const uint32_t summary_crc = f.u32();
    if (fop != static_cast<uint8_t>(Opcode::kFooter) || flen != mcap::kFooterBodyBytes) {
      issue(footer_at, "Footer record malformed; scanning linearly");
      return false;
    }
    if (summary_start == 0) return false;  // a valid file without summary
    if (summary_start < mcap::kMagic.size() || summary_start > footer_at ||
        (summary_offset_start != 0 &&
         (summary_offset_start < summary_start || summary_offset_start > footer_at))) {
      issue(footer_at, "Footer summary offsets out of range; scanning linearly");
      return false;
    }
    if (options.verify_crcs && summary_crc != 0) {
      const uint64_t covered = footer_at + mcap::kRecordPrefixBytes + 16 - summary_start;
      if (mcap::crc32_update(0, file.subspan(summary_start, covered)) != summary_crc) {
        issue(summary_start, "summary CRC mismatch; scanning linearly");
        return false;
      }
    }
    const uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer_at;
    const auto summary = file.subspan(summary_start, summary_end - summary_start);
    std::vector<ChunkRef> found;
    std::vector<std::pair<uint64_t, uint64_t>> metadata_at;
    uint64_t pos = 0;
    RecordView rec;
    while (true) {
      const RecordStatus st = read_record(summary, pos, summary_start, rec, "summary");
      if (st == RecordStatus::kEnd) break;
      if (st == RecordStatus::kDamaged) return false;
      pos = rec.offset + mcap::kRecordPrefixBytes + rec.body.size();
      const uint64_t at = summary_start + rec.offset;
      switch (static_cast<Opcode>(rec.opcode)) {
        case Opcode::kSchema:
          parse_schema(rec.body, at);
          break;
        case Opcode::kChannel:
          parse_channel(rec.body, at, false);
          break;
        case Opcode::kStatistics:
          parse_statistics(rec.body, at);
          break;
        case Opcode::kChunkIndex: {
          ChunkRef c;
          if (parse_chunk_index(rec.body, at, summary_start, c)) found.push_back(std::move(c));
          break;
        }
        case Opcode::kMetadataIndex: {
          ByteCursor c(rec.body);
          const uint64_t off = c.u64();
          const uint64_t len = c.u64();
          if (c.ok()) metadata_at.emplace_back(off, len);
          break;
        }
        default:
          break;
      }
    }
    for (const auto& [off, len] : metadata_at) {
      RecordView m;
      if (off >= summary_start || len < mcap::kRecordPrefixBytes ||
          read_record(file.first(summary_start), off, 0, m, "metadata") != RecordStatus::kOk ||
          m.opcode != static_cast<uint8_t>(Opcode::kMetadata) ||
          m.body.size() + mcap::kRecordPrefixBytes != len) {
        issue(off, "MetadataIndex points at no Metadata record");
        continue;
      }
      parse_metadata(m.body, off);
    }
    if (found.empty()) return false;  // unchunked (or index-less): the linear scan finds messages
    chunks = std::move(found);
    return true;
  }

  void parse_statistics(std::span<const uint8_t> body, uint64_t at) {
    ByteCursor c(body);
    const uint64_t message_count = c.u64();
    c.skip(2 + 4 + 4 + 4 + 4);
    const int64_t start = to_ns(c.u64());
    const int64_t end = to_ns(c.u64());
    ByteCursor m(c.bytes32());
    std::unordered_map<uint16_t, uint64_t> per_channel;
    while (c.ok() && m.ok() && m.remaining() > 0) {
      const uint16_t id = m.u16();
      const uint64_t n = m.u64();
      if (m.ok()) per_channel[id] = n;
    }
    if (!c.ok() || !m.ok()) return issue(at, "Statistics record malformed; counting instead");
    have_statistics = true;
    counts = std::move(per_channel);
    if (message_count > 0) {
      start_time = start;
      end_time = end;
    }
  }

  bool parse_chunk_index(std::span<const uint8_t> body, uint64_t at, uint64_t data_end,
                         ChunkRef& out) {
    ByteCursor c(body);
    out.start = to_ns(c.u64());
    out.end = to_ns(c.u64());
    out.offset = c.u64();
    out.length = c.u64();
    ByteCursor m(c.bytes32());
    while (c.ok() && m.ok() && m.remaining() > 0) {
      const uint16_t id = m.u16();
      const uint64_t index_at = m.u64();
      if (m.ok()) {
        out.channels.push_back(id);
        out.index_offsets.push_back(index_at);
      }
    }
    c.skip(8);  // message_index_length: not needed, the map locates each MessageIndex
    if (!c.ok() || !m.ok()) {
      issue(at, "ChunkIndex record malformed");
      return false;
    }
    if (out.offset < mcap::kMagic.size() || out.offset >= data_end ||
        out.length > data_end - out.offset) {
      issue(at, "ChunkIndex points outside the data section (offset " + std::to_string(out.offset) +
                    ", length " + std::to_string(out.length) + ")");
      return false;
    }
    // With MessageIndex records the map lists every channel; without them it is empty and the
    // chunk is decoded at open to learn its channels (an empty map says nothing).
    out.channels_known = !out.channels.empty();
    return true;
  }

  // ---------------------------------------------------------------- open: linear scan
  void linear_scan() {
    uint64_t pos = mcap::kMagic.size();
    RecordView rec;
    bool saw_data_end = false;
    ChunkRef* last_chunk = nullptr;
    while (true) {
      const RecordStatus st = read_record(file, pos, 0, rec, "data section");
      if (st == RecordStatus::kEnd) break;
      if (st == RecordStatus::kDamaged) break;
      pos = rec.offset + mcap::kRecordPrefixBytes + rec.body.size();
      const uint64_t at = rec.offset;
      const auto opcode = static_cast<Opcode>(rec.opcode);
      if (opcode != Opcode::kMessageIndex) last_chunk = nullptr;
      if (opcode == Opcode::kDataEnd || opcode == Opcode::kFooter) {
        saw_data_end = true;
        if (opcode == Opcode::kDataEnd) check_data_crc(rec, at);
        break;
      }
      switch (opcode) {
        case Opcode::kHeader:
          break;  // read by open()
        case Opcode::kSchema:
          parse_schema(rec.body, at);
          break;
        case Opcode::kChannel:
          parse_channel(rec.body, at, false);
          break;
        case Opcode::kMessage: {
          uint16_t channel = 0;
          MsgRef ref;
          if (!parse_message(rec.body, channel, ref)) {
            issue(at, "Message record too short");
            break;
          }
          ref.data_offset = at + mcap::kRecordPrefixBytes + mcap::kMessageHeaderBytes;
          ref.order = at;
          ref.topic = channel;  // channel id for now; mapped to a topic after open
          loose.push_back(ref);
          break;
        }
        case Opcode::kChunk: {
          ChunkHeader h;
          if (!parse_chunk_header(rec.body, at, h)) break;
          ChunkRef c;
          c.offset = at;
          c.length = rec.body.size() + mcap::kRecordPrefixBytes;
          c.start = h.start;
          c.end = h.end;
          chunks.push_back(std::move(c));
          last_chunk = &chunks.back();
          break;
        }
        case Opcode::kMessageIndex: {
          ByteCursor c(rec.body);
          const uint16_t id = c.u16();
          const uint32_t n = c.u32();
          if (!c.ok() || n % mcap::kMessageIndexEntryBytes != 0 || n > c.remaining()) {
            issue(at, "MessageIndex record malformed");
            break;
          }
          if (last_chunk != nullptr) {
            last_chunk->channels_known = true;
            last_chunk->channels.push_back(id);
            last_chunk->index_counts.emplace_back(id, n / mcap::kMessageIndexEntryBytes);
          }
          break;
        }
        case Opcode::kMetadata:
          parse_metadata(rec.body, at);
          break;
        default:
          break;  // unknown opcodes and index records in the data section are skipped (spec)
      }
    }
    if (!saw_data_end) {
      issue(pos, "data section ends without a DataEnd record (truncated file?)");
    }
  }

  void check_data_crc(const RecordView& rec, uint64_t at) {
    ByteCursor c(rec.body);
    const uint32_t crc = c.u32();
    if (!options.verify_crcs || !c.ok() || crc == 0) return;
    if (mcap::crc32_update(0, file.first(at)) != crc) issue(at, "data section CRC mismatch");
  }

  /// Makes a chunk's channel list and counts known by decoding it (files without indexes).
  void decode_for_counts(ChunkRef& c) {
    auto src = take_source();
    const auto records = open_chunk(c, *src);
    c.channels_known = true;
    c.channels.clear();
    c.index_counts.clear();
    if (records) {
      std::unordered_map<uint16_t, uint64_t> per;
      walk_chunk(*records, c.offset, false, [&](uint16_t channel, const MsgRef&) {
        ++per[channel];
        return true;
      });
      for (const auto& [id, n] : per) {
        c.channels.push_back(id);
        c.index_counts.emplace_back(id, n);
      }
    }
    give_back(std::move(src));
  }

  /// Counts MessageIndex entries for one chunk from the offsets its ChunkIndex lists.
  bool count_from_message_indexes(ChunkRef& c) {
    const std::vector<uint64_t>& offsets = c.index_offsets;
    if (offsets.size() != c.channels.size()) return false;
    for (size_t i = 0; i < offsets.size(); ++i) {
      RecordView rec;
      if (offsets[i] >= file.size() ||
          read_record(file, offsets[i], 0, rec, "message index") != RecordStatus::kOk ||
          rec.opcode != static_cast<uint8_t>(Opcode::kMessageIndex) || rec.body.size() < 6) {
        return false;
      }
      ByteCursor m(rec.body);
      m.skip(2);
      c.index_counts.emplace_back(c.channels[i], m.u32() / mcap::kMessageIndexEntryBytes);
    }
    return true;
  }

  // ---------------------------------------------------------------- open: assembly
  void open_all() {
    const uint64_t size = file.size();
    const size_t magic_n = std::min<size_t>(size, mcap::kMagic.size());
    if (magic_n > 0 && std::memcmp(file.data(), mcap::kMagic.data(), magic_n) != 0) {
      throw BagError("mcap: '" + name + "' is not an MCAP file (bad magic)");
    }
    if (size < mcap::kMagic.size()) {
      issue(0, "file truncated inside the magic (" + std::to_string(size) + " bytes)");
      return;
    }
    RecordView header;
    const RecordStatus hs = read_record(file, mcap::kMagic.size(), 0, header, "header");
    if (hs == RecordStatus::kEnd) {
      issue(size, "file ends after the magic, without a Header record");
    } else if (hs == RecordStatus::kOk && header.opcode != static_cast<uint8_t>(Opcode::kHeader)) {
      issue(8, "first record is " + hex_op(header.opcode) + ", not a Header");
    } else if (hs == RecordStatus::kOk) {
      ByteCursor c(header.body);
      profile = c.string();
      library = c.string();
      if (!c.ok()) issue(8, "Header record too short");
    }
    // Index offsets are only meaningful if we keep this summary: remember what it set.
    indexed = options.use_summary && read_summary();
    if (!indexed) {
      chunks.clear();
      const size_t metadata_from_summary = metadata.size();
      linear_scan();
      if (metadata_from_summary > 0) {
        // The summary's MetadataIndex and the scan found the same records: keep the scan's.
        metadata.erase(metadata.begin(), metadata.begin() + metadata_from_summary);
      }
    }
    // Chunks whose channels (and so counts / filter decisions) are unknown get decoded once.
    for (ChunkRef& c : chunks) {
      bool all_known = c.channels_known;
      for (uint16_t id : c.channels) all_known = all_known && channels.count(id) != 0;
      if (!all_known) decode_for_counts(c);
    }
    build_topics();
    if (!have_statistics) compute_counts();
    for (TopicInfo& t : topics) t.message_count = 0;
    for (const auto& [id, n] : counts) {
      if (channel_topic[id] >= 0) topics[channel_topic[id]].message_count += n;
    }
    // Loose messages: map channel ids to topics, drop unknown channels, sort by time.
    size_t kept = 0;
    bool reported = false;
    for (MsgRef& r : loose) {
      const int32_t t = channel_topic[static_cast<uint16_t>(r.topic)];
      if (t < 0) {
        if (!reported) issue(r.order, "message on unknown channel " + std::to_string(r.topic));
        reported = true;
        continue;
      }
      r.topic = t;
      loose[kept++] = r;
    }
    loose.resize(kept);
    sort_refs(loose);
    std::stable_sort(chunks.begin(), chunks.end(), [](const ChunkRef& a, const ChunkRef& b) {
      return a.start != b.start ? a.start < b.start : a.offset < b.offset;
    });
    if (!have_statistics || (start_time == 0 && end_time == 0)) compute_time_bounds();
    topic_enabled.assign(topics.size(), 1);
    rewind();
  }

  void compute_counts() {
    counts.clear();
    for (ChunkRef& c : chunks) {
      if (c.index_counts.empty() && c.channels_known && !c.channels.empty()) {
        // Indexed path: ChunkIndex lists MessageIndex offsets; read them for counts.
        if (!count_from_message_indexes(c)) {
          c.index_counts.clear();
          decode_for_counts(c);
        }
      }
      for (const auto& [id, n] : c.index_counts) counts[id] += n;
    }
    for (const MsgRef& r : loose) ++counts[static_cast<uint16_t>(r.topic)];
  }

  void compute_time_bounds() {
    int64_t lo = kNoTime, hi = std::numeric_limits<int64_t>::min();
    for (const ChunkRef& c : chunks) {
      lo = std::min(lo, c.start);
      hi = std::max(hi, c.end);
    }
    if (!loose.empty()) {
      lo = std::min(lo, loose.front().log_time);
      for (const MsgRef& r : loose) hi = std::max(hi, r.log_time);
    }
    start_time = lo == kNoTime ? 0 : lo;
    end_time = lo == kNoTime ? 0 : hi;
  }

  void build_topics() {
    std::vector<uint16_t> ids;
    ids.reserve(channels.size());
    for (const auto& [id, ch] : channels) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    topics.reserve(ids.size());
    for (uint16_t id : ids) {
      const ChannelRec& ch = channels.at(id);
      TopicInfo t;
      t.name = ch.topic;
      if (ch.schema_id != 0) {
        const auto s = schemas.find(ch.schema_id);
        if (s != schemas.end()) {
          t.type = s->second.name;
        } else {
          issue(0,
                "channel " + std::to_string(id) + " refers to missing schema " +
                    std::to_string(ch.schema_id),
                ch.topic);
        }
      }
      t.serialization_format = ch.encoding;
      t.offered_qos_profiles = ch.qos;
      t.type_description_hash = ch.type_hash;
      channel_topic[id] = static_cast<int32_t>(topics.size());
      topics.push_back(std::move(t));
    }
  }

  static void sort_refs(std::vector<MsgRef>& refs) {
    const auto less = [](const MsgRef& a, const MsgRef& b) { return a.log_time < b.log_time; };
    if (!std::is_sorted(refs.begin(), refs.end(), less)) {
      std::stable_sort(refs.begin(), refs.end(), less);
    }
  }

  // ---------------------------------------------------------------- iteration
  void rewind() {
    for (auto& s : active) give_back(std::move(s));
    active.clear();
    next_chunk = 0;
    loose_pos = static_cast<size_t>(
        std::lower_bound(loose.begin(), loose.end(), seek_time,
                         [](const MsgRef& r, int64_t t) { return r.log_time < t; }) -
        loose.begin());
  }

  bool chunk_wanted(const ChunkRef& c) const {
    if (c.end < seek_time) return false;
    if (!c.channels_known) return true;
    for (uint16_t id : c.channels) {
      const int32_t t = channel_topic[id];
      if (t >= 0 && topic_enabled[t] != 0) return true;
    }
    return false;
  }

  void load_chunk(const ChunkRef& c) {
    auto src = take_source();
    const auto records = open_chunk(c, *src);
    if (!records) return give_back(std::move(src));
    src->base = records->data();
    walk_chunk(*records, c.offset, true, [&](uint16_t channel, MsgRef ref) {
      const int32_t t = channel_topic[channel];
      if (t < 0) return false;
      if (topic_enabled[t] == 0 || ref.log_time < seek_time) return true;
      ref.topic = t;
      ref.order = c.offset;
      src->refs.push_back(ref);
      return true;
    });
    if (src->refs.empty()) return give_back(std::move(src));
    sort_refs(src->refs);
    active.push_back(std::move(src));
  }

  /// True when loading another chunk would exceed max_active_bytes (reported once).
  bool over_budget(int64_t head) {
    if (active.empty()) return false;
    uint64_t held = 0;
    for (const auto& s : active) held += s->capacity;
    if (held < options.max_active_bytes) return false;
    if (!reported_budget) {
      reported_budget = true;
      issue(chunks[next_chunk].offset,
            "chunks overlapping in time exceed " + std::to_string(options.max_active_bytes) +
                " decompressed bytes; log-time order not guaranteed after " + std::to_string(head) +
                " ns");
    }
    return true;
  }

  void skip_disabled_loose() {
    while (loose_pos < loose.size() && topic_enabled[loose[loose_pos].topic] == 0) ++loose_pos;
  }

  bool next(BagMessageView& out) {
    // Sources exhausted by the previous call are released only now (their views were valid
    // until this call).
    for (size_t i = 0; i < active.size();) {
      if (active[i]->pos == active[i]->refs.size()) {
        give_back(std::move(active[i]));
        active.erase(active.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
    skip_disabled_loose();
    while (true) {
      int64_t head = kNoTime;
      for (const auto& s : active) head = std::min(head, s->refs[s->pos].log_time);
      if (loose_pos < loose.size()) head = std::min(head, loose[loose_pos].log_time);
      if (next_chunk < chunks.size() && chunks[next_chunk].start <= head && !over_budget(head)) {
        const ChunkRef& c = chunks[next_chunk++];
        if (chunk_wanted(c)) load_chunk(c);
        continue;
      }
      if (head == kNoTime && active.empty() && loose_pos >= loose.size()) return false;
      // Pick the earliest head; ties go to the earlier file position.
      Source* best = nullptr;
      const MsgRef* best_ref = nullptr;
      for (const auto& s : active) {
        const MsgRef& r = s->refs[s->pos];
        if (best_ref == nullptr || r.log_time < best_ref->log_time ||
            (r.log_time == best_ref->log_time && r.order < best_ref->order)) {
          best = s.get();
          best_ref = &r;
        }
      }
      const uint8_t* base = nullptr;
      if (loose_pos < loose.size()) {
        const MsgRef& r = loose[loose_pos];
        if (best_ref == nullptr || r.log_time < best_ref->log_time ||
            (r.log_time == best_ref->log_time && r.order < best_ref->order)) {
          best = nullptr;
          best_ref = &r;
        }
      }
      if (best != nullptr) {
        base = best->base;
        ++best->pos;
      } else {
        base = file.data();
        ++loose_pos;
      }
      out.topic = &topics[best_ref->topic];
      out.log_time_ns = best_ref->log_time;
      out.publish_time_ns = best_ref->publish_time;
      out.data = {base + best_ref->data_offset, best_ref->data_size};
      return true;
    }
  }
};

McapReader::McapReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
McapReader::~McapReader() = default;

std::unique_ptr<McapReader> McapReader::open(const std::string& path,
                                             const McapReadOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->name = path;
  impl->options = options;
  impl->mapping = std::make_unique<mcap::MappedFile>(path);
  impl->file = impl->mapping->bytes();
  impl->open_all();
  return std::unique_ptr<McapReader>(new McapReader(std::move(impl)));
}

std::unique_ptr<McapReader> McapReader::open_memory(std::span<const uint8_t> bytes,
                                                    const std::string& name,
                                                    const McapReadOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->name = name;
  impl->options = options;
  impl->file = bytes;
  impl->open_all();
  return std::unique_ptr<McapReader>(new McapReader(std::move(impl)));
}

const std::vector<TopicInfo>& McapReader::topics() const {
  return impl_->topics;
}
int64_t McapReader::start_time_ns() const {
  return impl_->start_time;
}
int64_t McapReader::end_time_ns() const {
  return impl_->end_time;
}

std::string McapReader::message_definition(const std::string& type) const {
  for (const auto& [id, s] : impl_->schemas) {
    if (s.name == type) return s.data;
  }
  return {};
}

void McapReader::set_topic_filter(const std::vector<std::string>& topics) {
  Impl& m = *impl_;
  for (size_t i = 0; i < m.topics.size(); ++i) {
    m.topic_enabled[i] =
        topics.empty() || std::find(topics.begin(), topics.end(), m.topics[i].name) != topics.end();
  }
  m.seek_time = std::numeric_limits<int64_t>::min();
  m.rewind();
}

void McapReader::seek(int64_t t_ns) {
  impl_->seek_time = t_ns;
  impl_->rewind();
}

bool McapReader::next(BagMessageView& out) {
  return impl_->next(out);
}
const std::vector<BagIssue>& McapReader::issues() const {
  return impl_->issues;
}
const std::string& McapReader::profile() const {
  return impl_->profile;
}
const std::string& McapReader::library() const {
  return impl_->library;
}
const std::vector<McapMetadata>& McapReader::metadata() const {
  return impl_->metadata;
}
bool McapReader::indexed() const {
  return impl_->indexed;
}
size_t McapReader::chunk_count() const {
  return impl_->chunks.size();
}

}  // namespace frlio::io
