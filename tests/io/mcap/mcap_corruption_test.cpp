// Damaged MCAP input: truncation at every offset, flipped bytes, absurd lengths and sizes,
// unknown opcodes, corrupt summaries. Never a crash; issues name file and offset; what can be
// read is read.
#include <gtest/gtest.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <set>

#include "io/mcap/mcap_bytes.hpp"
#include "io/mcap/mcap_format.hpp"
#include "mcap_test_util.hpp"

namespace frlio::io::test {
namespace {

using mcap::ByteAppender;

std::vector<uint8_t> small_file(const TempDir& dir, BagCompression c, uint64_t chunk,
                                const std::vector<SyntheticMessage>& msgs) {
  McapWriteOptions wo;
  wo.compression = c;
  wo.chunk_size_bytes = chunk;
  const std::string path = dir.file("small.mcap");
  write_file(path, msgs, wo);
  return read_bytes(path);
}

/// Every message read must be one of the originals (same topic, time, payload).
void expect_subset(const std::vector<SyntheticMessage>& got,
                   const std::vector<SyntheticMessage>& all) {
  for (const auto& m : got) {
    ASSERT_TRUE(std::find(all.begin(), all.end(), m) != all.end())
        << m.topic << " " << m.log_time_ns;
  }
}

std::vector<SyntheticMessage> short_messages() {
  auto msgs = synthetic_messages(24, 5);
  for (auto& m : msgs) m.data.resize(std::min<size_t>(m.data.size(), 40));
  return msgs;
}

std::string layout_name(const std::pair<BagCompression, uint64_t>& p) {
  const char* names[] = {"none", "zstd", "lz4"};
  return std::string(names[static_cast<int>(p.first)]) +
         (p.second == 0 ? "_unchunked" : "_chunked");
}

class McapTruncation : public ::testing::TestWithParam<std::pair<BagCompression, uint64_t>> {};

TEST_P(McapTruncation, EveryPrefixOpensWithAnIssueAndYieldsOnlyOriginals) {
  TempDir dir;
  const auto msgs = short_messages();
  const auto full = small_file(dir, GetParam().first, GetParam().second, msgs);
  size_t best_prefix_messages = 0;
  for (size_t len = 0; len < full.size(); ++len) {
    const std::vector<uint8_t> cut(full.begin(), full.begin() + static_cast<long>(len));
    std::unique_ptr<McapReader> r;
    ASSERT_NO_THROW(r = McapReader::open_memory(cut, "cut.mcap")) << "len " << len;
    ASSERT_FALSE(r->issues().empty()) << "no issue for a file cut at " << len;
    EXPECT_EQ(r->issues().front().file, "cut.mcap");
    for (const auto& is : r->issues()) EXPECT_LE(is.offset, len);
    const auto got = read_all(*r);
    expect_subset(got, msgs);
    // Messages come out in time order and, for a plain cut, as a prefix of the original.
    ASSERT_LE(got.size(), msgs.size());
    for (size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(got[i] == msgs[i]) << "len " << len;
    // More file never means fewer messages.
    EXPECT_GE(got.size(), best_prefix_messages) << "len " << len;
    best_prefix_messages = std::max(best_prefix_messages, got.size());
  }
  // The data section is complete well before the end: everything was recovered from prefixes.
  EXPECT_EQ(best_prefix_messages, msgs.size());
}

INSTANTIATE_TEST_SUITE_P(Layouts, McapTruncation,
                         ::testing::Values(std::make_pair(BagCompression::kNone, uint64_t(300)),
                                           std::make_pair(BagCompression::kZstd, uint64_t(300)),
                                           std::make_pair(BagCompression::kLz4, uint64_t(300)),
                                           std::make_pair(BagCompression::kNone, uint64_t(0))),
                         [](const auto& info) { return layout_name(info.param); });

TEST(McapCorruption, EveryFlippedByteIsSurvivedAndPayloadFlipsAreReported) {
  TempDir dir;
  const auto msgs = short_messages();
  for (uint64_t chunk : {uint64_t{300}, uint64_t{0}}) {
    const auto full = small_file(dir, BagCompression::kNone, chunk, msgs);
    size_t reported = 0;
    for (size_t i = 0; i < full.size(); ++i) {
      auto bad = full;
      bad[i] ^= 0x5A;
      std::unique_ptr<McapReader> r;
      try {
        r = McapReader::open_memory(bad, "flip.mcap");
      } catch (const BagError&) {
        EXPECT_LT(i, 8u) << "only a damaged magic may refuse the file";
        continue;
      }
      const auto got = read_all(*r);
      ASSERT_LE(got.size(), msgs.size() * 2);
      const bool changed = got != msgs;
      if (changed) {
        // A flip that changes what is returned must be reported (CRCs cover the data).
        EXPECT_FALSE(r->issues().empty()) << "silent change from a flip at " << i;
      }
      reported += r->issues().empty() ? 0 : 1;
    }
    EXPECT_GT(reported, full.size() / 2);
  }
}

/// magic + Header, the start of a hand-built file.
std::vector<uint8_t> file_start() {
  std::vector<uint8_t> b(mcap::kMagic.begin(), mcap::kMagic.end());
  ByteAppender out(b);
  const size_t at = out.begin_record(0x01);
  out.string("ros2");
  out.string("hand");
  out.end_record(at);
  return b;
}

void add_schema_channel(std::vector<uint8_t>& b) {
  ByteAppender out(b);
  size_t at = out.begin_record(0x03);
  out.u16(1);
  out.string("std_msgs/msg/String");
  out.string("ros2msg");
  out.string("string data\n");
  out.end_record(at);
  at = out.begin_record(0x04);
  out.u16(1);
  out.u16(1);
  out.string("/chatter");
  out.string("cdr");
  out.u32(0);
  out.end_record(at);
}

void add_message(std::vector<uint8_t>& b, uint64_t t, uint8_t fill) {
  ByteAppender out(b);
  const size_t at = out.begin_record(0x05);
  out.u16(1);
  out.u32(0);
  out.u64(t);
  out.u64(t);
  for (int i = 0; i < 8; ++i) out.u8(fill);
  out.end_record(at);
}

TEST(McapCorruption, UnknownOpcodesAreSkipped) {
  auto b = file_start();
  add_schema_channel(b);
  add_message(b, 10, 1);
  ByteAppender out(b);
  for (uint8_t op : {uint8_t{0x42}, uint8_t{0x80}, uint8_t{0xFF}}) {
    const size_t at = out.begin_record(op);
    out.raw(std::string_view("future record body"));
    out.end_record(at);
  }
  add_message(b, 20, 2);
  auto r = McapReader::open_memory(b, "unknown.mcap");
  const auto got = read_all(*r);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].log_time_ns, 20);
  EXPECT_EQ(got[1].data, std::vector<uint8_t>(8, 2));
  // The only issue: the file has no DataEnd/Footer (it was built without them).
  ASSERT_EQ(r->issues().size(), 2u);
  EXPECT_NE(r->issues()[0].problem.find("trailing magic"), std::string::npos);
  EXPECT_NE(r->issues()[1].problem.find("DataEnd"), std::string::npos);
}

TEST(McapCorruption, FourGigabyteLengthIsReportedWithItsOffset) {
  auto b = file_start();
  add_schema_channel(b);
  add_message(b, 10, 1);
  const size_t bad_at = b.size();
  ByteAppender out(b);
  out.u8(0x05);
  out.u64(uint64_t{4} << 30);
  out.raw(std::string_view("short"));
  auto r = McapReader::open_memory(b, "huge.mcap");
  EXPECT_EQ(read_all(*r).size(), 1u);
  bool found = false;
  for (const auto& is : r->issues()) {
    if (is.offset == bad_at && is.problem.find("claims 4294967296 bytes") != std::string::npos) {
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

void add_chunk(std::vector<uint8_t>& b, uint64_t declared_uncompressed,
               const std::vector<uint8_t>& payload, std::string_view compression) {
  ByteAppender out(b);
  const size_t at = out.begin_record(0x06);
  out.u64(0);
  out.u64(100);
  out.u64(declared_uncompressed);
  out.u32(0);
  out.string(compression);
  out.u64(payload.size());
  out.raw(payload);
  out.end_record(at);
}

TEST(McapCorruption, HugeUncompressedChunkClaimsAreRejectedWithoutAllocating) {
  // Records of one message, zstd-compressed, inside a chunk claiming 1 TB / 600 MB.
  std::vector<uint8_t> inner;
  add_message(inner, 50, 3);
  std::vector<uint8_t> z(ZSTD_compressBound(inner.size()));
  z.resize(ZSTD_compress(z.data(), z.size(), inner.data(), inner.size(), 1));
  for (uint64_t claim : {uint64_t{1} << 40, uint64_t{600} << 20, uint64_t{inner.size()}}) {
    auto b = file_start();
    add_schema_channel(b);
    const size_t chunk_at = b.size();
    add_chunk(b, claim, z, "zstd");
    add_message(b, 60, 4);
    auto r = McapReader::open_memory(b, "claim.mcap");
    const auto got = read_all(*r);
    if (claim == inner.size()) {
      ASSERT_EQ(got.size(), 2u);
      EXPECT_EQ(got[0].data, std::vector<uint8_t>(8, 3));
      continue;
    }
    ASSERT_EQ(got.size(), 1u);  // the loose message after the bad chunk still reads
    EXPECT_EQ(got[0].log_time_ns, 60);
    bool found = false;
    for (const auto& is : r->issues()) found = found || is.offset == chunk_at;
    EXPECT_TRUE(found) << "claim " << claim;
  }
}

TEST(McapCorruption, CorruptCompressedPayloadAndUnknownCompression) {
  std::vector<uint8_t> inner;
  add_message(inner, 50, 3);
  std::vector<uint8_t> z(ZSTD_compressBound(inner.size()));
  z.resize(ZSTD_compress(z.data(), z.size(), inner.data(), inner.size(), 1));
  auto garbled = z;
  for (size_t i = 6; i < garbled.size(); ++i) garbled[i] ^= 0xA5;
  for (auto [payload, compression] :
       {std::pair{garbled, std::string_view("zstd")}, std::pair{z, std::string_view("brotli")},
        std::pair{z, std::string_view("lz4")}}) {
    auto b = file_start();
    add_schema_channel(b);
    add_chunk(b, inner.size(), payload, compression);
    auto r = McapReader::open_memory(b, "garbled.mcap");
    EXPECT_TRUE(read_all(*r).empty());
    bool found = false;
    for (const auto& is : r->issues()) found = found || is.offset == file_start().size() + 0;
    EXPECT_FALSE(r->issues().empty()) << compression;
  }
}

TEST(McapCorruption, DamagedChunkLengthWithSummaryStillReadsLaterChunks) {
  TempDir dir;
  const auto msgs = synthetic_messages(90, 31);
  const auto full = small_file(dir, BagCompression::kZstd, 2000, msgs);
  auto good = McapReader::open_memory(full, "ok.mcap");
  ASSERT_TRUE(good->indexed());
  ASSERT_GE(good->chunk_count(), 4u);
  // Find the second Chunk record in the data section and break its length field.
  size_t pos = 8, seen = 0, target = 0;
  while (pos < full.size()) {
    uint64_t len = 0;
    std::memcpy(&len, full.data() + pos + 1, 8);
    if (full[pos] == 0x06 && ++seen == 2) {
      target = pos;
      break;
    }
    pos += 9 + len;
  }
  ASSERT_GT(target, 0u);
  auto bad = full;
  const uint64_t absurd = uint64_t{1} << 50;
  std::memcpy(bad.data() + target + 1, &absurd, 8);
  auto r = McapReader::open_memory(bad, "bad_chunk.mcap");
  EXPECT_TRUE(r->indexed());
  const auto got = read_all(*r);
  expect_subset(got, msgs);
  EXPECT_LT(got.size(), msgs.size());
  EXPECT_GT(got.size(), msgs.size() / 2);  // chunks after the damage are still found
  EXPECT_GT(got.back().log_time_ns, msgs[msgs.size() - 5].log_time_ns);
  ASSERT_FALSE(r->issues().empty());
  EXPECT_EQ(r->issues().front().offset, target);
  // Without the summary, the scan stops at the damage but keeps what came before.
  McapReadOptions scan;
  scan.use_summary = false;
  auto s = McapReader::open_memory(bad, "bad_chunk.mcap", scan);
  const auto before = read_all(*s);
  EXPECT_FALSE(before.empty());
  EXPECT_LT(before.size(), got.size());
  for (size_t i = 0; i < before.size(); ++i) EXPECT_TRUE(before[i] == msgs[i]);
}

TEST(McapCorruption, CorruptSummaryFallsBackToLinearScan) {
  TempDir dir;
  const auto msgs = synthetic_messages(90, 32);
  auto b = small_file(dir, BagCompression::kLz4, 2000, msgs);
  uint64_t summary_start = 0;
  std::memcpy(&summary_start, b.data() + b.size() - 37 + 9, 8);
  b[summary_start + 12] ^= 0xFF;  // inside the first summary record
  auto r = McapReader::open_memory(b, "bad_summary.mcap");
  EXPECT_FALSE(r->indexed());
  ASSERT_FALSE(r->issues().empty());
  EXPECT_NE(r->issues().front().problem.find("summary CRC"), std::string::npos);
  EXPECT_EQ(r->issues().front().offset, summary_start);
  EXPECT_EQ(read_all(*r), msgs);
}

TEST(McapCorruption, ChunkCrcMismatchSkipsTheChunkOnly) {
  TempDir dir;
  const auto msgs = synthetic_messages(90, 33);
  auto b = small_file(dir, BagCompression::kNone, 2000, msgs);
  // Flip a payload byte inside the first chunk's records (uncompressed, so CRC catches it).
  size_t pos = 8;
  while (b[pos] != 0x06) {
    uint64_t len = 0;
    std::memcpy(&len, b.data() + pos + 1, 8);
    pos += 9 + len;
  }
  b[pos + 9 + 40 + 60] ^= 0x01;
  auto r = McapReader::open_memory(b, "crc.mcap");
  const auto got = read_all(*r);
  expect_subset(got, msgs);
  EXPECT_LT(got.size(), msgs.size());
  ASSERT_FALSE(r->issues().empty());
  EXPECT_NE(r->issues().front().problem.find("CRC"), std::string::npos);
  EXPECT_EQ(r->issues().front().offset, pos);
  // With verification off the (damaged) chunk is returned.
  McapReadOptions lax;
  lax.verify_crcs = false;
  EXPECT_EQ(read_all(*McapReader::open_memory(b, "crc.mcap", lax)).size(), msgs.size());
}

TEST(McapCorruption, IssueListIsBounded) {
  auto b = file_start();
  add_schema_channel(b);
  ByteAppender out(b);
  for (int i = 0; i < 2000; ++i) {  // 2000 messages on an unknown channel, each too short
    const size_t at = out.begin_record(0x05);
    out.u16(9);
    out.end_record(at);
  }
  McapReadOptions ro;
  ro.max_issues = 50;
  auto r = McapReader::open_memory(b, "many.mcap", ro);
  EXPECT_EQ(r->issues().size(), 51u);
  EXPECT_NE(r->issues().back().problem.find("further issues"), std::string::npos);
}

TEST(McapCorruption, TinyInputs) {
  const std::vector<uint8_t> empty;
  auto r = McapReader::open_memory(empty, "empty.mcap");
  EXPECT_FALSE(r->issues().empty());
  BagMessageView v;
  EXPECT_FALSE(r->next(v));
  const std::vector<uint8_t> wrong = {'P', 'K', 3, 4};
  EXPECT_THROW(McapReader::open_memory(wrong, "zip.mcap"), BagError);
  auto only_magic = std::vector<uint8_t>(mcap::kMagic.begin(), mcap::kMagic.end());
  auto m = McapReader::open_memory(only_magic, "magic.mcap");
  EXPECT_FALSE(m->issues().empty());
  EXPECT_FALSE(m->next(v));
}

}  // namespace
}  // namespace frlio::io::test
