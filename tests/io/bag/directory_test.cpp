// Bag directories: create_bag for both storages, metadata.yaml content, split-bag merge order,
// seek/filter across files, optional metadata, missing files, bad metadata, format detection.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_writer.hpp"
#include "io/mcap/mcap_reader.hpp"
#include "io/rosbag2/bag_directory.hpp"
#include "io/rosbag2/format_detect.hpp"
#include "io/rosbag2/merge_reader.hpp"
#include "io/rosbag2/sqlite3_storage.hpp"
#include "temp_dir.hpp"

namespace frlio::io::rosbag2 {
namespace {

namespace fs = std::filesystem;
using test::cdr_payload;
using test::TempDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Recorded {
  std::string topic;
  int64_t t_ns;
  std::vector<uint8_t> data;
  bool operator==(const Recorded&) const = default;
};

std::vector<Recorded> read_all(BagReader& r) {
  std::vector<Recorded> out;
  BagMessageView m;
  while (r.next(m)) out.push_back({m.topic->name, m.log_time_ns, {m.data.begin(), m.data.end()}});
  return out;
}

bool has_issue(const BagReader& r, const std::string& needle) {
  for (const BagIssue& i : r.issues()) {
    if (i.problem.find(needle) != std::string::npos || i.file.find(needle) != std::string::npos) {
      return true;
    }
  }
  return false;
}

/// Writes IMU at 200 Hz and "lidar" at 10 Hz for 0.5 s into `writer`; returns what was written
/// in time order.
std::vector<Recorded> write_sample(BagWriter& w, int64_t t0 = 1'700'000'000'000'000'000) {
  w.add_topic(TopicInfo{"/livox/imu", "sensor_msgs/msg/Imu", "cdr", "", "", 0}, "imu def");
  w.add_topic(TopicInfo{"/livox/lidar", "livox_ros_driver2/msg/CustomMsg", "cdr", "", "", 0},
              "custom def");
  std::vector<Recorded> written;
  for (int i = 0; i < 100; ++i) {
    const int64_t t = t0 + i * 5'000'000;
    written.push_back({"/livox/imu", t, cdr_payload(40, uint8_t(i))});
    w.write("/livox/imu", t, written.back().data);
    if (i % 20 == 0) {
      const int64_t tl = t + 1;
      written.push_back({"/livox/lidar", tl, cdr_payload(2000 + i, uint8_t(i * 3))});
      w.write("/livox/lidar", tl, written.back().data);
    }
  }
  w.close();
  return written;
}

struct WriteCase {
  const char* name;
  BagWriteOptions options;
};

class CreateBag : public ::testing::TestWithParam<WriteCase> {};

TEST_P(CreateBag, RoundTripThroughDirectoryAndFile) {
  TempDir tmp;
  const std::string dir = tmp / "run1";
  const BagWriteOptions& o = GetParam().options;
  std::vector<Recorded> written;
  {
    auto w = create_bag(dir, o);
    written = write_sample(*w);
  }
  const std::string ext = o.format == BagFormat::kSqlite3 ? ".db3" : ".mcap";
  const std::string file = dir + "/run1_0" + ext;
  ASSERT_TRUE(fs::exists(file));
  ASSERT_TRUE(fs::exists(dir + "/metadata.yaml"));

  // metadata.yaml
  BagMetadata meta;
  std::vector<std::string> problems;
  ASSERT_TRUE(read_metadata_file(dir, meta, problems));
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_EQ(meta.version, o.distro == RosDistro::kHumble ? 5 : 9);
  EXPECT_EQ(meta.storage_identifier, o.format == BagFormat::kSqlite3 ? "sqlite3" : "mcap");
  EXPECT_EQ(meta.message_count, 105u);
  EXPECT_EQ(meta.starting_time_ns, 1'700'000'000'000'000'000);
  EXPECT_EQ(meta.duration_ns, 99 * 5'000'000);
  ASSERT_EQ(meta.topics.size(), 2u);
  EXPECT_EQ(meta.topics[0].message_count, 100u);
  EXPECT_EQ(meta.topics[1].message_count, 5u);
  EXPECT_NE(meta.topics[0].offered_qos_profiles.find("reliability: 1"), std::string::npos);
  EXPECT_EQ(meta.relative_file_paths, std::vector<std::string>{"run1_0" + ext});
  ASSERT_EQ(meta.files.size(), 1u);
  EXPECT_EQ(meta.files[0].message_count, 105u);
  if (o.distro == RosDistro::kJazzy) {
    EXPECT_EQ(meta.ros_distro, "jazzy");
  }

  // The same YAML is stored inside the storage file, as rosbag2 does.
  const std::string yaml = slurp(dir + "/metadata.yaml");
  if (o.format == BagFormat::kSqlite3) {
    EXPECT_EQ(Sqlite3Reader::open(file)->stored_metadata_yaml(), yaml);
  } else {
    auto mr = McapReader::open(file);
    bool found = false;
    for (const McapMetadata& md : mr->metadata()) {
      if (md.name != "rosbag2") continue;
      for (const auto& [k, v] : md.entries) found |= k == "serialized_metadata" && v == yaml;
    }
    EXPECT_TRUE(found);
  }

  for (const std::string& path : {dir, file}) {
    auto r = open_bag(path);
    EXPECT_EQ(r->format(), o.format);
    ASSERT_EQ(r->topics().size(), 2u);
    EXPECT_EQ(r->topics()[1].type, "livox_ros_driver2/msg/CustomMsg");
    EXPECT_EQ(
        r->message_definition("livox_ros_driver2/msg/CustomMsg"),
        o.format == BagFormat::kSqlite3 && o.distro == RosDistro::kHumble ? "" : "custom def");
    EXPECT_EQ(read_all(*r), written) << path;
    EXPECT_TRUE(r->issues().empty()) << r->issues().front().problem;
  }
}

BagWriteOptions opts(BagFormat f, RosDistro d, BagCompression c) {
  BagWriteOptions o;
  o.format = f;
  o.distro = d;
  o.compression = c;
  o.chunk_size_bytes = 16 * 1024;  // several chunks
  return o;
}

INSTANTIATE_TEST_SUITE_P(
    Storages, CreateBag,
    ::testing::Values(
        WriteCase{"Sqlite3Humble",
                  opts(BagFormat::kSqlite3, RosDistro::kHumble, BagCompression::kNone)},
        WriteCase{"Sqlite3Jazzy",
                  opts(BagFormat::kSqlite3, RosDistro::kJazzy, BagCompression::kNone)},
        WriteCase{"McapNone", opts(BagFormat::kMcap, RosDistro::kJazzy, BagCompression::kNone)},
        WriteCase{"McapZstd", opts(BagFormat::kMcap, RosDistro::kJazzy, BagCompression::kZstd)},
        WriteCase{"McapLz4Humble",
                  opts(BagFormat::kMcap, RosDistro::kHumble, BagCompression::kLz4)}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(CreateBagErrors, RefusesNonEmptyDirectoryAndRos1) {
  TempDir tmp;
  std::ofstream(tmp / "junk") << "x";
  EXPECT_THROW(create_bag(tmp.str(), BagWriteOptions{}), BagError);
  BagWriteOptions ros1;
  ros1.format = BagFormat::kRos1;
  EXPECT_THROW(create_bag(tmp / "new", ros1), BagError);
  auto w = create_bag(tmp / "ok", BagWriteOptions{});
  EXPECT_THROW(w->write("/undeclared", 0, cdr_payload(1, 0)), BagError);
}

/// A split bag: three db3 files with interleaved times, listed in metadata.yaml.
std::vector<Recorded> make_split_bag(const std::string& dir, bool with_metadata) {
  fs::create_directories(dir);
  std::vector<Recorded> all;
  BagMetadata meta;
  meta.version = 5;
  meta.storage_identifier = "sqlite3";
  for (int f = 0; f < 3; ++f) {
    const std::string name = "split_" + std::to_string(f) + ".db3";
    Sqlite3Writer w(dir + "/" + name, RosDistro::kHumble);
    w.add_topic(TopicInfo{"/a", "std_msgs/msg/String", "cdr", "", "", 0}, "");
    if (f == 1) w.add_topic(TopicInfo{"/b", "std_msgs/msg/String", "cdr", "", "", 0}, "");
    for (int i = 0; i < 10; ++i) {
      // File f holds t = 3i + f: the merge must interleave all three files.
      const int64_t t = 3 * i + f;
      const std::string topic = (f == 1 && i % 2) ? "/b" : "/a";
      all.push_back({topic, t, cdr_payload(5, uint8_t(t))});
      w.write(topic, t, all.back().data);
    }
    w.close();
    meta.relative_file_paths.push_back(name);
    meta.files.push_back(BagFileInfo{name, f, 27, 10});
  }
  meta.message_count = 30;
  meta.topics = {TopicInfo{"/a", "std_msgs/msg/String", "cdr", "", "", 25},
                 TopicInfo{"/b", "std_msgs/msg/String", "cdr", "", "", 5}};
  meta.duration_ns = 29;
  if (with_metadata) std::ofstream(dir + "/metadata.yaml") << emit_metadata_yaml(meta);
  std::sort(all.begin(), all.end(),
            [](const Recorded& x, const Recorded& y) { return x.t_ns < y.t_ns; });
  return all;
}

TEST(SplitBag, MergesFilesInTimeOrder) {
  TempDir tmp;
  const auto expected = make_split_bag(tmp / "bag", true);
  auto r = open_bag(tmp / "bag");
  EXPECT_EQ(read_all(*r), expected);
  EXPECT_EQ(r->start_time_ns(), 0);
  EXPECT_EQ(r->end_time_ns(), 29);
  ASSERT_EQ(r->topics().size(), 2u);
  EXPECT_EQ(r->topics()[0].message_count, 25u);
  EXPECT_EQ(r->topics()[1].message_count, 5u);
  EXPECT_TRUE(r->issues().empty()) << r->issues().front().problem;
  auto* merged = dynamic_cast<MergeReader*>(r.get());
  ASSERT_NE(merged, nullptr);
  EXPECT_EQ(merged->files().size(), 3u);
}

TEST(SplitBag, SeekAndFilterAcrossFiles) {
  TempDir tmp;
  make_split_bag(tmp / "bag", true);
  auto r = open_bag(tmp / "bag");
  r->seek(14);
  auto rest = read_all(*r);
  ASSERT_EQ(rest.size(), 16u);
  EXPECT_EQ(rest.front().t_ns, 14);
  r->set_topic_filter({"/b"});
  auto b = read_all(*r);
  ASSERT_EQ(b.size(), 5u);
  for (size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b[i].t_ns, 3 * (2 * int64_t(i) + 1) + 1);
  r->seek(20);
  b = read_all(*r);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].t_ns, 22);
}

TEST(SplitBag, WithoutMetadataFilesAreFoundInSplitOrder) {
  TempDir tmp;
  const auto expected = make_split_bag(tmp / "bag", false);
  auto r = open_bag(tmp / "bag");
  EXPECT_EQ(read_all(*r), expected);
  auto* merged = dynamic_cast<MergeReader*>(r.get());
  ASSERT_NE(merged, nullptr);
  ASSERT_EQ(merged->files().size(), 3u);
  EXPECT_NE(merged->files()[2].find("split_2.db3"), std::string::npos);
}

TEST(SplitBag, MissingListedFileIsAnIssueAndTheRestIsRead) {
  TempDir tmp;
  make_split_bag(tmp / "bag", true);
  fs::remove(tmp / "bag/split_1.db3");
  auto r = open_bag(tmp / "bag");
  EXPECT_EQ(read_all(*r).size(), 20u);
  EXPECT_TRUE(has_issue(*r, "listed in metadata.yaml but missing"));
  EXPECT_TRUE(has_issue(*r, "split_1.db3"));
  EXPECT_TRUE(has_issue(*r, "metadata.yaml says 30 messages, the storage holds 20"));
}

TEST(SplitBag, NothingReadableIsBagErrorNamingTheDirectory) {
  TempDir tmp;
  make_split_bag(tmp / "bag", true);
  for (int f = 0; f < 3; ++f) fs::remove(tmp / ("bag/split_" + std::to_string(f) + ".db3"));
  try {
    open_bag(tmp / "bag");
    FAIL();
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find(tmp / "bag"), std::string::npos) << e.what();
  }
  fs::create_directories(tmp / "empty");
  EXPECT_THROW(open_bag(tmp / "empty"), BagError);
  EXPECT_THROW(open_bag(tmp / "does_not_exist"), BagError);
}

TEST(SplitBag, BadMetadataFallsBackToTheFilesPresent) {
  TempDir tmp;
  const auto expected = make_split_bag(tmp / "bag", false);
  std::ofstream(tmp / "bag/metadata.yaml") << "rosbag2_bagfile_information: [this, is, wrong";
  auto r = open_bag(tmp / "bag");
  EXPECT_EQ(read_all(*r), expected);
  EXPECT_TRUE(has_issue(*r, "YAML error"));
  // Types wrong, a path escaping the bag directory.
  std::ofstream(tmp / "bag/metadata.yaml", std::ios::trunc)
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
         "  message_count: lots\n  relative_file_paths: [../../etc/passwd, split_0.db3]\n";
  r = open_bag(tmp / "bag");
  EXPECT_EQ(read_all(*r).size(), 10u);  // only the listed file
  EXPECT_TRUE(has_issue(*r, "is not a path inside the bag"));
  EXPECT_TRUE(has_issue(*r, "message_count: 'lots'"));
}

TEST(FormatDetection, ByMagicBytesNotExtension) {
  TempDir tmp;
  make_split_bag(tmp / "bag", false);
  fs::copy_file(tmp / "bag/split_0.db3", tmp / "renamed.bag");
  EXPECT_EQ(detect_path(tmp / "renamed.bag"), BagPathKind::kSqlite3);
  auto r = open_bag(tmp / "renamed.bag");
  EXPECT_EQ(r->format(), BagFormat::kSqlite3);
  EXPECT_EQ(read_all(*r).size(), 10u);
  std::ofstream(tmp / "text.db3") << "hello";
  try {
    open_bag(tmp / "text.db3");
    FAIL();
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown bag format"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("text.db3"), std::string::npos);
  }
  const uint8_t mcap[] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  EXPECT_EQ(detect_bytes(mcap), BagPathKind::kMcap);
  const std::string ros1 = "#ROSBAG V2.0\n";
  EXPECT_EQ(detect_bytes({reinterpret_cast<const uint8_t*>(ros1.data()), ros1.size()}),
            BagPathKind::kRos1);
  EXPECT_EQ(detect_bytes(std::span<const uint8_t>(mcap, 3)), BagPathKind::kUnknown);
  EXPECT_EQ(detect_path(tmp.str()), BagPathKind::kDirectory);
  EXPECT_EQ(detect_path(tmp / "nope"), BagPathKind::kMissing);
}

/// A reader replaying a fixed list (to test the merge on non-monotonic input).
class ListReader final : public BagReader {
 public:
  explicit ListReader(std::vector<int64_t> times) : times_(std::move(times)) {
    topics_.push_back(TopicInfo{"/x", "std_msgs/msg/Empty", "cdr", "", "", times_.size()});
  }
  BagFormat format() const override { return BagFormat::kSqlite3; }
  const std::vector<TopicInfo>& topics() const override { return topics_; }
  int64_t start_time_ns() const override { return times_.front(); }
  int64_t end_time_ns() const override { return times_.back(); }
  std::string message_definition(const std::string&) const override { return {}; }
  void set_topic_filter(const std::vector<std::string>&) override { pos_ = 0; }
  void seek(int64_t) override { pos_ = 0; }
  bool next(BagMessageView& out) override {
    if (pos_ >= times_.size()) return false;
    out.topic = &topics_[0];
    out.log_time_ns = times_[pos_++];
    out.data = {};
    return true;
  }
  const std::vector<BagIssue>& issues() const override { return issues_; }

 private:
  std::vector<int64_t> times_;
  std::vector<TopicInfo> topics_;
  std::vector<BagIssue> issues_;
  size_t pos_ = 0;
};

TEST(MergeReader, ReportsTimeGoingBackwardsInAFile) {
  std::vector<std::unique_ptr<BagReader>> parts;
  parts.push_back(std::make_unique<ListReader>(std::vector<int64_t>{1, 5, 3, 9}));
  parts.push_back(std::make_unique<ListReader>(std::vector<int64_t>{2, 4}));
  MergeReader r(std::move(parts), {"f0", "f1"}, {});
  std::vector<int64_t> times;
  BagMessageView m;
  while (r.next(m)) {
    times.push_back(m.log_time_ns);
    EXPECT_EQ(m.topic, &r.topics()[0]);
  }
  EXPECT_EQ(times, (std::vector<int64_t>{1, 2, 4, 5, 3, 9}));
  ASSERT_EQ(r.issues().size(), 1u);
  EXPECT_EQ(r.issues()[0].file, "f0");
  EXPECT_NE(r.issues()[0].problem.find("timestamp 3 goes back from 5"), std::string::npos);
  EXPECT_EQ(r.topics()[0].message_count, 6u);
}

}  // namespace
}  // namespace frlio::io::rosbag2
