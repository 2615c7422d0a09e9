// PCD writer/reader: hand-built headers and byte layouts, round trips, corrupt files.
#include "io/files/pcd.hpp"

#include <cstring>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/files/file_error.hpp"
#include "temp_dir.hpp"

namespace frlio::io {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& path) {
  try {
    read_pcd(path);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

PcdCloud sample_cloud(bool with_intensity) {
  PcdCloud cloud;
  for (int i = 0; i < 1000; ++i) {
    cloud.points.emplace_back(0.001f * i, -1.5f * i, 1e6f / (i + 1));
    if (with_intensity) cloud.intensity.push_back(static_cast<float>(i % 256));
  }
  return cloud;
}

TEST(Pcd, BinaryRoundTripIsExact) {
  testing::TempDir dir;
  for (bool with_intensity : {false, true}) {
    const PcdCloud cloud = sample_cloud(with_intensity);
    const std::string path = dir.file("b.pcd");
    write_pcd(path, cloud, PcdFormat::kBinary);
    const PcdCloud back = read_pcd(path);
    EXPECT_EQ(back.points, cloud.points);
    EXPECT_EQ(back.intensity, cloud.intensity);
  }
}

TEST(Pcd, AsciiRoundTripIsExact) {
  testing::TempDir dir;
  const PcdCloud cloud = sample_cloud(true);
  const std::string path = dir.file("a.pcd");
  write_pcd(path, cloud, PcdFormat::kAscii);
  const PcdCloud back = read_pcd(path);
  EXPECT_EQ(back.points, cloud.points);  // %.9g round-trips float exactly
  EXPECT_EQ(back.intensity, cloud.intensity);
}

TEST(Pcd, BinaryLayoutMatchesHandBuiltBytes) {
  testing::TempDir dir;
  PcdCloud cloud;
  cloud.points = {Eigen::Vector3f(1, 2, 3)};
  cloud.intensity = {7};
  const std::string path = dir.file("one.pcd");
  write_pcd(path, cloud);
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
      "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA binary\n";
  ASSERT_EQ(text.size(), header.size() + 16);
  EXPECT_EQ(text.substr(0, header.size()), header);
  // 1.0f = 0x3f800000 little-endian.
  EXPECT_EQ(static_cast<uint8_t>(text[header.size() + 3]), 0x3f);
  EXPECT_EQ(static_cast<uint8_t>(text[header.size() + 2]), 0x80);
}

TEST(Pcd, ReadsForeignFieldOrderTypesAndExtraFields) {
  testing::TempDir dir;
  // Fields: intensity as U1, extra 'ring' U2 count 1, x y z as F8, padding field _ with count 3.
  std::string file =
      "VERSION .7\nFIELDS intensity ring x y z _\nSIZE 1 2 8 8 8 1\nTYPE U U F F F U\n"
      "COUNT 1 1 1 1 1 3\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    const uint8_t intensity = static_cast<uint8_t>(200 + i);
    const uint16_t ring = 9;
    const double xyz[3] = {0.5 + i, -2.25, 1e-3};
    const uint8_t pad[3] = {1, 2, 3};
    file.append(reinterpret_cast<const char*>(&intensity), 1);
    file.append(reinterpret_cast<const char*>(&ring), 2);
    file.append(reinterpret_cast<const char*>(xyz), 24);
    file.append(reinterpret_cast<const char*>(pad), 3);
  }
  const PcdCloud cloud = read_pcd(dir.write("foreign.pcd", file));
  ASSERT_EQ(cloud.points.size(), 2u);
  EXPECT_EQ(cloud.points[1], Eigen::Vector3f(1.5f, -2.25f, 1e-3f));
  EXPECT_EQ(cloud.intensity[0], 200.0f);
  EXPECT_EQ(cloud.intensity[1], 201.0f);
}

TEST(Pcd, CorruptFilesGiveClearErrors) {
  testing::TempDir dir;
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000\nHEIGHT 1\n";
  EXPECT_THAT(error_of(dir.write("trunc.pcd", head + "POINTS 1000000000\nDATA binary\nabc")),
              HasSubstr("truncated file"));
  EXPECT_THAT(error_of(dir.write("comp.pcd", head + "DATA binary_compressed\n")),
              HasSubstr("binary_compressed is not supported"));
  EXPECT_THAT(error_of(dir.write("nodata.pcd", head)), HasSubstr("no DATA line"));
  EXPECT_THAT(error_of(dir.write("mismatch.pcd", head + "POINTS 3\nDATA ascii\n")),
              HasSubstr("POINTS 3 != WIDTH*HEIGHT"));
  EXPECT_THAT(error_of(dir.write(
                  "noxyz.pcd", "FIELDS a b\nSIZE 4 4\nTYPE F F\nWIDTH 0\nPOINTS 0\nDATA ascii\n")),
              HasSubstr("no x/y/z"));
  EXPECT_THAT(error_of(dir.write("type.pcd",
                                 "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 0\n"
                                 "POINTS 0\nDATA ascii\n")),
              HasSubstr("unsupported TYPE/SIZE"));
  const std::string ascii = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nDATA ascii\n";
  EXPECT_THAT(error_of(dir.write("few.pcd", ascii + "1 2 3\n")), HasSubstr("header promises 2"));
  EXPECT_THAT(error_of(dir.write("bad.pcd", ascii + "1 2 3\n1 x 3\n")),
              HasSubstr("bad.pcd:8: bad value 'x' for field y"));
  EXPECT_THAT(error_of(dir.write("cols.pcd", ascii + "1 2 3 4\n")),
              HasSubstr("expected 3 values, found 4"));
}

TEST(Pcd, RejectsMismatchedIntensity) {
  testing::TempDir dir;
  PcdCloud cloud = sample_cloud(false);
  cloud.intensity = {1.0f};
  EXPECT_THROW(write_pcd(dir.file("x.pcd"), cloud), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::io
