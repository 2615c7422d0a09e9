// Preprocessor: each stage's count on crafted points, stage order, scan end from the raw points.
#include "core/input/preprocessor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace frlio::core {
namespace {

LidarPoint pt(float x, float y, float z, int64_t t, uint8_t line = 0, uint8_t tag = 0) {
  LidarPoint p;
  p.x_m = x;
  p.y_m = y;
  p.z_m = z;
  p.t_ns = t;
  p.line = line;
  p.tag = tag;
  return p;
}

PreprocessParams no_decimation() {
  PreprocessParams p;
  p.point_filter_num = 1;
  p.blind_m = 0.5;
  return p;
}

TEST(Preprocessor, LivoxTagBits) {
  EXPECT_TRUE(livox_tag_ok(0x00));
  EXPECT_TRUE(livox_tag_ok(0x10));
  EXPECT_TRUE(livox_tag_ok(0x1F));  // low confidence bits are ignored
  EXPECT_FALSE(livox_tag_ok(0x20));
  EXPECT_FALSE(livox_tag_ok(0x30));
  EXPECT_FALSE(livox_tag_ok(0xE0 | 0x20));
}

TEST(Preprocessor, EachStageCountsWhatItDrops) {
  LidarScan in;
  int64_t t = 1000;
  auto add = [&](LidarPoint p) { in.points.push_back(p); };
  add(pt(2, 0, 0, t++));                                        // kept
  add(pt(std::numeric_limits<float>::quiet_NaN(), 0, 0, t++));  // invalid
  add(pt(std::numeric_limits<float>::infinity(), 0, 0, t++));   // invalid
  add(pt(1e6f, 0, 0, t++));                                     // invalid (absurd)
  add(pt(3, 0, 0, t++, 4));                                     // line 4 >= scan_line 4
  add(pt(3, 1, 0, t++, 3, 0x20));                               // tag return bits 10
  add(pt(3, 2, 0, t++, 3, 0x10));                               // kept (second return ok)
  add(pt(3, 2, 0, t++, 3, 0x10));                               // duplicate of previous
  add(pt(0.3f, 0.3f, 0, t++));                                  // blind: r = 0.42 <= 0.5
  add(pt(0.5f, 0, 0, t++));                                     // blind: r == blind
  add(pt(0.51f, 0, 0, t++));                                    // kept
  Preprocessor pre(no_decimation());
  LidarScan out;
  const PreprocessStats st = pre.process(in, out);
  EXPECT_EQ(st.input, 11);
  EXPECT_EQ(st.invalid, 3);
  EXPECT_EQ(st.line_tag, 2);
  EXPECT_EQ(st.duplicate, 1);
  EXPECT_EQ(st.decimated, 0);
  EXPECT_EQ(st.blind, 2);
  EXPECT_EQ(st.voxel, 0);
  EXPECT_EQ(st.output, 3);
  ASSERT_EQ(out.points.size(), 3u);
  EXPECT_EQ(out.points[0].x_m, 2.0f);
  EXPECT_EQ(out.points[1].y_m, 2.0f);
  EXPECT_EQ(out.points[2].x_m, 0.51f);
  EXPECT_EQ(st.input, st.invalid + st.line_tag + st.duplicate + st.decimated + st.blind + st.voxel +
                          st.output);
}

TEST(Preprocessor, NonLivoxIgnoresLineAndTag) {
  LidarScan in;
  in.points = {pt(2, 0, 0, 1, 15, 0x30), pt(3, 0, 0, 2, 40, 0x20)};
  PreprocessParams p = no_decimation();
  p.lidar_type = LidarType::kVelodyne;
  LidarScan out;
  EXPECT_EQ(Preprocessor(p).process(in, out).output, 2);
}

TEST(Preprocessor, DecimationKeepsEveryNthValidPointStartingWithTheFirst) {
  LidarScan in;
  for (int i = 0; i < 10; ++i) in.points.push_back(pt(2.0f + i, 0, 0, 100 + i));
  in.points.insert(in.points.begin() + 3, pt(9, 9, 9, 103, 5));  // invalid line: not counted
  PreprocessParams p = no_decimation();
  p.point_filter_num = 3;
  LidarScan out;
  const PreprocessStats st = Preprocessor(p).process(in, out);
  EXPECT_EQ(st.line_tag, 1);
  EXPECT_EQ(st.decimated, 6);
  ASSERT_EQ(out.points.size(), 4u);  // valid indices 0, 3, 6, 9
  EXPECT_EQ(out.points[0].x_m, 2.0f);
  EXPECT_EQ(out.points[1].x_m, 5.0f);
  EXPECT_EQ(out.points[2].x_m, 8.0f);
  EXPECT_EQ(out.points[3].x_m, 11.0f);
}

TEST(Preprocessor, ScanEndComesFromMaxRawTimeNotLastKeptPoint) {
  LidarScan in;
  in.start_ns = 0;  // stale values from the caller must not survive
  in.end_ns = 0;
  for (int i = 0; i < 9; ++i) in.points.push_back(pt(2.0f + i, 0, 0, 5000 + 10 * i));
  in.points.push_back(pt(0.1f, 0, 0, 6000));  // last point in blind zone
  PreprocessParams p = no_decimation();
  p.point_filter_num = 4;
  LidarScan out;
  Preprocessor(p).process(in, out);
  EXPECT_EQ(out.start_ns, 5000);
  EXPECT_EQ(out.end_ns, 6000);
  EXPECT_LT(out.points.back().t_ns, out.end_ns);
}

TEST(Preprocessor, VoxelStageMergesAndStaysTimeSorted) {
  LidarScan in;
  // Two voxels of 1 m: points 0,2 in [2,3)^3... 1 and 3 in [5,6)^3, interleaved in time.
  in.points = {pt(2.1f, 0.1f, 0.1f, 10), pt(5.5f, 0.5f, 0.5f, 20), pt(2.6f, 0.4f, 0.6f, 30),
               pt(5.9f, 0.9f, 0.9f, 40)};
  PreprocessParams p = no_decimation();
  p.voxel_size_m = 1.0;
  LidarScan out;
  const PreprocessStats st = Preprocessor(p).process(in, out);
  EXPECT_EQ(st.voxel, 2);
  ASSERT_EQ(out.points.size(), 2u);
  EXPECT_EQ(out.points[0].t_ns, 20);  // (5.5,.5,.5) is the centre of its voxel
  EXPECT_EQ(out.points[1].t_ns, 30);  // (2.6,.4,.6) is nearer (2.5,.5,.5) than (2.1,.1,.1)
  EXPECT_EQ(out.end_ns, 40);
}

TEST(Preprocessor, EmptyScanKeepsCallerTimes) {
  LidarScan in;
  in.start_ns = 7;
  in.end_ns = 9;
  LidarScan out;
  const PreprocessStats st = Preprocessor().process(in, out);
  EXPECT_EQ(st.output, 0);
  EXPECT_EQ(out.start_ns, 7);
  EXPECT_EQ(out.end_ns, 9);
}

TEST(Preprocessor, RejectsBadParamsAndAliasing) {
  PreprocessParams p;
  p.point_filter_num = 0;
  EXPECT_THROW(Preprocessor{p}, std::invalid_argument);
  p = {};
  p.blind_m = -1;
  EXPECT_THROW(Preprocessor{p}, std::invalid_argument);
  p = {};
  p.scan_line = 0;
  EXPECT_THROW(Preprocessor{p}, std::invalid_argument);
  LidarScan s;
  EXPECT_THROW(Preprocessor().process(s, s), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::core
