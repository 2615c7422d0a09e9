// Slow sweep (label `slow`): each real ROS 1 bag cut at every top-level record boundary, inside
// every record header and in the middle of every record's data; each cut must read at least the
// messages of the chunks completed before it, all identical to the intact bag's, with an issue
// naming the file and offset.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/rosbag2/ros1_reader.hpp"
#include "ros1_bag_support.hpp"
#include "temp_dir.hpp"

namespace frlio::io::rosbag2 {
namespace {

class Ros1TruncationSweep : public ::testing::TestWithParam<const char*> {};

TEST_P(Ros1TruncationSweep, EveryRecordBoundaryAndMidRecord) {
  const std::string path = std::string(FRLIO_SHARED_DATA_DIR) + "/" + GetParam();
  if (!Ros1Reader::available()) GTEST_SKIP() << "built without ROS 1";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  test::TempDir tmp;
  const std::vector<uint8_t> bytes = test::read_all_bytes(path);
  const auto records = test::top_records(bytes);
  const auto intact = test::sorted_intact(path);
  size_t cuts = 0;
  for (const test::TopRecord& r : records) {
    for (size_t cut : {r.offset, r.header_at + 9, r.data_at + (r.end - r.data_at) / 2}) {
      if (cut <= 13 || cut >= bytes.size()) continue;
      test::expect_cut_reads_its_prefix(path, bytes, records, intact, cut, tmp.str());
      ++cuts;
    }
  }
  RecordProperty("cuts", static_cast<int>(cuts));
  EXPECT_GT(cuts, records.size());
}

INSTANTIATE_TEST_SUITE_P(RealBags, Ros1TruncationSweep,
                         ::testing::Values("robot_localization/test3_ardrone_2014-10-02.bag",
                                           "robot_localization/test1_xsens_stereo_2014.bag",
                                           "robot_localization/test1_husky_gps_2018.bag",
                                           "ouster-sdk/bag/512x10_raw.bag"));

}  // namespace
}  // namespace frlio::io::rosbag2
