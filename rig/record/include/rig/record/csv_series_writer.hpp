#pragma once
// Writes one time series of a run as CSV (RFC 4180): a header row of column
// names, then one row per sample. Numbers are written in the shortest form
// that reads back to the same double (std::to_chars), so files are
// deterministic and exact; a NaN is written as an empty field ("no value",
// e.g. no LIDAR reading). Text fields are quoted when they need it.
// Column layouts of the run folder: docs/run-folder.md.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace rig::record {

//! One field of a row: a number, an integer or text.
using CsvField = std::variant<double, std::int64_t, std::string>;

//! Appends rows to one CSV file. Not thread-safe.
class CsvSeriesWriter {
 public:
  //! Creates (truncates) `path` and writes the header; throws std::system_error.
  CsvSeriesWriter(const std::filesystem::path& path, std::vector<std::string> columns);
  ~CsvSeriesWriter();
  CsvSeriesWriter(const CsvSeriesWriter&) = delete;
  CsvSeriesWriter& operator=(const CsvSeriesWriter&) = delete;

  //! Writes one row; throws std::invalid_argument if the field count differs from the header.
  void write_row(const std::vector<CsvField>& fields);
  //! Pushes buffered rows to the file (write(2)); call once per simulated second or so.
  void flush();
  //! Rows written so far (without the header).
  std::uint64_t rows() const { return rows_; }
  //! The column names.
  const std::vector<std::string>& columns() const { return columns_; }

  //! The CSV text of one field (exposed for tests).
  static std::string format_field(const CsvField& field);

 private:
  void append_row(const std::vector<std::string>& cells);
  std::FILE* file_ = nullptr;
  std::vector<std::string> columns_;
  std::uint64_t rows_ = 0;
};

}  // namespace rig::record
