// McapWriter: record encoding, chunking, indexes and the summary section.
#include "io/mcap/mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <vector>

#include "io/mcap/mcap_bytes.hpp"
#include "io/mcap/mcap_compression.hpp"
#include "io/mcap/mcap_crc.hpp"
#include "io/mcap/mcap_format.hpp"

namespace frlio::io {

using mcap::ByteAppender;
using mcap::Opcode;

namespace {

uint8_t op(Opcode o) {
  return static_cast<uint8_t>(o);
}

/// Buffered file output that tracks the offset and CRCs of what it wrote.
class FileSink {
 public:
  explicit FileSink(const std::string& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr) {
      throw BagError("mcap: cannot create '" + path + "': " + std::strerror(errno));
    }
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  }
  ~FileSink() {
    if (file_ != nullptr) std::fclose(file_);
  }
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  void write(std::span<const uint8_t> bytes) {
    if (bytes.empty()) return;
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
      throw BagError("mcap: write to '" + path_ + "' failed at offset " + std::to_string(offset_) +
                     ": " + std::strerror(errno));
    }
    offset_ += bytes.size();
    if (crc_on_) crc_ = mcap::crc32_update(crc_, bytes);
  }
  /// Starts a fresh CRC over everything written from now on.
  void start_crc() {
    crc_on_ = true;
    crc_ = 0;
  }
  [[nodiscard]] uint32_t crc() const { return crc_; }
  [[nodiscard]] uint64_t offset() const { return offset_; }
  void close() {
    if (file_ == nullptr) return;
    const bool flush_ok = std::fflush(file_) == 0;
    const bool close_ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!flush_ok || !close_ok) {
      throw BagError("mcap: closing '" + path_ + "' failed: " + std::strerror(errno));
    }
  }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;
  uint32_t crc_ = 0;
  bool crc_on_ = false;
};

struct ChannelState {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  uint32_t sequence = 0;
  uint64_t message_count = 0;
  /// (log_time, offset in the uncompressed chunk) of this channel's messages in the open chunk.
  std::vector<std::pair<uint64_t, uint64_t>> chunk_index;
};

struct SchemaState {
  uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

struct ChunkIndexEntry {
  uint64_t start = 0, end = 0, offset = 0, length = 0;
  std::vector<std::pair<uint16_t, uint64_t>> message_index_offsets;
  uint64_t message_index_length = 0;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};

struct MetadataIndexEntry {
  uint64_t offset = 0, length = 0;
  std::string name;
};

void append_string_map(ByteAppender& out,
                       const std::vector<std::pair<std::string, std::string>>& entries) {
  const size_t at = out.begin_u32_length();
  for (const auto& [k, v] : entries) {
    out.string(k);
    out.string(v);
  }
  out.end_u32_length(at);
}

}  // namespace

struct McapWriter::Impl {
  McapWriteOptions options;
  std::string path;
  FileSink sink;
  mcap::ChunkCompressor compressor;
  bool open = true;

  std::vector<SchemaState> schemas;
  std::vector<ChannelState> channels;
  std::unordered_map<std::string, size_t> channel_by_topic;
  std::vector<ChunkIndexEntry> chunk_indexes;
  std::vector<MetadataIndexEntry> metadata_indexes;
  McapWriteStats stats;

  std::vector<uint8_t> record;      // scratch for one record outside chunks
  std::vector<uint8_t> chunk;       // uncompressed records of the open chunk
  std::vector<uint8_t> compressed;  // scratch for the compressed chunk
  uint64_t chunk_start = std::numeric_limits<uint64_t>::max();
  uint64_t chunk_end = 0;
  uint64_t chunk_messages = 0;

  Impl(const std::string& p, const McapWriteOptions& o)
      : options(o), path(p), sink(p), compressor(o.compression, o.compression_level) {
    if (options.data_crc) sink.start_crc();
    sink.write(mcap::kMagic);
    record.clear();
    ByteAppender out(record);
    const size_t at = out.begin_record(op(Opcode::kHeader));
    out.string(options.profile);
    out.string(options.library);
    out.end_record(at);
    sink.write(record);
    if (options.chunk_size_bytes > 0) chunk.reserve(options.chunk_size_bytes + (1u << 16));
  }

  [[nodiscard]] bool chunked() const { return options.chunk_size_bytes > 0; }

  void require_open(const char* what) const {
    if (!open) throw BagError(std::string("mcap: ") + what + " after close() on '" + path + "'");
  }

  void write_record_now() { sink.write(record); }

  void write_message(ChannelState& ch, uint64_t log_time, uint64_t publish_time,
                     std::span<const uint8_t> data) {
    std::vector<uint8_t>& target = chunked() ? chunk : record;
    if (!chunked()) record.clear();
    const uint64_t offset_in_chunk = target.size();
    ByteAppender out(target);
    out.u8(op(Opcode::kMessage));
    out.u64(mcap::kMessageHeaderBytes + data.size());
    out.u16(ch.id);
    out.u32(ch.sequence++);
    out.u64(log_time);
    out.u64(publish_time);
    out.raw(data);
    ++ch.message_count;
    if (chunked()) {
      ch.chunk_index.emplace_back(log_time, offset_in_chunk);
      chunk_start = std::min(chunk_start, log_time);
      chunk_end = std::max(chunk_end, log_time);
      ++chunk_messages;
      if (chunk.size() >= options.chunk_size_bytes) flush_chunk();
    } else {
      write_record_now();
    }
  }

  void flush_chunk() {
    if (chunk.empty()) return;
    const uint32_t crc = options.chunk_crc ? mcap::crc32_update(0, chunk) : 0;
    const std::string_view compression = mcap::compression_name(options.compression);
    std::span<const uint8_t> payload = chunk;
    if (options.compression != BagCompression::kNone) {
      compressor.compress(chunk, compressed);
      payload = compressed;
    }
    ChunkIndexEntry entry;
    entry.start = chunk_messages > 0 ? chunk_start : 0;
    entry.end = chunk_messages > 0 ? chunk_end : 0;
    entry.offset = sink.offset();
    entry.compressed_size = payload.size();
    entry.uncompressed_size = chunk.size();

    record.clear();
    ByteAppender out(record);
    out.u8(op(Opcode::kChunk));
    out.u64(8 + 8 + 8 + 4 + 4 + compression.size() + 8 + payload.size());
    out.u64(entry.start);
    out.u64(entry.end);
    out.u64(chunk.size());
    out.u32(crc);
    out.string(compression);
    out.u64(payload.size());
    sink.write(record);  // chunk header; the payload follows without a copy
    sink.write(payload);
    entry.length = sink.offset() - entry.offset;

    const uint64_t index_start = sink.offset();
    if (options.write_message_indexes) {
      for (ChannelState& ch : channels) {  // channels are kept in id order
        if (ch.chunk_index.empty()) continue;
        entry.message_index_offsets.emplace_back(ch.id, sink.offset());
        record.clear();
        ByteAppender idx(record);
        const size_t at = idx.begin_record(op(Opcode::kMessageIndex));
        idx.u16(ch.id);
        idx.u32(static_cast<uint32_t>(ch.chunk_index.size() * mcap::kMessageIndexEntryBytes));
        for (const auto& [t, off] : ch.chunk_index) {
          idx.u64(t);
          idx.u64(off);
        }
        idx.end_record(at);
        sink.write(record);
      }
    }
    for (ChannelState& ch : channels) ch.chunk_index.clear();
    entry.message_index_length = sink.offset() - index_start;
    chunk_indexes.push_back(std::move(entry));
    chunk.clear();
    chunk_start = std::numeric_limits<uint64_t>::max();
    chunk_end = 0;
    chunk_messages = 0;
    ++stats.chunk_count;
  }

  void append_schema(ByteAppender& out, const SchemaState& s) {
    const size_t at = out.begin_record(op(Opcode::kSchema));
    out.u16(s.id);
    out.string(s.name);
    out.string(s.encoding);
    out.string(s.data);
    out.end_record(at);
  }

  void append_channel(ByteAppender& out, const ChannelState& ch, const TopicInfo& topic) {
    const size_t at = out.begin_record(op(Opcode::kChannel));
    out.u16(ch.id);
    out.u16(ch.schema_id);
    out.string(ch.topic);
    out.string(topic.serialization_format);
    std::vector<std::pair<std::string, std::string>> meta;
    meta.emplace_back(mcap::kChannelKeyQos, topic.offered_qos_profiles);
    if (!topic.type_description_hash.empty()) {
      meta.emplace_back(mcap::kChannelKeyTypeHash, topic.type_description_hash);
    }
    append_string_map(out, meta);
    out.end_record(at);
  }

  std::vector<std::vector<uint8_t>> channel_records;  // encoded Channel records, by channel

  void finish() {
    flush_chunk();
    // DataEnd carries the CRC of everything before it.
    record.clear();
    ByteAppender de(record);
    const size_t de_at = de.begin_record(op(Opcode::kDataEnd));
    de.u32(options.data_crc ? sink.crc() : 0);
    de.end_record(de_at);
    sink.write(record);

    uint64_t summary_start = 0;
    uint64_t summary_offset_start = 0;
    if (options.write_summary) {
      summary_start = sink.offset();
      sink.start_crc();
      struct Group {
        Opcode opcode;
        uint64_t start, length;
      };
      std::vector<Group> groups;
      auto group = [&](Opcode opcode, auto&& fill) {
        record.clear();
        ByteAppender out(record);
        fill(out);
        if (record.empty()) return;
        groups.push_back({opcode, sink.offset(), record.size()});
        sink.write(record);
      };
      group(Opcode::kSchema, [&](ByteAppender& out) {
        for (const auto& s : schemas) append_schema(out, s);
      });
      group(Opcode::kChannel, [&](ByteAppender& out) {
        for (const auto& r : channel_records) out.raw(r);
      });
      group(Opcode::kStatistics, [&](ByteAppender& out) {
        const size_t at = out.begin_record(op(Opcode::kStatistics));
        out.u64(stats.message_count);
        out.u16(static_cast<uint16_t>(schemas.size()));
        out.u32(static_cast<uint32_t>(channels.size()));
        out.u32(0);  // attachments
        out.u32(static_cast<uint32_t>(metadata_indexes.size()));
        out.u32(static_cast<uint32_t>(chunk_indexes.size()));
        out.u64(static_cast<uint64_t>(stats.start_time_ns));
        out.u64(static_cast<uint64_t>(stats.end_time_ns));
        const size_t map_at = out.begin_u32_length();
        for (const auto& ch : channels) {
          out.u16(ch.id);
          out.u64(ch.message_count);
        }
        out.end_u32_length(map_at);
        out.end_record(at);
      });
      group(Opcode::kChunkIndex, [&](ByteAppender& out) {
        const std::string_view compression = mcap::compression_name(options.compression);
        for (const auto& c : chunk_indexes) {
          const size_t at = out.begin_record(op(Opcode::kChunkIndex));
          out.u64(c.start);
          out.u64(c.end);
          out.u64(c.offset);
          out.u64(c.length);
          const size_t map_at = out.begin_u32_length();
          for (const auto& [id, off] : c.message_index_offsets) {
            out.u16(id);
            out.u64(off);
          }
          out.end_u32_length(map_at);
          out.u64(c.message_index_length);
          out.string(compression);
          out.u64(c.compressed_size);
          out.u64(c.uncompressed_size);
          out.end_record(at);
        }
      });
      group(Opcode::kMetadataIndex, [&](ByteAppender& out) {
        for (const auto& m : metadata_indexes) {
          const size_t at = out.begin_record(op(Opcode::kMetadataIndex));
          out.u64(m.offset);
          out.u64(m.length);
          out.string(m.name);
          out.end_record(at);
        }
      });
      if (options.write_summary_offsets) {
        summary_offset_start = sink.offset();
        record.clear();
        ByteAppender out(record);
        for (const auto& g : groups) {
          const size_t at = out.begin_record(op(Opcode::kSummaryOffset));
          out.u8(op(g.opcode));
          out.u64(g.start);
          out.u64(g.length);
          out.end_record(at);
        }
        sink.write(record);
      }
    }
    // Footer: the summary CRC covers the summary start up to and including summary_offset_start.
    record.clear();
    ByteAppender ft(record);
    ft.u8(op(Opcode::kFooter));
    ft.u64(mcap::kFooterBodyBytes);
    ft.u64(summary_start);
    ft.u64(summary_offset_start);
    sink.write(record);
    const uint32_t summary_crc = options.write_summary && options.summary_crc ? sink.crc() : 0;
    record.clear();
    ByteAppender tail(record);
    tail.u32(summary_crc);
    tail.raw(mcap::kMagic);
    sink.write(record);
    sink.close();
    stats.bytes_written = sink.offset();
  }
};

McapWriter::McapWriter(const std::string& path, const McapWriteOptions& options)
    : impl_(std::make_unique<Impl>(path, options)) {}

McapWriter::~McapWriter() {
  if (impl_ && impl_->open) {
    try {
      close();
    } catch (const BagError&) {
      // Destructors must not throw; callers wanting the error call close() themselves.
    }
  }
}

void McapWriter::add_topic(const TopicInfo& topic, const std::string& message_definition) {
  Impl& m = *impl_;
  m.require_open("add_topic");
  if (topic.name.empty()) throw BagError("mcap: add_topic with an empty topic name");
  if (topic.type.empty()) throw BagError("mcap: topic '" + topic.name + "' has an empty type");
  if (m.channel_by_topic.count(topic.name) != 0) {
    throw BagError("mcap: topic '" + topic.name + "' declared twice");
  }
  if (m.channels.size() >= std::numeric_limits<uint16_t>::max()) {
    throw BagError("mcap: more than 65535 topics");
  }
  const std::string encoding(topic.serialization_format == "ros1" ? mcap::kSchemaEncodingRos1Msg
                                                                  : mcap::kSchemaEncodingRos2Msg);
  auto it = std::find_if(m.schemas.begin(), m.schemas.end(),
                         [&](const SchemaState& s) { return s.name == topic.type; });
  if (it != m.schemas.end() && (it->data != message_definition || it->encoding != encoding)) {
    throw BagError("mcap: type '" + topic.type + "' declared again with a different definition");
  }
  m.record.clear();
  ByteAppender out(m.record);
  uint16_t schema_id = 0;
  if (it == m.schemas.end()) {
    SchemaState s{static_cast<uint16_t>(m.schemas.size() + 1), topic.type, encoding,
                  message_definition};
    m.append_schema(out, s);
    schema_id = s.id;
    m.schemas.push_back(std::move(s));
  } else {
    schema_id = it->id;
  }
  ChannelState ch;
  ch.id = static_cast<uint16_t>(m.channels.size() + 1);
  ch.schema_id = schema_id;
  ch.topic = topic.name;
  std::vector<uint8_t> channel_record;
  ByteAppender cout(channel_record);
  m.append_channel(cout, ch, topic);
  out.raw(channel_record);
  // Schema and Channel go to the data section right away (before any chunk that uses them).
  m.write_record_now();
  m.channel_records.push_back(std::move(channel_record));
  m.channel_by_topic.emplace(topic.name, m.channels.size());
  m.channels.push_back(std::move(ch));
  m.stats.topic_message_counts.emplace(topic.name, 0);
}

void McapWriter::write(const std::string& topic, int64_t log_time_ns,
                       std::span<const uint8_t> data) {
  write(topic, log_time_ns, log_time_ns, data);
}

void McapWriter::write(const std::string& topic, int64_t log_time_ns, int64_t publish_time_ns,
                       std::span<const uint8_t> data) {
  Impl& m = *impl_;
  m.require_open("write");
  const auto it = m.channel_by_topic.find(topic);
  if (it == m.channel_by_topic.end()) {
    throw BagError("mcap: write to undeclared topic '" + topic + "'");
  }
  if (log_time_ns < 0 || publish_time_ns < 0) {
    throw BagError("mcap: negative timestamp on topic '" + topic + "'");
  }
  ChannelState& ch = m.channels[it->second];
  m.write_message(ch, static_cast<uint64_t>(log_time_ns), static_cast<uint64_t>(publish_time_ns),
                  data);
  McapWriteStats& s = m.stats;
  if (s.message_count == 0) {
    s.start_time_ns = s.end_time_ns = log_time_ns;
  } else {
    s.start_time_ns = std::min(s.start_time_ns, log_time_ns);
    s.end_time_ns = std::max(s.end_time_ns, log_time_ns);
  }
  ++s.message_count;
  ++s.topic_message_counts[topic];
  s.bytes_written = m.sink.offset();
}

void McapWriter::add_metadata(const std::string& name,
                              const std::map<std::string, std::string>& entries) {
  Impl& m = *impl_;
  m.require_open("add_metadata");
  m.record.clear();
  ByteAppender out(m.record);
  const size_t at = out.begin_record(static_cast<uint8_t>(Opcode::kMetadata));
  out.string(name);
  append_string_map(out, {entries.begin(), entries.end()});
  out.end_record(at);
  m.metadata_indexes.push_back({m.sink.offset(), m.record.size(), name});
  m.write_record_now();
}

void McapWriter::close() {
  Impl& m = *impl_;
  if (!m.open) return;
  m.open = false;
  m.finish();
}

const McapWriteStats& McapWriter::stats() const {
  return impl_->stats;
}
const std::string& McapWriter::path() const {
  return impl_->path;
}
bool McapWriter::is_open() const {
  return impl_->open;
}

}  // namespace frlio::io
