// The ROS 1 linear scanner (fallback for bags librosbag refuses): identical to librosbag on
// intact bags (the real ones, and real data rewritten by librosbag itself with none/bz2/lz4
// chunks, ties and out-of-order stamps); cut bags at record boundaries and mid-record; absurd
// chunk sizes, wrong lengths and flipped bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/ros1_linear_reader.hpp"
#include "io/rosbag2/ros1_reader.hpp"
#include "io/rosbag2/ros1_scan.hpp"
#include "ros1_bag_support.hpp"
#include "temp_dir.hpp"

#ifdef FRLIO_HAVE_ROSBAG
#include <rosbag/bag.h>
#include <rosbag/view.h>
#endif

namespace frlio::io::rosbag2 {
namespace {

namespace fs = std::filesystem;
using test::read_messages;
using test::ReadMessage;

std::string real(const std::string& rel) {
  return std::string(FRLIO_SHARED_DATA_DIR) + "/" + rel;
}

const std::string kArdrone = "robot_localization/test3_ardrone_2014-10-02.bag";

#define REQUIRE_ROS1_BAG(path)                                         \
  if (!Ros1Reader::available()) GTEST_SKIP() << "built without ROS 1"; \
  if (!fs::exists(path)) GTEST_SKIP() << "shared data absent: " << (path)

Ros1OpenOptions forced_linear() {
  Ros1OpenOptions options;
  options.force_linear_scan = true;
  return options;
}

bool mentions(const std::vector<BagIssue>& issues, const std::string& text) {
  return std::any_of(issues.begin(), issues.end(),
                     [&](const BagIssue& i) { return i.problem.find(text) != std::string::npos; });
}

/// Both paths on the same intact file: topics, counts, time range, definitions, a full pass, a
/// filtered pass and a seek give exactly the same messages (topic, time, bytes).
void expect_paths_agree(const std::string& path) {
  SCOPED_TRACE(path);
  auto lib = Ros1Reader::open(path);
  auto lin = Ros1Reader::open(path, forced_linear());
  ASSERT_FALSE(lib->linear_scan());
  ASSERT_TRUE(lin->linear_scan());
  ASSERT_EQ(lib->topics().size(), lin->topics().size());
  for (size_t i = 0; i < lib->topics().size(); ++i) {
    EXPECT_EQ(lib->topics()[i].name, lin->topics()[i].name);
    EXPECT_EQ(lib->topics()[i].type, lin->topics()[i].type);
    EXPECT_EQ(lib->topics()[i].message_count, lin->topics()[i].message_count);
    EXPECT_EQ(lib->message_definition(lib->topics()[i].type),
              lin->message_definition(lin->topics()[i].type));
  }
  EXPECT_EQ(lib->start_time_ns(), lin->start_time_ns());
  EXPECT_EQ(lib->end_time_ns(), lin->end_time_ns());
  const std::vector<ReadMessage> all = read_messages(*lib);
  EXPECT_EQ(all, read_messages(*lin));
  EXPECT_TRUE(lin->issues().empty());

  const std::string topic = lib->topics().back().name;
  for (BagReader* r : {static_cast<BagReader*>(lib.get()), static_cast<BagReader*>(lin.get())}) {
    r->set_topic_filter({topic});
  }
  // (The first 2000 of the filtered pass and after the seek; the full pass above has them all.)
  const std::vector<ReadMessage> filtered = read_messages(*lib, 2000);
  ASSERT_FALSE(filtered.empty());
  EXPECT_EQ(filtered, read_messages(*lin, 2000));
  const int64_t mid = filtered[filtered.size() / 2].time_ns;
  lib->seek(mid);
  lin->seek(mid);
  const std::vector<ReadMessage> after = read_messages(*lib, 2000);
  EXPECT_FALSE(after.empty());
  EXPECT_EQ(after, read_messages(*lin, 2000));
}

TEST(Ros1LinearScan, ForcedOnTheRealBagsYieldsExactlyWhatLibrosbagYields) {
  for (const std::string& rel :
       {kArdrone, std::string("robot_localization/test1_xsens_stereo_2014.bag"),
        std::string("robot_localization/test1_husky_gps_2018.bag"),
        std::string("ouster-sdk/bag/512x10_raw.bag")}) {
    const std::string path = real(rel);
    REQUIRE_ROS1_BAG(path);
    expect_paths_agree(path);
  }
}

TEST(Ros1LinearScan, FuzzSeedBagsAgreeAndTheirUnindexedCutsReadLinearly) {
  // fuzz/make_ros1_seeds.py writes them without ROS: none, bz2 and lz4 (the lz4 CLI's frames)
  // chunks, which librosbag must read too.
  if (!Ros1Reader::available()) GTEST_SKIP() << "built without ROS 1";
  const std::string dir = std::string(FRLIO_SOURCE_DIR) + "/fuzz/seeds/fuzz_io_bag_ros1_scan/";
  for (const std::string kind : {"none", "bz2", "lz4"}) {
    expect_paths_agree(dir + kind + ".bag");
    auto cut = open_bag(dir + kind + "_unindexed.bag");
    EXPECT_EQ(read_messages(*cut).size(), 6u);
    EXPECT_TRUE(mentions(cut->issues(), "read by linear scan"));
  }
}

#ifdef FRLIO_HAVE_ROSBAG
/// The first `limit` AR.Drone messages rewritten by librosbag (so the lz4 chunks are roslz4's own
/// frames) with 64 KiB chunks, plus a topic that repeats every IMU stamp (ties across
/// connections) and every 50th odometry message stamped 0.3 s early (out of order within a
/// connection).
void rewrite_with_librosbag(const std::string& in, const std::string& out,
                            rosbag::compression::CompressionType compression, size_t limit) {
  rosbag::Bag src(in, rosbag::bagmode::Read);
  rosbag::Bag dst(out, rosbag::bagmode::Write);
  dst.setCompression(compression);
  dst.setChunkThreshold(64 * 1024);
  rosbag::View view(src);
  size_t odometry = 0;
  size_t written = 0;
  for (const rosbag::MessageInstance& m : view) {
    if (++written > limit) break;
    ros::Time t = m.getTime();
    if (m.getTopic() == "/ardrone/odometry/raw" && ++odometry % 50 == 0) {
      t -= ros::Duration(0.3);
    }
    dst.write(m.getTopic(), t, m);
    if (m.getTopic() == "/ardrone/imu") dst.write("/tie", t, m);
  }
  dst.close();
}

constexpr size_t kRewrittenMessages = 3000;

TEST(Ros1LinearScan, BagsWrittenByLibrosbagUncompressedAndLz4Agree) {
  // (bz2 is what the real bags use.)
  const std::string path = real(kArdrone);
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  const std::pair<rosbag::compression::CompressionType, Ros1Compression> kinds[] = {
      {rosbag::compression::Uncompressed, Ros1Compression::kNone},
      {rosbag::compression::LZ4, Ros1Compression::kLz4}};
  for (const auto& [kind, expected] : kinds) {
    const std::string out = tmp / ("rewritten_" + std::to_string(int(kind)) + ".bag");
    rewrite_with_librosbag(path, out, kind, kRewrittenMessages);
    const std::vector<uint8_t> bytes = test::read_all_bytes(out);
    const Ros1Scan scan = scan_ros1_bag(bytes, out);
    ASSERT_GT(scan.chunks.size(), 10u);
    for (const Ros1Chunk& c : scan.chunks) ASSERT_EQ(c.compression, expected);
    EXPECT_TRUE(scan.issues.empty()) << scan.issues.front().problem;
    expect_paths_agree(out);
    // Source messages plus the /tie copy of each IMU message, all visible through the fallback.
    auto lin = Ros1Reader::open(out, forced_linear());
    uint64_t ties = 0;
    for (const TopicInfo& t : lin->topics()) ties += t.name == "/tie" ? t.message_count : 0;
    EXPECT_GT(ties, 1000u);
    EXPECT_EQ(read_messages(*lin).size(), kRewrittenMessages + ties);
  }
}

TEST(Ros1Truncation, Lz4BagByLibrosbagCutAtEveryRecordBoundaryAndMidRecord) {
  const std::string path = real(kArdrone);
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  const std::string out = tmp / "lz4.bag";
  rewrite_with_librosbag(path, out, rosbag::compression::LZ4, kRewrittenMessages / 2);
  const std::vector<uint8_t> bytes = test::read_all_bytes(out);
  const auto records = test::top_records(bytes);
  const auto intact = test::sorted_intact(out);
  std::vector<size_t> cuts;
  for (const test::TopRecord& r : records) {
    for (size_t cut : {r.offset, r.data_at + (r.end - r.data_at) / 2}) {
      if (cut > 13 && cut < bytes.size()) cuts.push_back(cut);
    }
  }
  ASSERT_GT(cuts.size(), 80u);
  for (size_t cut : cuts) {
    test::expect_cut_reads_its_prefix(out, bytes, records, intact, cut, tmp.str());
  }
}
#endif

TEST(Ros1Truncation, OusterBagCutAtEveryRecordBoundaryAndInsideEveryRecord) {
  const std::string path = real("ouster-sdk/bag/512x10_raw.bag");
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  const std::vector<uint8_t> bytes = test::read_all_bytes(path);
  const auto records = test::top_records(bytes);
  const auto intact = test::sorted_intact(path);
  std::vector<size_t> cuts;
  for (const test::TopRecord& r : records) {
    for (size_t cut : {r.offset, r.offset + 2, r.header_at + 7, r.data_at - 2,
                       r.data_at + (r.end - r.data_at) / 2, r.end - 1}) {
      if (cut > 13 && cut < bytes.size()) cuts.push_back(cut);
    }
  }
  // Inside the uncompressed chunk: every 5000 bytes (messages are ~12 KB and ~60 B).
  for (size_t cut = records[1].data_at; cut < records[1].end; cut += 5000) cuts.push_back(cut);
  for (size_t cut : cuts)
    test::expect_cut_reads_its_prefix(path, bytes, records, intact, cut, tmp.str());
  // An uncompressed chunk cut in the middle still yields the messages before the cut.
  const std::string f = tmp / "mid.bag";
  test::write_prefix(f, bytes, records[1].data_at + 200000);
  auto r = open_bag(f);
  EXPECT_GT(read_messages(*r).size(), 0u);
}

TEST(Ros1Truncation, ArdroneBagCutAtRecordBoundariesAndMidChunk) {
  const std::string path = real(kArdrone);
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  const std::vector<uint8_t> bytes = test::read_all_bytes(path);
  const auto records = test::top_records(bytes);
  const auto intact = test::sorted_intact(path);
  // Mid-chunk, at the chunk's end (its index records missing) and inside the trailing index
  // (ros1_truncation_sweep_test.cpp, label slow, cuts at every record of every real bag).
  const test::TopRecord& chunk = records[1 + 3 * 11];  // the 12th chunk
  ASSERT_EQ(chunk.op, 0x05);
  const std::vector<size_t> cuts = {chunk.data_at + (chunk.end - chunk.data_at) / 2, chunk.end,
                                    records.back().offset};
  for (size_t cut : cuts)
    test::expect_cut_reads_its_prefix(path, bytes, records, intact, cut, tmp.str());
}

TEST(Ros1Truncation, UnindexedRecordingIsReadLinearlyWithTheReason) {
  // A recording cut by power loss right after a chunk and its index records: no index at the end.
  const std::string path = real(kArdrone);
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  const std::vector<uint8_t> bytes = test::read_all_bytes(path);
  const auto records = test::top_records(bytes);
  size_t chunks = 0, cut = 0;
  for (size_t i = 0; i < records.size(); ++i) {
    if (records[i].op == 0x05 && ++chunks == 20) cut = records[i + 2].end;
  }
  const std::string f = tmp / "unindexed.bag";
  test::write_prefix(f, bytes, cut);
  auto r = open_bag(f);
  const uint64_t expected = test::messages_in_complete_chunks(records, cut);
  EXPECT_GT(expected, 10000u);
  uint64_t counted = 0;
  for (const TopicInfo& t : r->topics()) counted += t.message_count;
  EXPECT_EQ(counted, expected);
  EXPECT_EQ(read_messages(*r).size(), expected);
  EXPECT_TRUE(mentions(r->issues(), "librosbag cannot open it")) << r->issues().front().problem;
  EXPECT_TRUE(mentions(r->issues(), "read by linear scan"));
  EXPECT_TRUE(mentions(r->issues(), "beyond the file end"));
  EXPECT_NE(r->message_definition("sensor_msgs/Imu").find("geometry_msgs/Quaternion"),
            std::string::npos);
}

/// Replaces the 4 bytes of `field=` value in the header of record `r`.
void patch_header_u32(std::vector<uint8_t>& bytes, const test::TopRecord& r,
                      const std::string& field, uint32_t value) {
  const auto begin = bytes.begin() + static_cast<std::ptrdiff_t>(r.header_at);
  const auto end = bytes.begin() + static_cast<std::ptrdiff_t>(r.data_at - 4);
  const auto at = std::search(begin, end, field.begin(), field.end());
  ASSERT_NE(at, end) << field;
  for (int i = 0; i < 4; ++i) {
    *(at + static_cast<std::ptrdiff_t>(field.size()) + i) = static_cast<uint8_t>(value >> (8 * i));
  }
}

struct Damage {
  std::vector<uint8_t> bytes;
  test::TopRecord chunk;  ///< the damaged chunk (the 6th)
  uint64_t chunk_messages = 0;
  uint64_t total = 0;
};

Damage sixth_chunk_of(const std::string& path) {
  Damage d;
  d.bytes = test::read_all_bytes(path);
  const auto records = test::top_records(d.bytes);
  size_t chunks = 0;
  for (size_t i = 0; i < records.size(); ++i) {
    if (records[i].op == 0x05 && ++chunks == 6) {
      d.chunk = records[i];
      d.chunk_messages = records[i + 1].index_count + records[i + 2].index_count;
    }
    if (records[i].op == 0x04) d.total += records[i].index_count;
  }
  return d;
}

TEST(Ros1Corruption, AbsurdChunkSizeIsRefusedAndTheOtherChunksRead) {
  const std::string path = real(kArdrone);
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  Damage d = sixth_chunk_of(path);
  patch_header_u32(d.bytes, d.chunk, "size=", 0xFFFFFFF0u);
  const std::string f = tmp / "absurd_size.bag";
  test::write_prefix(f, d.bytes, d.bytes.size());
  auto r = open_bag(f);
  EXPECT_EQ(read_messages(*r).size(), d.total - d.chunk_messages);
  bool named = false;
  for (const BagIssue& i : r->issues()) {
    EXPECT_EQ(i.file, f);
    if (i.offset == d.chunk.offset &&
        i.problem.find("claims an uncompressed size of 4294967280 bytes") != std::string::npos) {
      named = true;
    }
  }
  EXPECT_TRUE(named) << r->issues().back().problem;
}

TEST(Ros1Corruption, WrongChunkDataLengthResynchronisesAtTheNextChunk) {
  const std::string path = real(kArdrone);
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  Damage d = sixth_chunk_of(path);
  const uint32_t data_len = static_cast<uint32_t>(d.chunk.end - d.chunk.data_at);
  for (int i = 0; i < 4; ++i) {
    d.bytes[d.chunk.data_at - 4 + i] = static_cast<uint8_t>((data_len + 1001) >> (8 * i));
  }
  const std::string f = tmp / "wrong_length.bag";
  test::write_prefix(f, d.bytes, d.bytes.size());
  auto r = open_bag(f);
  // The bz2 stream of the chunk ends where it should, so the chunk itself is still read; the
  // misaligned walk then lands inside the chunk's index records and resumes at the next chunk.
  EXPECT_EQ(read_messages(*r), read_messages(*open_bag(path)));
  EXPECT_TRUE(mentions(r->issues(), "bytes to the next chunk at byte"));
}

TEST(Ros1Corruption, DamagedChunkHeaderLosesOnlyThatChunk) {
  const std::string path = real(kArdrone);
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  Damage d = sixth_chunk_of(path);
  // Flipped bytes in the header length: the record cannot be framed at all.
  for (size_t i = 0; i < 4; ++i) d.bytes[d.chunk.offset + i] ^= 0x5A;
  const std::string f = tmp / "bad_chunk_header.bag";
  test::write_prefix(f, d.bytes, d.bytes.size());
  auto r = open_bag(f);
  const std::vector<ReadMessage> got = read_messages(*r);
  EXPECT_EQ(got.size(), d.total - d.chunk_messages);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end(),
                             [](const auto& a, const auto& b) { return a.time_ns < b.time_ns; }));
  EXPECT_TRUE(mentions(r->issues(), "record at byte " + std::to_string(d.chunk.offset)));
  EXPECT_TRUE(mentions(r->issues(), "bytes to the next chunk at byte"));
}

TEST(Ros1Corruption, FlippedBytesInACompressedChunkLoseOnlyThatChunk) {
  const std::string path = real(kArdrone);
  REQUIRE_ROS1_BAG(path);
  test::TempDir tmp;
  Damage d = sixth_chunk_of(path);
  for (size_t i = 0; i < 16; ++i) d.bytes[d.chunk.data_at + 5000 + i] ^= 0xA5;
  const std::string f = tmp / "flipped.bag";
  test::write_prefix(f, d.bytes, d.bytes.size());
  // librosbag opens it (the index is intact) and fails at the chunk; reading goes on linearly.
  auto r = open_bag(f);
  const std::vector<ReadMessage> got = read_messages(*r);
  EXPECT_EQ(got.size(), d.total - d.chunk_messages);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end(),
                             [](const auto& a, const auto& b) { return a.time_ns < b.time_ns; }));
  EXPECT_TRUE(mentions(r->issues(), "continuing by linear scan"));
  EXPECT_TRUE(mentions(r->issues(), "chunk at byte " + std::to_string(d.chunk.offset)));
  // The forced scan reports the same chunk and skips only it.
  auto lin = Ros1Reader::open(f, forced_linear());
  EXPECT_EQ(read_messages(*lin), got);
}

TEST(Ros1Corruption, ScannerNeverThrowsOnCraftedBytes) {
  // Hand-made records: a chunk claiming 1 GiB from 10 bytes, unknown compression, fields
  // without '=', a message before its connection.
  auto put_u32 = [](std::string& s, uint32_t v) {
    for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  auto field = [&](const std::string& f) {
    std::string s;
    put_u32(s, static_cast<uint32_t>(f.size()));
    return s + f;
  };
  auto record = [&](const std::string& header, const std::string& data) {
    std::string s;
    put_u32(s, static_cast<uint32_t>(header.size()));
    s += header;
    put_u32(s, static_cast<uint32_t>(data.size()));
    return s + data;
  };
  std::string size_1g;
  put_u32(size_1g, 1u << 30);
  std::string bag = "#ROSBAG V2.0\n";
  bag +=
      record(field(std::string("op=\x05", 4)) + field("compression=bz2") + field("size=" + size_1g),
             std::string(10, 'x'));
  bag += record(
      field(std::string("op=\x05", 4)) + field("compression=zip") + field("size=" + size_1g), "");
  bag += record(field(std::string("op=\x05", 4)) + field("compressionnone"), "");
  const std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(bag.data()), bag.size());
  Ros1ScanLimits limits;
  limits.max_chunk_bytes = 1u << 20;
  const Ros1Scan scan = scan_ros1_bag(bytes, "crafted.bag", limits);
  ASSERT_EQ(scan.issues.size(), 3u);
  EXPECT_NE(scan.issues[0].problem.find("claims an uncompressed size of 1073741824"),
            std::string::npos);
  EXPECT_NE(scan.issues[1].problem.find("unknown compression 'zip'"), std::string::npos);
  EXPECT_NE(scan.issues[2].problem.find("has no '='"), std::string::npos);
  EXPECT_TRUE(scan.stopped_early);
  EXPECT_THROW(Ros1LinearReader::over_bytes("crafted.bag", bytes), BagError);
}

}  // namespace
}  // namespace frlio::io::rosbag2
