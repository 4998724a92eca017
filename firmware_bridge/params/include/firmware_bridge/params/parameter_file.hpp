#pragma once
// Typed access to the YAML files in models/ (and scenario and configuration
// files), with errors that name the file, the line, the key and what was
// expected. Every number a user may tune lives in such a file.
//
// A parameter is written either as a plain value or with its metadata:
//
//   mass_kg: {value: 2.355, unit: kg, min: 0.5, max: 3.6,
//             description: take-off mass with one TB47D battery}
//
// With metadata the value is checked against [min, max] on every read, and
// tests/params lints that every parameter in models/ carries unit, range and
// description.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace firmware_bridge::params {

//! Thrown for any problem with a parameter file; what() reads
//! "FILE:LINE: KEY: expected ..., got ...".
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A node of a parameter file that remembers where it came from.
class ParameterNode {
 public:
  //! Files larger than this are refused before parsing.
  static constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;

  //! Parses a file; throws ParameterError naming the file and line on a syntax error.
  static ParameterNode load_file(const std::filesystem::path& path);
  //! Parses text; `origin` stands for the file name in messages.
  static ParameterNode load_text(const std::string& text, const std::string& origin);

  //! True if this map has `key`.
  bool has(const std::string& key) const;
  //! The child `key` of this map; throws if it is missing.
  ParameterNode child(const std::string& key) const;
  //! The element `index` of this sequence.
  ParameterNode element(std::size_t index) const;
  //! Number of elements of a sequence or entries of a map.
  std::size_t size() const;
  bool is_map() const;
  bool is_sequence() const;
  //! The keys of a map, in file order.
  std::vector<std::string> keys() const;
  //! Throws naming the first key of this map that is not in `allowed` (a typo
  //! must not silently leave a default in place).
  void expect_keys(const std::vector<std::string>& allowed) const;

  //! A number; with metadata checked against its range.
  double number(const std::string& key) const;
  //! A number checked against [min, max] given by the code (in addition to metadata).
  double number(const std::string& key, double min, double max) const;
  //! `number` if present, else `fallback`.
  double number_or(const std::string& key, double fallback) const;
  //! An integer (rejects fractions), checked against [min, max].
  std::int64_t integer(const std::string& key, std::int64_t min, std::int64_t max) const;
  bool boolean(const std::string& key) const;
  std::string text(const std::string& key) const;
  //! One of `allowed`; the message lists them when the value is not.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  //! A sequence of exactly `count` numbers (count 0: any length).
  std::vector<double> numbers(const std::string& key, std::size_t count = 0) const;
  //! This node itself as a number (for sequences of numbers).
  double as_number() const;

  //! "FILE:LINE" of this node, for messages.
  std::string where() const;
  //! Dotted path of this node from the document root, e.g. "rotors[2].k_thrust".
  const std::string& path() const { return path_; }
  //! The file this node came from.
  const std::string& file() const { return *file_; }
  //! Throws ParameterError at this node with `expected`.
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;

  const YAML::Node& yaml() const { return node_; }

 private:
  ParameterNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);
  std::string child_path(const std::string& key) const;
  YAML::Node value_node(const std::string& key) const;
  //! The metadata's `min` or `max`, `fallback` when absent.
  double bound(const char* which, double fallback) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

}  // namespace firmware_bridge::params
