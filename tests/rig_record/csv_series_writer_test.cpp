// CsvSeriesWriter: RFC 4180 quoting, exact round trip of doubles, NaN as an
// empty field, row width checked against the header.
#include "rig/record/csv_series_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "test_files.hpp"

namespace rig::record {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CsvSeriesWriter, WritesHeaderAndRows) {
  const auto path = testing::scratch_dir() / "h.csv";
  {
    CsvSeriesWriter w(path, {"t_s", "body", "p_x_m", "lidar_height_m"});
    w.write_row({0.0, std::string("mav1"), 1.5, std::nan("")});
    w.write_row({0.02, std::string("tar,get"), -2.25, 3.0});
    EXPECT_EQ(w.rows(), 2u);
  }
  EXPECT_EQ(slurp(path),
            "t_s,body,p_x_m,lidar_height_m\n"
            "0,mav1,1.5,\n"
            "0.02,\"tar,get\",-2.25,3\n");
}

TEST(CsvSeriesWriter, FieldFormatting) {
  EXPECT_EQ(CsvSeriesWriter::format_field(0.1), "0.1");
  EXPECT_EQ(CsvSeriesWriter::format_field(1e-9), "1e-09");
  EXPECT_EQ(CsvSeriesWriter::format_field(std::int64_t{-42}), "-42");
  EXPECT_EQ(CsvSeriesWriter::format_field(std::string("say \"hi\"")), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvSeriesWriter::format_field(std::string("two\nlines")), "\"two\nlines\"");
  EXPECT_EQ(CsvSeriesWriter::format_field(INFINITY), "inf");
}

TEST(CsvSeriesWriter, DoublesReadBackExactly) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  for (int i = 0; i < 10000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 20) - 10);
    const std::string s = CsvSeriesWriter::format_field(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
}

TEST(CsvSeriesWriter, RowWidthMustMatchTheHeader) {
  CsvSeriesWriter w(testing::scratch_dir() / "w.csv", {"a", "b"});
  EXPECT_THROW(w.write_row({1.0}), std::invalid_argument);
  EXPECT_THROW(w.write_row({1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_EQ(w.rows(), 0u);
  EXPECT_THROW(CsvSeriesWriter("/nonexistent-dir/x.csv", {"a"}), std::system_error);
}

}  // namespace
}  // namespace rig::record
