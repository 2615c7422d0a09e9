// Round trips through McapWriter/McapReader: every compression, chunked and unchunked, with and
// without summary or message indexes; seek, topic filter, overlapping chunks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <tuple>

#include "mcap_test_util.hpp"

namespace frlio::io::test {
namespace {

struct Layout {
  const char* name;
  BagCompression compression;
  uint64_t chunk_size;
};

class McapRoundTrip : public ::testing::TestWithParam<std::tuple<Layout, bool>> {};

TEST_P(McapRoundTrip, MessagesTopicsAndMetadataSurvive) {
  const auto& [layout, use_summary] = GetParam();
  TempDir dir;
  const std::string path = dir.file("rt.mcap");
  const auto msgs = synthetic_messages(600, 7);
  McapWriteOptions wo;
  wo.compression = layout.compression;
  wo.chunk_size_bytes = layout.chunk_size;
  {
    McapWriter w(path, wo);
    w.add_topic(make_topic("/imu", "sensor_msgs/msg/Imu"), definition_for("sensor_msgs/msg/Imu"));
    w.add_topic(make_topic("/lidar", "livox_ros_driver2/msg/CustomMsg"),
                definition_for("livox_ros_driver2/msg/CustomMsg"));
    TopicInfo odom = make_topic("/odom", "nav_msgs/msg/Odometry");
    odom.type_description_hash.clear();  // Humble: no hash in the channel metadata
    w.add_topic(odom, definition_for("nav_msgs/msg/Odometry"));
    for (const auto& m : msgs) w.write(m.topic, m.log_time_ns, m.publish_time_ns, m.data);
    w.add_metadata("rosbag2", {{"serialized_metadata", "rosbag2_bagfile_information: {}\n"}});
    EXPECT_EQ(w.stats().message_count, msgs.size());
    w.close();
  }
  McapReadOptions ro;
  ro.use_summary = use_summary;
  auto r = McapReader::open(path, ro);
  EXPECT_TRUE(r->issues().empty()) << r->issues().front().problem;
  EXPECT_EQ(r->indexed(), use_summary && layout.chunk_size > 0);
  EXPECT_EQ(r->profile(), "ros2");
  EXPECT_EQ(r->library(), "fr-lio");
  EXPECT_EQ(r->format(), BagFormat::kMcap);
  ASSERT_EQ(r->topics().size(), 3u);
  std::map<std::string, uint64_t> expected_counts;
  for (const auto& m : msgs) ++expected_counts[m.topic];
  for (const TopicInfo& t : r->topics()) {
    EXPECT_EQ(t.message_count, expected_counts[t.name]) << t.name;
    EXPECT_EQ(t.serialization_format, "cdr");
    EXPECT_EQ(t.offered_qos_profiles, make_topic(t.name, t.type).offered_qos_profiles);
    EXPECT_EQ(t.type_description_hash,
              t.name == "/odom" ? "" : make_topic(t.name, t.type).type_description_hash);
    EXPECT_EQ(r->message_definition(t.type), definition_for(t.type));
  }
  EXPECT_EQ(r->message_definition("std_msgs/msg/String"), "");
  EXPECT_EQ(r->start_time_ns(), msgs.front().log_time_ns);
  EXPECT_EQ(r->end_time_ns(), msgs.back().log_time_ns);
  ASSERT_EQ(r->metadata().size(), 1u);
  EXPECT_EQ(r->metadata()[0].name, "rosbag2");
  ASSERT_EQ(r->metadata()[0].entries.size(), 1u);
  EXPECT_EQ(r->metadata()[0].entries[0].first, "serialized_metadata");
  const auto back = read_all(*r);
  ASSERT_EQ(back.size(), msgs.size());
  for (size_t i = 0; i < msgs.size(); ++i) ASSERT_TRUE(back[i] == msgs[i]) << "message " << i;
  // A second pass after seek(start) gives the same sequence.
  r->seek(0);
  EXPECT_EQ(read_all(*r).size(), msgs.size());
}

const Layout kLayouts[] = {
    {"none_chunked", BagCompression::kNone, 16 * 1024},
    {"zstd_chunked", BagCompression::kZstd, 16 * 1024},
    {"lz4_chunked", BagCompression::kLz4, 16 * 1024},
    {"zstd_one_chunk", BagCompression::kZstd, 64 * 1024 * 1024},
    {"lz4_tiny_chunks", BagCompression::kLz4, 1},
    {"unchunked", BagCompression::kNone, 0},
};

INSTANTIATE_TEST_SUITE_P(Layouts, McapRoundTrip,
                         ::testing::Combine(::testing::ValuesIn(kLayouts), ::testing::Bool()),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param).name) +
                                  (std::get<1>(info.param) ? "_summary" : "_scan");
                         });

std::unique_ptr<McapReader> write_and_open(const TempDir& dir,
                                           const std::vector<SyntheticMessage>& msgs,
                                           const McapWriteOptions& wo,
                                           const McapReadOptions& ro = {}) {
  const std::string path = dir.file("f.mcap");
  write_file(path, msgs, wo);
  return McapReader::open(path, ro);
}

TEST(McapReader, SummaryLessChunkedFileIsScannedAndCounted) {
  TempDir dir;
  const auto msgs = synthetic_messages(300, 3);
  McapWriteOptions wo;
  wo.chunk_size_bytes = 8 * 1024;
  wo.write_summary = false;
  auto r = write_and_open(dir, msgs, wo);
  EXPECT_FALSE(r->indexed());
  EXPECT_TRUE(r->issues().empty());
  EXPECT_GT(r->chunk_count(), 3u);
  uint64_t total = 0;
  for (const auto& t : r->topics()) total += t.message_count;
  EXPECT_EQ(total, msgs.size());
  EXPECT_EQ(read_all(*r), msgs);
}

TEST(McapReader, IndexLessChunksAreDecodedForCountsAndFiltering) {
  TempDir dir;
  const auto msgs = synthetic_messages(300, 4);
  McapWriteOptions wo;
  wo.chunk_size_bytes = 8 * 1024;
  wo.write_message_indexes = false;
  for (bool summary : {true, false}) {
    wo.write_summary = summary;
    auto r = write_and_open(dir, msgs, wo);
    EXPECT_EQ(r->indexed(), summary);
    EXPECT_TRUE(r->issues().empty());
    r->set_topic_filter({"/odom"});
    const auto back = read_all(*r);
    std::vector<SyntheticMessage> want;
    std::copy_if(msgs.begin(), msgs.end(), std::back_inserter(want),
                 [](const auto& m) { return m.topic == "/odom"; });
    EXPECT_EQ(back, want);
    for (const auto& t : r->topics()) {
      EXPECT_EQ(t.message_count,
                static_cast<uint64_t>(std::count_if(
                    msgs.begin(), msgs.end(), [&](const auto& m) { return m.topic == t.name; })));
    }
  }
}

TEST(McapReader, StatisticsLessSummaryCountsFromMessageIndexes) {
  // A summary with chunk indexes but no Statistics: counts come from the MessageIndex records.
  TempDir dir;
  const auto msgs = synthetic_messages(200, 5);
  McapWriteOptions wo;
  wo.chunk_size_bytes = 4 * 1024;
  const std::string path = dir.file("s.mcap");
  write_file(path, msgs, wo);
  auto bytes = read_bytes(path);
  // Rename the Statistics record's opcode to an unknown one (0x7f): readers skip it. The summary
  // CRC then no longer matches, so clear it (CRC 0 = not computed).
  auto rs = McapReader::open(path);
  ASSERT_TRUE(rs->indexed());
  size_t summary_start = 0;
  std::memcpy(&summary_start, bytes.data() + bytes.size() - 8 - 20, 8);
  size_t pos = summary_start;
  bool renamed = false;
  while (pos + 9 <= bytes.size() - 37) {
    uint64_t len = 0;
    std::memcpy(&len, bytes.data() + pos + 1, 8);
    if (bytes[pos] == 0x0B) {
      bytes[pos] = 0x7f;
      renamed = true;
    }
    pos += 9 + len;
  }
  ASSERT_TRUE(renamed);
  std::fill(bytes.end() - 12, bytes.end() - 8, 0);
  auto r = McapReader::open_memory(bytes, "no_stats.mcap");
  EXPECT_TRUE(r->indexed());
  EXPECT_TRUE(r->issues().empty());
  for (const auto& t : r->topics()) {
    EXPECT_EQ(t.message_count,
              static_cast<uint64_t>(std::count_if(
                  msgs.begin(), msgs.end(), [&](const auto& m) { return m.topic == t.name; })));
  }
  EXPECT_EQ(r->start_time_ns(), msgs.front().log_time_ns);
  EXPECT_EQ(r->end_time_ns(), msgs.back().log_time_ns);
  EXPECT_EQ(read_all(*r), msgs);
}

TEST(McapReader, SeekPositionsAtFirstMessageAtOrAfterTime) {
  TempDir dir;
  const auto msgs = synthetic_messages(500, 9);
  for (uint64_t chunk : {uint64_t{4096}, uint64_t{0}}) {
    McapWriteOptions wo;
    wo.chunk_size_bytes = chunk;
    auto r = write_and_open(dir, msgs, wo);
    for (size_t k : {size_t{0}, size_t{1}, size_t{137}, size_t{250}, size_t{499}}) {
      r->seek(msgs[k].log_time_ns);
      const auto back = read_all(*r);
      ASSERT_EQ(back.size(), msgs.size() - k) << "k=" << k << " chunk=" << chunk;
      EXPECT_TRUE(back.front() == msgs[k]);
      // Between two stamps: lands on the later one.
      if (k > 0 && msgs[k].log_time_ns > msgs[k - 1].log_time_ns + 1) {
        r->seek(msgs[k - 1].log_time_ns + 1);
        BagMessageView v;
        ASSERT_TRUE(r->next(v));
        EXPECT_EQ(v.log_time_ns, msgs[k].log_time_ns);
      }
    }
    r->seek(msgs.back().log_time_ns + 1);
    BagMessageView v;
    EXPECT_FALSE(r->next(v));
    r->seek(std::numeric_limits<int64_t>::min());
    EXPECT_EQ(read_all(*r).size(), msgs.size());
  }
}

TEST(McapReader, TopicFilterWithSeek) {
  TempDir dir;
  const auto msgs = synthetic_messages(400, 11);
  McapWriteOptions wo;
  wo.chunk_size_bytes = 2048;
  auto r = write_and_open(dir, msgs, wo);
  r->set_topic_filter({"/imu", "/lidar"});
  const int64_t t = msgs[200].log_time_ns;
  r->seek(t);
  std::vector<SyntheticMessage> want;
  for (const auto& m : msgs) {
    if (m.topic != "/odom" && m.log_time_ns >= t) want.push_back(m);
  }
  EXPECT_EQ(read_all(*r), want);
  r->set_topic_filter({});  // all again, from the start
  EXPECT_EQ(read_all(*r).size(), msgs.size());
  r->set_topic_filter({"/does_not_exist"});
  BagMessageView v;
  EXPECT_FALSE(r->next(v));
}

TEST(McapReader, OutOfOrderWritesAndOverlappingChunksComeBackSorted) {
  TempDir dir;
  auto msgs = synthetic_messages(400, 13);
  // Shuffle in windows of 50 so many chunks overlap in time.
  std::mt19937 rng(1);
  for (size_t i = 0; i + 50 <= msgs.size(); i += 25) {
    std::shuffle(msgs.begin() + static_cast<long>(i), msgs.begin() + static_cast<long>(i + 50),
                 rng);
  }
  for (BagCompression c : {BagCompression::kNone, BagCompression::kZstd}) {
    McapWriteOptions wo;
    wo.compression = c;
    wo.chunk_size_bytes = 1024;
    for (bool summary : {true, false}) {
      wo.write_summary = summary;
      auto r = write_and_open(dir, msgs, wo);
      auto sorted = msgs;
      std::stable_sort(sorted.begin(), sorted.end(),
                       [](const auto& a, const auto& b) { return a.log_time_ns < b.log_time_ns; });
      const auto back = read_all(*r);
      ASSERT_EQ(back.size(), sorted.size());
      for (size_t i = 0; i < back.size(); ++i) {
        ASSERT_EQ(back[i].log_time_ns, sorted[i].log_time_ns) << i;
      }
      // Same multiset of messages.
      auto key = [](const SyntheticMessage& m) { return std::tie(m.log_time_ns, m.topic, m.data); };
      auto a = back, b = sorted;
      std::sort(a.begin(), a.end(), [&](const auto& x, const auto& y) { return key(x) < key(y); });
      std::sort(b.begin(), b.end(), [&](const auto& x, const auto& y) { return key(x) < key(y); });
      EXPECT_EQ(a, b);
      EXPECT_EQ(r->start_time_ns(), sorted.front().log_time_ns);
      EXPECT_EQ(r->end_time_ns(), sorted.back().log_time_ns);
    }
  }
}

TEST(McapReader, OverlapBeyondMemoryBudgetIsReportedAndStillReadsEverything) {
  TempDir dir;
  auto msgs = synthetic_messages(300, 14);
  std::mt19937 rng(3);
  std::shuffle(msgs.begin(), msgs.end(), rng);  // every chunk spans nearly the whole time range
  McapWriteOptions wo;
  wo.compression = BagCompression::kZstd;
  wo.chunk_size_bytes = 2048;
  const std::string path = dir.file("rev.mcap");
  write_file(path, msgs, wo);
  McapReadOptions ro;
  ro.max_active_bytes = 8 * 1024;  // about four decoded chunks
  auto r = McapReader::open(path, ro);
  const auto back = read_all(*r);
  EXPECT_EQ(back.size(), msgs.size());
  ASSERT_EQ(r->issues().size(), 1u);
  EXPECT_NE(r->issues()[0].problem.find("order not guaranteed"), std::string::npos);
  // With the default budget the same file comes back fully sorted.
  auto sorted = McapReader::open(path);
  const auto all = read_all(*sorted);
  EXPECT_TRUE(sorted->issues().empty());
  EXPECT_TRUE(std::is_sorted(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.log_time_ns < b.log_time_ns;
  }));
}

TEST(McapReader, EmptyFileHasTopicsButNoMessages) {
  TempDir dir;
  auto r = write_and_open(dir, {}, McapWriteOptions{});
  EXPECT_TRUE(r->issues().empty());
  EXPECT_EQ(r->topics().size(), 3u);
  EXPECT_EQ(r->start_time_ns(), 0);
  EXPECT_EQ(r->end_time_ns(), 0);
  BagMessageView v;
  EXPECT_FALSE(r->next(v));
}

TEST(McapReader, ViewsStayValidUntilNextCall) {
  TempDir dir;
  const auto msgs = synthetic_messages(100, 17);
  McapWriteOptions wo;
  wo.chunk_size_bytes = 512;  // a new chunk almost every message
  auto r = write_and_open(dir, msgs, wo);
  BagMessageView v;
  size_t i = 0;
  while (r->next(v)) {
    ASSERT_TRUE(std::equal(v.data.begin(), v.data.end(), msgs[i].data.begin(), msgs[i].data.end()));
    ++i;
  }
  EXPECT_EQ(i, msgs.size());
}

TEST(McapWriter, MisuseThrows) {
  TempDir dir;
  McapWriter w(dir.file("m.mcap"));
  w.add_topic(make_topic("/a", "std_msgs/msg/String"), "string data\n");
  EXPECT_THROW(w.add_topic(make_topic("/a", "std_msgs/msg/String"), "string data\n"), BagError);
  EXPECT_THROW(w.add_topic(make_topic("/b", "std_msgs/msg/String"), "different\n"), BagError);
  EXPECT_THROW(w.add_topic(make_topic("", "std_msgs/msg/String"), "string data\n"), BagError);
  w.add_topic(make_topic("/c", "std_msgs/msg/String"), "string data\n");  // shares the schema
  const std::vector<uint8_t> payload = {0, 1, 0, 0};
  EXPECT_THROW(w.write("/nope", 1, payload), BagError);
  EXPECT_THROW(w.write("/a", -1, payload), BagError);
  w.write("/a", 5, payload);
  w.close();
  w.close();  // idempotent
  EXPECT_THROW(w.write("/a", 6, payload), BagError);
  EXPECT_THROW(McapWriter(dir.file("no/such/dir.mcap")), BagError);
  auto r = McapReader::open(dir.file("m.mcap"));
  EXPECT_EQ(r->topics().size(), 2u);
  EXPECT_EQ(r->topics()[1].type, "std_msgs/msg/String");
}

TEST(McapReader, OpenErrorsThrowBagError) {
  TempDir dir;
  EXPECT_THROW(McapReader::open(dir.file("missing.mcap")), BagError);
  const std::string p = dir.file("not.mcap");
  std::ofstream(p) << "#ROSBAG V2.0\nnot an mcap file";
  EXPECT_THROW(McapReader::open(p), BagError);
  EXPECT_THROW(McapReader::open(dir.file("")), BagError);  // a directory
}

}  // namespace
}  // namespace frlio::io::test
