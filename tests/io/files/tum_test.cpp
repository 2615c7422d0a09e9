// TUM reader/writer: exact stamps, normalisation, error messages with file:line, round trips.
#include "io/files/tum.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/files/file_error.hpp"
#include "io/files/text_number.hpp"
#include "temp_dir.hpp"

namespace frlio::io {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& path) {
  try {
    read_tum(path);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TumText, SecondsParseExactlyToNanoseconds) {
  EXPECT_EQ(detail::parse_seconds_to_ns("1700000000.123456789"), 1700000000123456789LL);
  EXPECT_EQ(detail::parse_seconds_to_ns("0.5"), 500000000LL);
  EXPECT_EQ(detail::parse_seconds_to_ns("12"), 12000000000LL);
  EXPECT_EQ(detail::parse_seconds_to_ns("-1.25"), -1250000000LL);
  EXPECT_EQ(detail::parse_seconds_to_ns(".000000001"), 1LL);
  EXPECT_EQ(detail::parse_seconds_to_ns("1.0000000015"), 1000000002LL);  // 10th digit rounds
  EXPECT_EQ(detail::parse_seconds_to_ns("1.5e3"), 1500000000000LL);
  EXPECT_FALSE(detail::parse_seconds_to_ns("1.2.3"));
  EXPECT_FALSE(detail::parse_seconds_to_ns("abc"));
  EXPECT_FALSE(detail::parse_seconds_to_ns("nan"));
  EXPECT_FALSE(detail::parse_seconds_to_ns("99999999999.0"));
}

TEST(TumText, NanosecondsFormatWithNineDecimals) {
  char buffer[32];
  EXPECT_EQ(detail::format_ns_as_seconds(1700000000123456789LL, buffer), "1700000000.123456789");
  EXPECT_EQ(detail::format_ns_as_seconds(-1, buffer), "-0.000000001");
  EXPECT_EQ(detail::format_ns_as_seconds(0, buffer), "0.000000000");
}

TEST(Tum, ReadsCommentsSeparatorsAndNormalisesQuaternions) {
  testing::TempDir dir;
  const std::string path = dir.write("a.tum",
                                     "# timestamp tx ty tz qx qy qz qw\n"
                                     "\n"
                                     "1.0 1 2 3 0 0 0 2\n"
                                     "1.5\t4,5 6 0 0 3 4\r\n");
  const auto poses = read_tum(path);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].t_ns, 1000000000);
  EXPECT_EQ(poses[0].p, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(poses[0].q.w(), 1.0);
  EXPECT_EQ(poses[1].t_ns, 1500000000);
  EXPECT_DOUBLE_EQ(poses[1].q.z(), 0.6);
  EXPECT_DOUBLE_EQ(poses[1].q.w(), 0.8);
}

TEST(Tum, ErrorsNameFileLineAndProblem) {
  testing::TempDir dir;
  EXPECT_THAT(error_of(dir.write("nan.tum", "1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n")),
              HasSubstr("nan.tum:2: non-finite x"));
  EXPECT_THAT(error_of(dir.write("short.tum", "# c\n1 0 0 0 0 0 1\n")),
              HasSubstr("short.tum:2: expected 8 fields"));
  EXPECT_THAT(error_of(dir.write("word.tum", "1 0 0 zero 0 0 0 1\n")),
              HasSubstr("word.tum:1: bad number for z 'zero'"));
  EXPECT_THAT(error_of(dir.write("q0.tum", "1 0 0 0 0 0 0 0\n")),
              HasSubstr("q0.tum:1: zero-norm quaternion"));
  EXPECT_THAT(
      error_of(dir.write("order.tum", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n")),
      HasSubstr("order.tum:2: timestamp 1.000000000 s is not after the previous 2.000000000"));
  EXPECT_THAT(error_of(dir.file("missing.tum")), HasSubstr("missing.tum: cannot open"));
}

TEST(Tum, LenientReadKeepsGoodLinesAndReportsBadOnes) {
  testing::TempDir dir;
  const auto result = read_tum_lenient(
      dir.write("mixed.tum", "1 0 0 0 0 0 0 1\nbroken\n3 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n"));
  ASSERT_EQ(result.poses.size(), 3u);
  EXPECT_EQ(result.poses[2].t_ns, 2000000000);
  ASSERT_EQ(result.issues.size(), 2u);
  EXPECT_THAT(result.issues[0], HasSubstr("mixed.tum:2:"));
  EXPECT_THAT(result.issues[1], HasSubstr("mixed.tum:4: timestamp"));
}

TEST(Tum, WriteReadRoundTripIsBitExact) {
  testing::TempDir dir;
  std::vector<TumPose> poses;
  for (int i = 0; i < 50; ++i) {
    TumPose pose;
    pose.t_ns = 1700000000000000000LL + i * 4999999LL + 7;
    pose.p = Eigen::Vector3d(std::sin(i) * 1e3, 1.0 / (i + 3), -std::exp(i * 0.1));
    pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    poses.push_back(pose);
  }
  const std::string path = dir.file("rt.tum");
  write_tum(path, poses);
  const auto back = read_tum(path);
  ASSERT_EQ(back.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back[i].t_ns, poses[i].t_ns);
    EXPECT_EQ(back[i].p, poses[i].p);
    // Normalising an already-unit quaternion may change the last bit only.
    EXPECT_LT((back[i].q.coeffs() - poses[i].q.coeffs()).norm(), 1e-15);
  }
}

TEST(Tum, StreamingWriterCountsAndRejectsWriteAfterClose) {
  testing::TempDir dir;
  const std::string path = dir.file("stream.tum");
  TumWriter writer(path, /*write_header=*/false);
  writer.write(5, Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond::Identity());
  writer.write(10, Eigen::Vector3d(4, 5, 6), Eigen::Quaterniond::Identity());
  EXPECT_EQ(writer.count(), 2u);
  writer.close();
  EXPECT_THROW(writer.write(15, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()),
               FileError);
  const auto back = read_tum(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].t_ns, 10);
  EXPECT_EQ(format_tum_line(back[0]), "0.000000005 1 2 3 0 0 0 1");
  EXPECT_THROW(TumWriter(dir.file("no/such/dir.tum")), FileError);
}

}  // namespace
}  // namespace frlio::io
