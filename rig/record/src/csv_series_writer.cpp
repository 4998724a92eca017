#include "rig/record/csv_series_writer.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace rig::record {

CsvSeriesWriter::CsvSeriesWriter(const std::filesystem::path& path,
                                 std::vector<std::string> columns)
    : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("CsvSeriesWriter: no columns");
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::system_error(errno, std::generic_category(), "open " + path.string());
  std::vector<std::string> header;
  for (const auto& c : columns_) header.push_back(format_field(c));
  append_row(header);
}

CsvSeriesWriter::~CsvSeriesWriter() {
  if (file_) std::fclose(file_);
}

std::string CsvSeriesWriter::format_field(const CsvField& field) {
  if (const double* d = std::get_if<double>(&field)) {
    if (std::isnan(*d)) return "";
    if (std::isinf(*d)) return *d > 0 ? "inf" : "-inf";
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, *d);
    return std::string(buf, r.ptr);
  }
  if (const auto* i = std::get_if<std::int64_t>(&field)) return std::to_string(*i);
  const std::string& s = std::get<std::string>(field);
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (char c : s) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

void CsvSeriesWriter::write_row(const std::vector<CsvField>& fields) {
  if (fields.size() != columns_.size()) {
    throw std::invalid_argument("CsvSeriesWriter: row has " + std::to_string(fields.size()) +
                                " fields, header has " + std::to_string(columns_.size()));
  }
  std::vector<std::string> cells;
  cells.reserve(fields.size());
  for (const auto& f : fields) cells.push_back(format_field(f));
  append_row(cells);
  ++rows_;
}

void CsvSeriesWriter::append_row(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) line += ',';
    line += cells[i];
  }
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), file_);
}

void CsvSeriesWriter::flush() {
  std::fflush(file_);
}

}  // namespace rig::record
