// CsvRowWriter reuses a column's text when its value repeats the row above: the bytes must be
// append_csv_row's for every row, whatever repeats, including values equal by == but not
// bit for bit (0 and -0), NaN, infinities and subnormals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "sim/trace.hpp"

namespace servopneu::sim {
namespace {

TEST(CsvRowWriter, WritesTheBytesOfAppendCsvRowWhateverRepeats) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<double>> rows = {
      {0.0, 1.5, -2.0, 0.1, nan, 1e-310},
      {0.0, 1.5, -2.0, 0.1, nan, 1e-310},
      {-0.0, 1.5, -2.0, 0.30000000000000004, nan, 1e-310},
      {-0.0, inf, -inf, 0.3, 2.0, -1e-310},
      {0.0, inf, -inf, 0.3, 2.0, -1e-310},
      {0.0, 1.5, 123456789.0, 1e21, 5e-324, 2.5}};
  CsvRowWriter writer;
  std::string reused;
  std::string formatted;
  for (const auto& row : rows) {
    writer.append(reused, row.data(), row.size());
    append_csv_row(formatted, row.data(), row.size());
    ASSERT_EQ(reused, formatted);
  }
  EXPECT_NE(reused.find("-0,"), std::string::npos);  // -0 after 0 is not the text of 0
}

TEST(CsvRowWriter, RandomRowsWithRepeatsMatchAppendCsvRow) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> value(-1e3, 1e3);
  std::vector<double> row(9, 0.0);
  CsvRowWriter writer;
  std::string reused;
  std::string formatted;
  for (int r = 0; r < 2000; ++r) {
    for (auto& x : row)
      if (random() % 3 == 0) x = value(random);  // two thirds repeat the row above
    writer.append(reused, row.data(), row.size());
    append_csv_row(formatted, row.data(), row.size());
  }
  EXPECT_EQ(reused, formatted);
}

TEST(CsvRowWriter, AnotherWidthStartsAfresh) {
  CsvRowWriter writer;
  std::string reused;
  std::string formatted;
  const std::vector<double> wide = {1.0, 2.0, 3.0};
  const std::vector<double> narrow = {1.0, 7.0};
  writer.append(reused, wide.data(), wide.size());
  writer.append(reused, narrow.data(), narrow.size());
  append_csv_row(formatted, wide.data(), wide.size());
  append_csv_row(formatted, narrow.data(), narrow.size());
  EXPECT_EQ(reused, formatted);
}

}  // namespace
}  // namespace servopneu::sim
