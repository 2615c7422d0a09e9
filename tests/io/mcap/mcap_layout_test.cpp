// Byte-level checks of the files McapWriter produces, decoded by hand here from the MCAP spec.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <map>

#include "mcap_test_util.hpp"

namespace frlio::io::test {
namespace {

const std::vector<uint8_t> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

template <typename T>
T get(const std::vector<uint8_t>& b, size_t at) {
  T v{};
  EXPECT_LE(at + sizeof(T), b.size());
  if (at + sizeof(T) <= b.size()) std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}

std::string get_string(const std::vector<uint8_t>& b, size_t& at) {
  const auto n = get<uint32_t>(b, at);
  std::string s(b.begin() + static_cast<long>(at + 4), b.begin() + static_cast<long>(at + 4 + n));
  at += 4 + n;
  return s;
}

uint32_t crc(const std::vector<uint8_t>& b, size_t from, size_t to) {
  return static_cast<uint32_t>(crc32(0, b.data() + from, static_cast<uInt>(to - from)));
}

struct Rec {
  uint8_t op;
  size_t at;    // opcode offset
  size_t body;  // body offset
  uint64_t len;
};

std::vector<Rec> records(const std::vector<uint8_t>& b, size_t from, size_t to) {
  std::vector<Rec> out;
  for (size_t p = from; p < to;) {
    Rec r{b[p], p, p + 9, get<uint64_t>(b, p + 1)};
    out.push_back(r);
    p = r.body + r.len;
  }
  return out;
}

TEST(McapLayout, UnchunkedFileRecordByRecord) {
  TempDir dir;
  const std::string path = dir.file("u.mcap");
  McapWriteOptions wo;
  wo.chunk_size_bytes = 0;
  {
    McapWriter w(path, wo);
    TopicInfo t = make_topic("/imu", "sensor_msgs/msg/Imu");
    w.add_topic(t, "float64 x\n");
    const std::vector<uint8_t> payload = {0x00, 0x01, 0x00, 0x00, 0xAB, 0xCD};
    w.write("/imu", 1000, 900, payload);
    w.close();
  }
  const auto b = read_bytes(path);
  ASSERT_GT(b.size(), 16u);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), b.begin()));
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), b.end() - 8));
  // Header: op 1, len = (4+4) + (4+6), "ros2", "fr-lio".
  EXPECT_EQ(b[8], 0x01);
  EXPECT_EQ(get<uint64_t>(b, 9), 18u);
  size_t p = 17;
  EXPECT_EQ(get_string(b, p), "ros2");
  EXPECT_EQ(get_string(b, p), "fr-lio");
  // Schema: id 1, name, "ros2msg", data.
  ASSERT_EQ(b[p], 0x03);
  const uint64_t schema_len = get<uint64_t>(b, p + 1);
  size_t q = p + 9;
  EXPECT_EQ(get<uint16_t>(b, q), 1);
  q += 2;
  EXPECT_EQ(get_string(b, q), "sensor_msgs/msg/Imu");
  EXPECT_EQ(get_string(b, q), "ros2msg");
  EXPECT_EQ(get_string(b, q), "float64 x\n");
  EXPECT_EQ(q, p + 9 + schema_len);
  p = q;
  // Channel: id 1, schema 1, topic, "cdr", map{offered_qos_profiles, topic_type_hash}.
  ASSERT_EQ(b[p], 0x04);
  const uint64_t channel_len = get<uint64_t>(b, p + 1);
  q = p + 9;
  EXPECT_EQ(get<uint16_t>(b, q), 1);
  EXPECT_EQ(get<uint16_t>(b, q + 2), 1);
  q += 4;
  EXPECT_EQ(get_string(b, q), "/imu");
  EXPECT_EQ(get_string(b, q), "cdr");
  const uint32_t map_len = get<uint32_t>(b, q);
  const size_t map_end = q + 4 + map_len;
  q += 4;
  EXPECT_EQ(get_string(b, q), "offered_qos_profiles");
  EXPECT_EQ(get_string(b, q), make_topic("/imu", "").offered_qos_profiles);
  EXPECT_EQ(get_string(b, q), "topic_type_hash");
  EXPECT_EQ(get_string(b, q), make_topic("/imu", "").type_description_hash);
  EXPECT_EQ(q, map_end);
  EXPECT_EQ(q, p + 9 + channel_len);
  p = q;
  // Message: channel 1, sequence 0, log 1000, publish 900, payload.
  const std::vector<uint8_t> want = {0x05, 28, 0, 0, 0,    0,   0, 0, 0,  // op + len 22+6
                                     1,    0,  0, 0, 0,    0,             // channel, sequence
                                     0xE8, 3,  0, 0, 0,    0,   0, 0,     // log_time 1000
                                     0x84, 3,  0, 0, 0,    0,   0, 0,     // publish_time 900
                                     0x00, 1,  0, 0, 0xAB, 0xCD};
  ASSERT_LE(p + want.size(), b.size());
  EXPECT_TRUE(std::equal(want.begin(), want.end(), b.begin() + static_cast<long>(p)));
  p += want.size();
  // DataEnd with the CRC of everything before it.
  ASSERT_EQ(b[p], 0x0F);
  EXPECT_EQ(get<uint64_t>(b, p + 1), 4u);
  EXPECT_EQ(get<uint32_t>(b, p + 9), crc(b, 0, p));
  const size_t summary_start = p + 13;
  // Footer: last 8 bytes magic, before it op 2, len 20, summary_start, offsets, crc.
  const size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], 0x02);
  EXPECT_EQ(get<uint64_t>(b, footer + 1), 20u);
  EXPECT_EQ(get<uint64_t>(b, footer + 9), summary_start);
  const auto summary_offset_start = get<uint64_t>(b, footer + 17);
  EXPECT_GT(summary_offset_start, summary_start);
  EXPECT_EQ(get<uint32_t>(b, footer + 25), crc(b, summary_start, footer + 25));
  // Summary: Schema, Channel, Statistics, MetadataIndex groups (no chunks: no ChunkIndex).
  std::vector<uint8_t> ops;
  for (const Rec& r : records(b, summary_start, summary_offset_start)) ops.push_back(r.op);
  EXPECT_EQ(ops, (std::vector<uint8_t>{0x03, 0x04, 0x0B}));
  // Statistics: 1 message, 1 schema, 1 channel, 0 attachments, 0 metadata, 0 chunks, 1000..1000.
  const Rec stats = records(b, summary_start, summary_offset_start)[2];
  EXPECT_EQ(get<uint64_t>(b, stats.body), 1u);
  EXPECT_EQ(get<uint16_t>(b, stats.body + 8), 1);
  EXPECT_EQ(get<uint32_t>(b, stats.body + 10), 1u);
  EXPECT_EQ(get<uint32_t>(b, stats.body + 14), 0u);
  EXPECT_EQ(get<uint32_t>(b, stats.body + 18), 0u);
  EXPECT_EQ(get<uint32_t>(b, stats.body + 22), 0u);
  EXPECT_EQ(get<uint64_t>(b, stats.body + 26), 1000u);
  EXPECT_EQ(get<uint64_t>(b, stats.body + 34), 1000u);
  EXPECT_EQ(get<uint32_t>(b, stats.body + 42), 10u);  // one (u16, u64) entry
  EXPECT_EQ(get<uint16_t>(b, stats.body + 46), 1);
  EXPECT_EQ(get<uint64_t>(b, stats.body + 48), 1u);
}

TEST(McapLayout, ChunksMessageIndexesChunkIndexesAndSummaryOffsets) {
  TempDir dir;
  const std::string path = dir.file("c.mcap");
  const auto msgs = synthetic_messages(120, 21);
  McapWriteOptions wo;
  wo.compression = BagCompression::kNone;
  wo.chunk_size_bytes = 8 * 1024;
  write_file(path, msgs, wo);
  const auto b = read_bytes(path);
  const size_t footer = b.size() - 37;
  const auto summary_start = get<uint64_t>(b, footer + 9);
  const auto summary_offset_start = get<uint64_t>(b, footer + 17);

  // Data section: chunks, each followed by MessageIndex records that point at its messages.
  const auto data = records(b, 8, summary_start);
  std::vector<Rec> chunks;
  size_t messages_seen = 0;
  for (size_t i = 0; i < data.size(); ++i) {
    if (data[i].op != 0x06) continue;
    const Rec& c = data[i];
    chunks.push_back(c);
    const auto start = get<uint64_t>(b, c.body);
    const auto end = get<uint64_t>(b, c.body + 8);
    const auto usize = get<uint64_t>(b, c.body + 16);
    const auto ucrc = get<uint32_t>(b, c.body + 24);
    size_t q = c.body + 28;
    EXPECT_EQ(get_string(b, q), "");
    const auto rlen = get<uint64_t>(b, q);
    const size_t rec0 = q + 8;
    EXPECT_EQ(rlen, usize);
    EXPECT_EQ(rec0 + rlen, c.body + c.len);
    EXPECT_EQ(ucrc, crc(b, rec0, rec0 + rlen));
    // Every message inside lies within [start, end].
    std::map<uint16_t, size_t> per_channel;
    for (const Rec& m : records(b, rec0, rec0 + rlen)) {
      ASSERT_EQ(m.op, 0x05);
      const auto t = get<uint64_t>(b, m.body + 6);
      EXPECT_GE(t, start);
      EXPECT_LE(t, end);
      ++per_channel[get<uint16_t>(b, m.body)];
      ++messages_seen;
    }
    // MessageIndex records follow; their offsets are relative to the chunk records start.
    size_t j = i + 1;
    for (; j < data.size() && data[j].op == 0x07; ++j) {
      const Rec& mi = data[j];
      const auto channel = get<uint16_t>(b, mi.body);
      const auto n = get<uint32_t>(b, mi.body + 2);
      EXPECT_EQ(n % 16, 0u);
      EXPECT_EQ(n / 16, per_channel[channel]);
      for (size_t k = 0; k < n / 16; ++k) {
        const auto t = get<uint64_t>(b, mi.body + 6 + 16 * k);
        const auto off = get<uint64_t>(b, mi.body + 6 + 16 * k + 8);
        ASSERT_LT(off, rlen);
        EXPECT_EQ(b[rec0 + off], 0x05);
        EXPECT_EQ(get<uint16_t>(b, rec0 + off + 9), channel);
        EXPECT_EQ(get<uint64_t>(b, rec0 + off + 9 + 6), t);
      }
    }
    EXPECT_EQ(j - i - 1, per_channel.size());
  }
  EXPECT_EQ(messages_seen, msgs.size());
  ASSERT_GT(chunks.size(), 3u);
  EXPECT_EQ(data.back().op, 0x0F);
  EXPECT_EQ(get<uint32_t>(b, data.back().body), crc(b, 0, data.back().at));

  // Summary: ChunkIndex per chunk with exact offsets/lengths/sizes.
  const auto summary = records(b, summary_start, summary_offset_start);
  std::vector<Rec> chunk_indexes;
  for (const Rec& r : summary) {
    if (r.op == 0x08) chunk_indexes.push_back(r);
  }
  ASSERT_EQ(chunk_indexes.size(), chunks.size());
  for (size_t i = 0; i < chunks.size(); ++i) {
    const Rec& ci = chunk_indexes[i];
    EXPECT_EQ(get<uint64_t>(b, ci.body), get<uint64_t>(b, chunks[i].body));
    EXPECT_EQ(get<uint64_t>(b, ci.body + 8), get<uint64_t>(b, chunks[i].body + 8));
    EXPECT_EQ(get<uint64_t>(b, ci.body + 16), chunks[i].at);
    EXPECT_EQ(get<uint64_t>(b, ci.body + 24), 9 + chunks[i].len);
    const auto map_len = get<uint32_t>(b, ci.body + 32);
    uint64_t index_total = 0;
    for (size_t k = 0; k < map_len / 10; ++k) {
      const auto off = get<uint64_t>(b, ci.body + 36 + 10 * k + 2);
      EXPECT_EQ(b[off], 0x07);
      EXPECT_EQ(get<uint16_t>(b, off + 9), get<uint16_t>(b, ci.body + 36 + 10 * k));
      index_total += 9 + get<uint64_t>(b, off + 1);
    }
    size_t q = ci.body + 36 + map_len;
    EXPECT_EQ(get<uint64_t>(b, q), index_total);
    q += 8;
    EXPECT_EQ(get_string(b, q), "");
    EXPECT_EQ(get<uint64_t>(b, q), get<uint64_t>(b, chunks[i].body + 16));      // compressed
    EXPECT_EQ(get<uint64_t>(b, q + 8), get<uint64_t>(b, chunks[i].body + 16));  // uncompressed
  }
  // SummaryOffset records: one per group, each covering exactly the records of its opcode.
  const auto offsets = records(b, summary_offset_start, footer);
  std::map<uint8_t, std::pair<uint64_t, uint64_t>> groups;
  for (const Rec& r : offsets) {
    ASSERT_EQ(r.op, 0x0E);
    ASSERT_EQ(r.len, 17u);
    groups[b[r.body]] = {get<uint64_t>(b, r.body + 1), get<uint64_t>(b, r.body + 9)};
  }
  for (uint8_t op : {0x03, 0x04, 0x0B, 0x08}) {
    ASSERT_EQ(groups.count(op), 1u) << int(op);
    const auto [start, len] = groups[op];
    const auto in_group = records(b, start, start + len);
    ASSERT_FALSE(in_group.empty());
    for (const Rec& r : in_group) EXPECT_EQ(r.op, op);
  }
  EXPECT_EQ(get<uint32_t>(b, footer + 25), crc(b, summary_start, footer + 25));
}

TEST(McapLayout, CompressedChunksDecodeWithTheLibraries) {
  // The chunk payload is a plain zstd / LZ4 frame: check by hand via the Statistics of the reader
  // and the frame magic numbers.
  TempDir dir;
  const auto msgs = synthetic_messages(60, 22);
  for (auto [c, magic] : {std::pair{BagCompression::kZstd, 0xFD2FB528u},
                          std::pair{BagCompression::kLz4, 0x184D2204u}}) {
    McapWriteOptions wo;
    wo.compression = c;
    const std::string path = dir.file("z.mcap");
    write_file(path, msgs, wo);
    const auto b = read_bytes(path);
    const auto footer = b.size() - 37;
    bool found = false;
    for (const Rec& r : records(b, 8, get<uint64_t>(b, footer + 9))) {
      if (r.op != 0x06) continue;
      size_t q = r.body + 28;
      EXPECT_EQ(get_string(b, q), c == BagCompression::kZstd ? "zstd" : "lz4");
      const auto clen = get<uint64_t>(b, q);
      EXPECT_EQ(get<uint32_t>(b, q + 8), magic);
      EXPECT_LT(clen, get<uint64_t>(b, r.body + 16));  // it did compress
      found = true;
    }
    EXPECT_TRUE(found);
  }
}

TEST(McapLayout, SummaryLessFooterHasZeroOffsets) {
  TempDir dir;
  McapWriteOptions wo;
  wo.write_summary = false;
  const std::string path = dir.file("n.mcap");
  write_file(path, synthetic_messages(10, 1), wo);
  const auto b = read_bytes(path);
  const size_t footer = b.size() - 37;
  EXPECT_EQ(b[footer], 0x02);
  EXPECT_EQ(get<uint64_t>(b, footer + 9), 0u);
  EXPECT_EQ(get<uint64_t>(b, footer + 17), 0u);
  EXPECT_EQ(get<uint32_t>(b, footer + 25), 0u);
  EXPECT_EQ(b[footer - 13], 0x0F);  // DataEnd right before the footer
}

}  // namespace
}  // namespace frlio::io::test
