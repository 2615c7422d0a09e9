// Numeric CSV reader/writer: header lookup, NaN cells, errors with file:line.
#include "io/files/csv.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/files/file_error.hpp"
#include "temp_dir.hpp"

namespace frlio::io {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& path) {
  try {
    read_csv(path);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Csv, ReadsColumnsByName) {
  testing::TempDir dir;
  const auto table = read_csv(dir.write("a.csv", "# comment\n t , vx,vy\n1,2.5,-3\n\n2,,1e-3\r\n"));
  ASSERT_EQ(table.columns, (std::vector<std::string>{"t", "vx", "vy"}));
  EXPECT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.column("vx")[0], 2.5);
  EXPECT_TRUE(std::isnan(table.column("vx")[1]));
  EXPECT_EQ(table.column("vy")[1], 1e-3);
  EXPECT_TRUE(table.has("t"));
  EXPECT_FALSE(table.find("vz"));
  EXPECT_THROW((void)table.column("vz"), std::out_of_range);
}

TEST(Csv, AcceptsSemicolonAndTabSeparators) {
  testing::TempDir dir;
  EXPECT_EQ(read_csv(dir.write("s.csv", "a;b\n1;2\n")).column("b")[0], 2.0);
  EXPECT_EQ(read_csv(dir.write("t.csv", "a\tb\n1\t2\n")).column("b")[0], 2.0);
}

TEST(Csv, ErrorsNameFileAndLine) {
  testing::TempDir dir;
  EXPECT_THAT(error_of(dir.write("n.csv", "a,b\n1,2\n3\n")),
              HasSubstr("n.csv:3: expected 2 cells"));
  EXPECT_THAT(error_of(dir.write("w.csv", "a,b\n1,two\n")),
              HasSubstr("w.csv:2: column 'b': not a number 'two'"));
  EXPECT_THAT(error_of(dir.write("d.csv", "a,a\n")), HasSubstr("duplicate column name 'a'"));
  EXPECT_THAT(error_of(dir.write("e.csv", "# only comment\n")), HasSubstr("no header row"));
}

TEST(Csv, WriterRoundTripsFullPrecision) {
  testing::TempDir dir;
  const std::string path = dir.file("rt.csv");
  {
    CsvWriter writer(path, {"t", "x"});
    writer.write_row({0.1, 1.0 / 3.0});
    writer.write_row({1e300, std::nan("")});
    EXPECT_THROW(writer.write_row({1.0}), std::invalid_argument);
    writer.close();
  }
  const auto table = read_csv(path);
  EXPECT_EQ(table.column("t")[0], 0.1);
  EXPECT_EQ(table.column("x")[0], 1.0 / 3.0);
  EXPECT_EQ(table.column("t")[1], 1e300);
  EXPECT_TRUE(std::isnan(table.column("x")[1]));
  CsvTable copy = table;
  write_csv(dir.file("copy.csv"), copy);
  EXPECT_EQ(read_csv(dir.file("copy.csv")).column("x")[0], 1.0 / 3.0);
}

}  // namespace
}  // namespace frlio::io
