// metadata.yaml: real rosbag2 file, v5/v9 emit-parse round trips, malformed documents.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "io/rosbag2/bag_metadata.hpp"

namespace frlio::io::rosbag2 {
namespace {

bool has_problem(const MetadataParseResult& r, const std::string& needle) {
  for (const std::string& p : r.problems) {
    if (p.find(needle) != std::string::npos) return true;
  }
  return false;
}

BagMetadata sample(int version) {
  BagMetadata m;
  m.version = version;
  m.storage_identifier = "sqlite3";
  m.starting_time_ns = 1'700'000'000'123'456'789;
  m.duration_ns = 2'500'000'000;
  TopicInfo imu{"/livox/imu", "sensor_msgs/msg/Imu",
                "cdr",        default_offered_qos_profiles(),
                "RIHS01_abc", 500};
  TopicInfo lidar{"/livox/lidar", "livox_ros_driver2/msg/CustomMsg", "cdr", "", "", 25};
  m.topics = {imu, lidar};
  m.message_count = 525;
  m.relative_file_paths = {"bag_0.db3", "bag_1.db3"};
  m.files = {{"bag_0.db3", m.starting_time_ns, 1'000'000'000, 300},
             {"bag_1.db3", m.starting_time_ns + 1'000'000'000, 1'500'000'000, 225}};
  m.custom_data = {{"vehicle", "quad: 1"}};
  m.ros_distro = version >= 9 ? "jazzy" : "humble";
  return m;
}

TEST(BagMetadata, ParsesRealRosbag2HumbleFile) {
  const std::string path =
      std::string(FRLIO_SHARED_DATA_DIR) + "/nebula-velodyne-vlp16/vlp16_bag/metadata.yaml";
  std::ifstream in(path);
  if (!in) GTEST_SKIP() << "shared data absent: " << path;
  std::stringstream text;
  text << in.rdbuf();
  const MetadataParseResult r = parse_metadata_yaml(text.str());
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  EXPECT_EQ(r.metadata.version, 5);
  EXPECT_EQ(r.metadata.storage_identifier, "sqlite3");
  EXPECT_EQ(r.metadata.duration_ns, 300143486);
  EXPECT_EQ(r.metadata.starting_time_ns, 1673400471837873222);
  EXPECT_EQ(r.metadata.message_count, 4u);
  ASSERT_EQ(r.metadata.topics.size(), 1u);
  EXPECT_EQ(r.metadata.topics[0].name, "/velodyne_packets");
  EXPECT_EQ(r.metadata.topics[0].type, "velodyne_msgs/msg/VelodyneScan");
  EXPECT_EQ(r.metadata.topics[0].message_count, 4u);
  ASSERT_EQ(r.metadata.files.size(), 1u);
  EXPECT_EQ(r.metadata.files[0].path, "1673400471837873222_0.db3");
  EXPECT_EQ(r.metadata.relative_file_paths, std::vector<std::string>{"1673400471837873222_0.db3"});
}

void expect_round_trip(int version) {
  const BagMetadata m = sample(version);
  const std::string yaml = emit_metadata_yaml(m);
  const MetadataParseResult r = parse_metadata_yaml(yaml);
  ASSERT_TRUE(r.ok) << yaml;
  EXPECT_TRUE(r.problems.empty()) << r.problems.front() << "\n" << yaml;
  const BagMetadata& p = r.metadata;
  EXPECT_EQ(p.version, version);
  EXPECT_EQ(p.starting_time_ns, m.starting_time_ns);
  EXPECT_EQ(p.duration_ns, m.duration_ns);
  EXPECT_EQ(p.message_count, m.message_count);
  ASSERT_EQ(p.topics.size(), 2u);
  EXPECT_EQ(p.topics[0].name, "/livox/imu");
  EXPECT_EQ(p.topics[1].type, "livox_ros_driver2/msg/CustomMsg");
  EXPECT_EQ(p.topics[0].message_count, 500u);
  EXPECT_EQ(p.topics[0].type_description_hash, version >= 7 ? "RIHS01_abc" : "");
  EXPECT_EQ(p.relative_file_paths, m.relative_file_paths);
  ASSERT_EQ(p.files.size(), 2u);
  EXPECT_EQ(p.files[1].starting_time_ns, m.files[1].starting_time_ns);
  EXPECT_EQ(p.files[1].message_count, 225u);
  EXPECT_EQ(p.ros_distro, version >= 8 ? m.ros_distro : "");
  // The QoS profile keeps its integer codes in both layouts.
  const std::string& qos = p.topics[0].offered_qos_profiles;
  EXPECT_NE(qos.find("reliability: 1"), std::string::npos) << qos;
  EXPECT_NE(qos.find("sec: 9223372036"), std::string::npos) << qos;
  if (version >= 6) {
    ASSERT_EQ(p.custom_data.size(), 1u);
    EXPECT_EQ(p.custom_data[0].second, "quad: 1");
  }
}

TEST(BagMetadata, HumbleV5RoundTrip) {
  expect_round_trip(5);
  const std::string yaml = emit_metadata_yaml(sample(5));
  // v5 has neither the hash, custom_data nor ros_distro, and QoS is one string.
  EXPECT_EQ(yaml.find("type_description_hash"), std::string::npos);
  EXPECT_EQ(yaml.find("custom_data"), std::string::npos);
  EXPECT_EQ(yaml.find("ros_distro"), std::string::npos);
  EXPECT_NE(yaml.find("offered_qos_profiles: \"- history: 1\\n  depth: 10"), std::string::npos)
      << yaml;
}

TEST(BagMetadata, JazzyV9RoundTrip) {
  expect_round_trip(9);
  const std::string yaml = emit_metadata_yaml(sample(9));
  EXPECT_NE(yaml.find("ros_distro: jazzy"), std::string::npos);
  // v9: QoS as a YAML list under the key.
  EXPECT_NE(yaml.find("offered_qos_profiles:\n          - history: 1"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("offered_qos_profiles: []"), std::string::npos) << yaml;
}

TEST(BagMetadata, IntermediateVersionsRoundTrip) {
  for (int v = 6; v <= 8; ++v) expect_round_trip(v);
}

TEST(BagMetadata, QuotesStringsThatYamlWouldMisread) {
  BagMetadata m = sample(9);
  m.topics[0].name = "/weird: \"name\"\n#x";
  m.topics[1].name = "true";
  const MetadataParseResult r = parse_metadata_yaml(emit_metadata_yaml(m));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.metadata.topics[0].name, m.topics[0].name);
  EXPECT_EQ(r.metadata.topics[1].name, "true");
}

TEST(BagMetadata, WrongTypesAndMissingKeysAreReported) {
  const std::string yaml =
      "rosbag2_bagfile_information:\n"
      "  version: nine\n"
      "  duration: 5\n"
      "  starting_time:\n    nanoseconds_since_epoch: -7\n"
      "  message_count: [1, 2]\n"
      "  topics_with_message_count:\n"
      "    - topic_metadata: {name: /a}\n"
      "      message_count: -3\n"
      "    - 17\n"
      "  relative_file_paths: {a: b}\n"
      "  files:\n    - path: [x]\n";
  const MetadataParseResult r = parse_metadata_yaml(yaml);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(has_problem(r, ".version: 'nine' is not a valid integer"));
  EXPECT_TRUE(has_problem(r, ".storage_identifier: missing"));
  EXPECT_TRUE(has_problem(r, ".duration: expected a map"));
  EXPECT_TRUE(has_problem(r, "nanoseconds_since_epoch: negative"));
  EXPECT_TRUE(has_problem(r, ".message_count: expected an integer, got a list"));
  EXPECT_TRUE(has_problem(r, "topics_with_message_count[0].message_count: '-3'"));
  EXPECT_TRUE(has_problem(r, "topics_with_message_count[0].topic_metadata.type: missing"));
  EXPECT_TRUE(has_problem(r, "topics_with_message_count[1]: expected a map"));
  EXPECT_TRUE(has_problem(r, "relative_file_paths: expected a list"));
  EXPECT_TRUE(has_problem(r, "files[0].path: expected a string"));
  EXPECT_EQ(r.metadata.topics.size(), 2u);
  EXPECT_EQ(r.metadata.topics[0].name, "/a");
}

TEST(BagMetadata, AbsurdCountsAreReportedNotTrusted) {
  BagMetadata m = sample(5);
  m.message_count = 18'000'000'000'000'000'000u;  // sum of topics is 525
  MetadataParseResult r = parse_metadata_yaml(emit_metadata_yaml(m));
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(has_problem(r, "topic message counts sum to 525 but message_count is"));
  r = parse_metadata_yaml(
      "rosbag2_bagfile_information:\n  message_count: 999999999999999999999999\n  version: 5\n");
  EXPECT_TRUE(has_problem(r, "message_count: '999999999999999999999999' is not a valid"));
  r = parse_metadata_yaml("rosbag2_bagfile_information:\n  version: 4000\n");
  EXPECT_TRUE(has_problem(r, "outside the known range"));
}

TEST(BagMetadata, NotMetadataAtAll) {
  for (const std::string text :
       {"", "[1, 2", "just a string", "other_root: {a: 1}", "rosbag2_bagfile_information: 3",
        "{{{{{{{{{{{{{{{{", "\x01\xff"}) {
    const MetadataParseResult r = parse_metadata_yaml(text);
    EXPECT_FALSE(r.ok) << text;
    EXPECT_FALSE(r.problems.empty()) << text;
  }
}

}  // namespace
}  // namespace frlio::io::rosbag2
