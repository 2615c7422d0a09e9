// rosbag2 sqlite3 storage: exact schema per distro, raw round trips, order, filter, seek,
// the real rosbag2-made vlp16 bag, and damaged files.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "io/rosbag2/sqlite3_storage.hpp"
#include "temp_dir.hpp"

namespace frlio::io::rosbag2 {
namespace {

using test::cdr_payload;
using test::TempDir;

/// (name, type, notnull, pk) rows of PRAGMA table_info.
std::vector<std::string> table_info(const std::string& db_path, const std::string& table) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, ("PRAGMA table_info(" + table + ")").c_str(), -1, &s, nullptr);
  std::vector<std::string> rows;
  while (sqlite3_step(s) == SQLITE_ROW) {
    rows.push_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, 1))) + " " +
                   reinterpret_cast<const char*>(sqlite3_column_text(s, 2)) + " " +
                   std::to_string(sqlite3_column_int(s, 3)) + " " +
                   std::to_string(sqlite3_column_int(s, 5)));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return rows;
}

std::vector<std::string> query_strings(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr);
  std::vector<std::string> rows;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::string row;
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      const unsigned char* t = sqlite3_column_text(s, c);
      row += (c ? "|" : "") + std::string(t ? reinterpret_cast<const char*>(t) : "NULL");
    }
    rows.push_back(row);
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return rows;
}

void exec(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open(db_path.c_str(), &db);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql;
  sqlite3_close(db);
}

TopicInfo topic(const std::string& name, const std::string& type) {
  TopicInfo t;
  t.name = name;
  t.type = type;
  t.offered_qos_profiles = "- history: 1\n  depth: 10";
  return t;
}

/// Writes 3 topics with interleaved, partly out-of-order timestamps.
void write_sample(const std::string& path, RosDistro distro) {
  Sqlite3Writer w(path, distro);
  TopicInfo imu = topic("/imu", "sensor_msgs/msg/Imu");
  imu.type_description_hash = "RIHS01_1234";
  w.add_topic(imu, "std_msgs/Header header\n");
  w.add_topic(topic("/lidar", "livox_ros_driver2/msg/CustomMsg"), "");
  w.add_topic(topic("/odom", "nav_msgs/msg/Odometry"), "odom def");
  for (int i = 0; i < 10; ++i) w.write("/imu", 1000 + i * 10, cdr_payload(8, uint8_t(i)));
  w.write("/lidar", 1055, cdr_payload(100, 9));
  w.write("/lidar", 1005, cdr_payload(50, 3));  // out of order on purpose
  w.write("/odom", 1090, cdr_payload(1, 1));
  w.close();
}

TEST(Sqlite3Storage, HumbleSchemaIsExactlyRosbag2s) {
  TempDir dir;
  const std::string db = dir / "b_0.db3";
  write_sample(db, RosDistro::kHumble);
  EXPECT_EQ(query_strings(db, "SELECT name FROM sqlite_master WHERE type='table' ORDER BY name"),
            (std::vector<std::string>{"messages", "metadata", "schema", "topics"}));
  EXPECT_EQ(
      table_info(db, "topics"),
      (std::vector<std::string>{"id INTEGER 0 1", "name TEXT 1 0", "type TEXT 1 0",
                                "serialization_format TEXT 1 0", "offered_qos_profiles TEXT 1 0"}));
  EXPECT_EQ(table_info(db, "messages"),
            (std::vector<std::string>{"id INTEGER 0 1", "topic_id INTEGER 1 0",
                                      "timestamp INTEGER 1 0", "data BLOB 1 0"}));
  EXPECT_EQ(table_info(db, "schema"),
            (std::vector<std::string>{"schema_version INTEGER 0 1", "ros_distro TEXT 1 0"}));
  EXPECT_EQ(table_info(db, "metadata"),
            (std::vector<std::string>{"id INTEGER 0 1", "metadata_version INTEGER 1 0",
                                      "metadata TEXT 1 0"}));
  EXPECT_EQ(query_strings(db, "SELECT * FROM schema"), std::vector<std::string>{"3|humble"});
  EXPECT_EQ(query_strings(db, "SELECT name, tbl_name FROM sqlite_master WHERE type='index'"),
            std::vector<std::string>{"timestamp_idx|messages"});
  // The real rosbag2 Humble bag has the same table text.
  const std::string real = std::string(FRLIO_SHARED_DATA_DIR) +
                           "/nebula-velodyne-vlp16/vlp16_bag/1673400471837873222_0.db3";
  if (std::filesystem::exists(real)) {
    EXPECT_EQ(query_strings(db, "SELECT sql FROM sqlite_master ORDER BY name"),
              query_strings(real, "SELECT sql FROM sqlite_master ORDER BY name"));
  }
}

TEST(Sqlite3Storage, JazzySchemaIsExactlyRosbag2s) {
  TempDir dir;
  const std::string db = dir / "b_0.db3";
  write_sample(db, RosDistro::kJazzy);
  EXPECT_EQ(query_strings(db, "SELECT name FROM sqlite_master WHERE type='table' ORDER BY name"),
            (std::vector<std::string>{"message_definitions", "messages", "metadata", "schema",
                                      "topics"}));
  EXPECT_EQ(table_info(db, "topics"),
            (std::vector<std::string>{
                "id INTEGER 0 1", "name TEXT 1 0", "type TEXT 1 0", "serialization_format TEXT 1 0",
                "offered_qos_profiles TEXT 1 0", "type_description_hash TEXT 1 0"}));
  EXPECT_EQ(table_info(db, "message_definitions"),
            (std::vector<std::string>{"id INTEGER 0 1", "topic_type TEXT 1 0", "encoding TEXT 1 0",
                                      "encoded_message_definition TEXT 1 0",
                                      "type_description_hash TEXT 1 0"}));
  EXPECT_EQ(query_strings(db, "SELECT * FROM schema"), std::vector<std::string>{"4|jazzy"});
  EXPECT_EQ(
      query_strings(db,
                    "SELECT topic_type, encoding, encoded_message_definition, "
                    "type_description_hash FROM message_definitions ORDER BY id"),
      (std::vector<std::string>{"sensor_msgs/msg/Imu|ros2msg|std_msgs/Header header\n|RIHS01_1234",
                                "livox_ros_driver2/msg/CustomMsg|unknown||",
                                "nav_msgs/msg/Odometry|ros2msg|odom def|"}));
  EXPECT_EQ(query_strings(db, "SELECT name, type_description_hash FROM topics WHERE id=1"),
            std::vector<std::string>{"/imu|RIHS01_1234"});
}

TEST(Sqlite3Storage, StoresCdrBlobsVerbatimWithHeader) {
  TempDir dir;
  const std::string db = dir / "b.db3";
  write_sample(db, RosDistro::kJazzy);
  EXPECT_EQ(query_strings(db, "SELECT hex(data) FROM messages WHERE topic_id=3"),
            std::vector<std::string>{"0001000001"});
}

class Sqlite3RoundTrip : public ::testing::TestWithParam<RosDistro> {};

TEST_P(Sqlite3RoundTrip, ReadsEverythingInTimestampOrder) {
  TempDir dir;
  const std::string db = dir / "b.db3";
  write_sample(db, GetParam());
  auto r = Sqlite3Reader::open(db);
  EXPECT_EQ(r->schema_version(), GetParam() == RosDistro::kHumble ? 3 : 4);
  ASSERT_EQ(r->topics().size(), 3u);
  EXPECT_EQ(r->topics()[0].message_count, 10u);
  EXPECT_EQ(r->topics()[1].message_count, 2u);
  EXPECT_EQ(r->topics()[0].offered_qos_profiles, "- history: 1\n  depth: 10");
  EXPECT_EQ(r->start_time_ns(), 1000);
  EXPECT_EQ(r->end_time_ns(), 1090);
  EXPECT_EQ(r->message_definition("nav_msgs/msg/Odometry"),
            GetParam() == RosDistro::kJazzy ? "odom def" : "");
  BagMessageView m;
  std::vector<int64_t> times;
  int imu = 0;
  while (r->next(m)) {
    times.push_back(m.log_time_ns);
    if (m.topic->name == "/imu") {
      EXPECT_EQ(std::vector<uint8_t>(m.data.begin(), m.data.end()), cdr_payload(8, uint8_t(imu)));
      ++imu;
    }
    if (m.topic->name == "/lidar" && m.log_time_ns == 1005) {
      EXPECT_EQ(std::vector<uint8_t>(m.data.begin(), m.data.end()), cdr_payload(50, 3));
    }
  }
  EXPECT_EQ(imu, 10);
  ASSERT_EQ(times.size(), 13u);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  EXPECT_EQ(times[1], 1005);  // the late-written lidar message sorts in place
  EXPECT_TRUE(r->issues().empty());
}

TEST_P(Sqlite3RoundTrip, TopicFilterAndSeek) {
  TempDir dir;
  const std::string db = dir / "b.db3";
  write_sample(db, GetParam());
  auto r = Sqlite3Reader::open(db);
  BagMessageView m;
  r->seek(1045);
  ASSERT_TRUE(r->next(m));
  EXPECT_EQ(m.log_time_ns, 1050);
  r->set_topic_filter({"/lidar", "/odom"});
  std::vector<std::string> seen;
  while (r->next(m)) seen.push_back(m.topic->name + "@" + std::to_string(m.log_time_ns));
  EXPECT_EQ(seen, (std::vector<std::string>{"/lidar@1005", "/lidar@1055", "/odom@1090"}));
  r->seek(1006);
  seen.clear();
  while (r->next(m)) seen.push_back(m.topic->name);
  EXPECT_EQ(seen, (std::vector<std::string>{"/lidar", "/odom"}));
  r->set_topic_filter({"/nope"});
  EXPECT_FALSE(r->next(m));
  r->set_topic_filter({});
  int n = 0;
  while (r->next(m)) ++n;
  EXPECT_EQ(n, 13);
}

INSTANTIATE_TEST_SUITE_P(Distros, Sqlite3RoundTrip,
                         ::testing::Values(RosDistro::kHumble, RosDistro::kJazzy),
                         [](const auto& info) {
                           return info.param == RosDistro::kHumble ? "Humble" : "Jazzy";
                         });

TEST(Sqlite3Storage, IterationUsesTheTimestampIndexWithoutSorting) {
  TempDir dir;
  const std::string db = dir / "b.db3";
  write_sample(db, RosDistro::kHumble);
  const auto plan = query_strings(db,
                                  "EXPLAIN QUERY PLAN SELECT timestamp, topic_id, data FROM "
                                  "messages WHERE timestamp >= 0 ORDER BY timestamp, id");
  ASSERT_FALSE(plan.empty());
  std::string all;
  for (const auto& p : plan) all += p + "\n";
  EXPECT_NE(all.find("timestamp_idx"), std::string::npos) << all;
  EXPECT_EQ(all.find("TEMP B-TREE"), std::string::npos) << all;
}

TEST(Sqlite3Storage, WriterRejectsMisuse) {
  TempDir dir;
  Sqlite3Writer w(dir / "b.db3", RosDistro::kJazzy);
  w.add_topic(topic("/a", "std_msgs/msg/String"), "");
  w.add_topic(topic("/a", "std_msgs/msg/String"), "");  // same declaration again: fine
  EXPECT_THROW(w.add_topic(topic("/a", "std_msgs/msg/Int32"), ""), BagError);
  EXPECT_THROW(w.write("/b", 1, cdr_payload(1, 0)), BagError);
  w.close();
  EXPECT_THROW(w.write("/a", 1, cdr_payload(1, 0)), BagError);
  EXPECT_THROW(Sqlite3Writer(dir / "b.db3", RosDistro::kJazzy), BagError);  // exists
}

TEST(Sqlite3Storage, MetadataTableHoldsTheYaml) {
  TempDir dir;
  const std::string db = dir / "b.db3";
  {
    Sqlite3Writer w(db, RosDistro::kHumble);
    w.close("rosbag2_bagfile_information:\n  version: 5\n", 5);
  }
  EXPECT_EQ(query_strings(db, "SELECT metadata_version FROM metadata"),
            std::vector<std::string>{"5"});
  auto r = Sqlite3Reader::open(db);
  EXPECT_EQ(r->stored_metadata_yaml(), "rosbag2_bagfile_information:\n  version: 5\n");
  EXPECT_EQ(r->start_time_ns(), 0);
  BagMessageView m;
  EXPECT_FALSE(r->next(m));
}

TEST(Sqlite3Storage, ReadsRealRosbag2HumbleBag) {
  const std::string path = std::string(FRLIO_SHARED_DATA_DIR) +
                           "/nebula-velodyne-vlp16/vlp16_bag/1673400471837873222_0.db3";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent";
  auto r = Sqlite3Reader::open(path);
  EXPECT_EQ(r->schema_version(), 3);
  EXPECT_EQ(r->ros_distro(), "humble");
  ASSERT_EQ(r->topics().size(), 1u);
  EXPECT_EQ(r->topics()[0].name, "/velodyne_packets");
  EXPECT_EQ(r->topics()[0].type, "velodyne_msgs/msg/VelodyneScan");
  EXPECT_EQ(r->topics()[0].message_count, 4u);
  EXPECT_EQ(r->start_time_ns(), 1673400471837873222);
  EXPECT_EQ(r->end_time_ns() - r->start_time_ns(), 300143486);  // = metadata.yaml duration
  BagMessageView m;
  std::vector<size_t> sizes;
  while (r->next(m)) {
    sizes.push_back(m.data.size());
    ASSERT_GE(m.data.size(), 4u);
    EXPECT_EQ(m.data[0], 0x00);
    EXPECT_EQ(m.data[1], 0x01);  // CDR little endian
  }
  EXPECT_EQ(sizes, (std::vector<size_t>{183648, 183648, 183648, 182432}));
  EXPECT_TRUE(r->issues().empty());
}

TEST(Sqlite3Storage, OldBagWithoutSchemaTableOrQosColumn) {
  TempDir dir;
  const std::string db = dir / "old.db3";
  exec(db,
       "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
       "serialization_format TEXT NOT NULL);"
       "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
       "timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
       "INSERT INTO topics VALUES (1, '/chatter', 'std_msgs/msg/String', 'cdr');"
       "INSERT INTO messages VALUES (1, 1, 20, x'0001000003000000686900');"
       "INSERT INTO messages VALUES (2, 1, 10, x'0001000003000000796f00');");
  auto r = Sqlite3Reader::open(db);
  EXPECT_EQ(r->schema_version(), 0);
  ASSERT_EQ(r->topics().size(), 1u);
  EXPECT_EQ(r->topics()[0].offered_qos_profiles, "");
  BagMessageView m;
  ASSERT_TRUE(r->next(m));
  EXPECT_EQ(m.log_time_ns, 10);  // sorted even without the index
  EXPECT_EQ(m.data.size(), 11u);
  ASSERT_TRUE(r->next(m));
  EXPECT_EQ(m.log_time_ns, 20);
  EXPECT_FALSE(r->next(m));
}

TEST(Sqlite3Storage, ShortBlobAndUnknownTopicAreIssuesNotCrashes) {
  TempDir dir;
  const std::string db = dir / "b.db3";
  write_sample(db, RosDistro::kHumble);
  exec(db,
       "INSERT INTO messages (topic_id, timestamp, data) VALUES (1, 1001, x'0001');"
       "INSERT INTO messages (topic_id, timestamp, data) VALUES (42, 1002, x'00010000');");
  auto r = Sqlite3Reader::open(db);
  BagMessageView m;
  int n = 0;
  while (r->next(m)) ++n;
  EXPECT_EQ(n, 13);
  ASSERT_EQ(r->issues().size(), 2u);
  EXPECT_NE(r->issues()[0].problem.find("unknown topic id 42"), std::string::npos);
  EXPECT_NE(r->issues()[1].problem.find("2 bytes, shorter than the 4-byte CDR header"),
            std::string::npos);
  EXPECT_EQ(r->issues()[1].topic, "/imu");
  EXPECT_EQ(r->issues()[1].file, db);
}

TEST(Sqlite3Storage, NotABagOrGarbageIsBagErrorNamingTheFile) {
  TempDir dir;
  const std::string garbage = dir / "garbage.db3";
  std::ofstream(garbage) << "this is not sqlite at all, just some text that is long enough";
  try {
    Sqlite3Reader::open(garbage);
    FAIL() << "expected BagError";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find(garbage), std::string::npos) << e.what();
  }
  const std::string other = dir / "other.db3";
  exec(other, "CREATE TABLE foo(x);");
  EXPECT_THROW(Sqlite3Reader::open(other), BagError);
  EXPECT_THROW(Sqlite3Reader::open(dir / "missing.db3"), BagError);
}

TEST(Sqlite3Storage, TruncatedFilesNeverCrash) {
  TempDir dir;
  const std::string db = dir / "big.db3";
  {
    Sqlite3Writer w(db, RosDistro::kJazzy);
    w.add_topic(topic("/a", "std_msgs/msg/ByteMultiArray"), "");
    for (int i = 0; i < 200; ++i) w.write("/a", i, cdr_payload(3000, uint8_t(i)));
    w.close();
  }
  const auto size = std::filesystem::file_size(db);
  for (const double fraction : {0.02, 0.1, 0.35, 0.6, 0.9, 0.999}) {
    const std::string cut = dir / ("cut" + std::to_string(int(fraction * 1000)) + ".db3");
    std::filesystem::copy_file(db, cut);
    std::filesystem::resize_file(cut, static_cast<uintmax_t>(size * fraction));
    try {
      auto r = Sqlite3Reader::open(cut);
      BagMessageView m;
      int n = 0;
      while (r->next(m)) {
        ASSERT_EQ(m.data.size(), 3004u);
        ++n;
      }
      // Whatever was read is intact; when messages are lost the reader must say why.
      // (A cut inside the last, partly unused page may lose nothing.)
      std::printf("cut at %.3f: %d of 200 read, %zu issue(s)\n", fraction, n, r->issues().size());
      ASSERT_FALSE(r->issues().empty());
      EXPECT_NE(r->issues().front().problem.find("file is truncated"), std::string::npos);
      if (fraction >= 0.35) {
        EXPECT_GT(n, 0) << "pages before the cut stay readable";
      }
      if (n < 200) {
        ASSERT_FALSE(r->issues().empty()) << fraction;
        EXPECT_EQ(r->issues().back().file, cut);
      }
    } catch (const BagError& e) {
      std::printf("cut at %.3f: BagError %s\n", fraction, e.what());
      EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace frlio::io::rosbag2
