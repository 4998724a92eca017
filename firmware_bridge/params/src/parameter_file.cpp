#include "firmware_bridge/params/parameter_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "structure_check.hpp"

namespace firmware_bridge::params {
namespace {

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  return "a map";
}

std::string line_of(const YAML::Node& node) {
  // A key that does not look itself up again (found by fuzz_scenario) gives an invalid
  // node, whose Mark() throws: no line then, never an escaping exception.
  if (!node.IsDefined()) return "?";
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? std::string("?") : std::to_string(mark.line + 1);
}

// A map with a `value` key is a parameter written with its metadata.
bool has_metadata(const YAML::Node& node) {
  return node.IsMap() && node["value"];
}

}  // namespace

ParameterNode::ParameterNode(YAML::Node node, std::shared_ptr<const std::string> file,
                             std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

ParameterNode ParameterNode::load_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParameterError(path.string() + ": cannot open parameter file");
  // Read in chunks, at most one chunk past the limit: a huge or endless file
  // (a device, a mistaken path) is refused without reading all of it, and a
  // small one costs no more than its size.
  std::string text;
  std::array<char, 64 * 1024> chunk{};
  while (in && text.size() <= kMaxFileBytes) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (text.size() > kMaxFileBytes) {
    throw ParameterError(path.string() + ": larger than " + std::to_string(kMaxFileBytes >> 20) +
                         " MiB (not a parameter file?)");
  }
  return load_text(text, path.string());
}

ParameterNode ParameterNode::load_text(const std::string& text, const std::string& origin) {
  try {
    detail::check_structure(text, origin);
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    return ParameterNode(root, std::make_shared<const std::string>(origin), "");
  } catch (const YAML::ParserException& e) {
    throw ParameterError(origin + ":" + std::to_string(e.mark.line + 1) +
                         ": YAML syntax: " + e.msg);
  }
}

std::string ParameterNode::where() const {
  return file() + ":" + line_of(node_);
}

std::string ParameterNode::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void ParameterNode::fail(const std::string& key, const std::string& expected) const {
  // Only a map can be asked for its key: yaml-cpp throws for a scalar.
  const bool in_map = !key.empty() && node_.IsMap();
  const YAML::Node value = in_map ? node_[key] : (key.empty() ? node_ : YAML::Node());
  const YAML::Node& at = value.IsDefined() ? value : node_;
  const std::string name = key.empty() ? (path_.empty() ? "document" : path_) : child_path(key);
  throw ParameterError(file() + ":" + line_of(at) + ": " + name + ": expected " + expected +
                       ", got " + describe(value));
}

bool ParameterNode::has(const std::string& key) const {
  return node_.IsMap() && static_cast<bool>(node_[key]);
}

ParameterNode ParameterNode::child(const std::string& key) const {
  if (!node_.IsMap()) {
    throw ParameterError(where() + ": " + (path_.empty() ? "document" : path_) +
                         ": expected a map containing '" + key + "', got " + describe(node_));
  }
  YAML::Node c = node_[key];
  if (!c) {
    throw ParameterError(where() + ": " + child_path(key) + ": missing (required key)");
  }
  return ParameterNode(c, file_, child_path(key));
}

ParameterNode ParameterNode::element(std::size_t index) const {
  if (!node_.IsSequence() || index >= node_.size()) {
    throw ParameterError(where() + ": " + path_ + ": expected a list with an element " +
                         std::to_string(index) + ", got " + describe(node_));
  }
  return ParameterNode(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

std::size_t ParameterNode::size() const {
  return node_.size();
}
bool ParameterNode::is_map() const {
  return node_.IsMap();
}
bool ParameterNode::is_sequence() const {
  return node_.IsSequence();
}

std::vector<std::string> ParameterNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& entry : node_) out.push_back(entry.first.as<std::string>());
  return out;
}

YAML::Node ParameterNode::value_node(const std::string& key) const {
  YAML::Node c = child(key).node_;
  return has_metadata(c) ? c["value"] : c;
}

double ParameterNode::as_number() const {
  YAML::Node v = has_metadata(node_) ? node_["value"] : node_;
  double out = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, out) || !std::isfinite(out)) {
    throw ParameterError(file() + ":" + line_of(v) + ": " + path_ +
                         ": expected a finite number, got " + describe(v));
  }
  return out;
}

double ParameterNode::bound(const char* which, double fallback) const {
  const YAML::Node b = node_[which];
  if (!b) return fallback;
  double out = 0.0;
  if (!b.IsScalar() || !YAML::convert<double>::decode(b, out) || std::isnan(out)) {
    throw ParameterError(file() + ":" + line_of(b) + ": " + path_ + "." + which +
                         ": expected a number (the parameter's range), got " + describe(b));
  }
  return out;
}

void ParameterNode::expect_keys(const std::vector<std::string>& allowed) const {
  for (const auto& key : keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw ParameterError(file() + ":" + line_of(node_[key]) + ": " + child_path(key) +
                         ": unknown key (expected one of " + list + ")");
  }
}

double ParameterNode::number(const std::string& key) const {
  ParameterNode c = child(key);
  const double value = c.as_number();
  if (has_metadata(c.node_)) {
    const double lo = c.bound("min", -INFINITY);
    const double hi = c.bound("max", INFINITY);
    if (value < lo || value > hi) {
      std::ostringstream m;
      m << c.where() << ": " << c.path() << ": value " << value << " outside its range [" << lo
        << ", " << hi << "]";
      throw ParameterError(m.str());
    }
  }
  return value;
}

double ParameterNode::number(const std::string& key, double min, double max) const {
  const double value = number(key);
  if (value < min || value > max) {
    std::ostringstream m;
    m << child(key).where() << ": " << child_path(key) << ": expected a number in [" << min << ", "
      << max << "], got " << value;
    throw ParameterError(m.str());
  }
  return value;
}

double ParameterNode::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

std::int64_t ParameterNode::integer(const std::string& key, std::int64_t min,
                                    std::int64_t max) const {
  const double value = number(key);
  if (std::floor(value) != value || value < static_cast<double>(min) ||
      value > static_cast<double>(max)) {
    fail(key, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<std::int64_t>(value);
}

bool ParameterNode::boolean(const std::string& key) const {
  YAML::Node v = value_node(key);
  bool out = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, out)) fail(key, "true or false");
  return out;
}

std::string ParameterNode::text(const std::string& key) const {
  YAML::Node v = value_node(key);
  if (!v.IsScalar()) fail(key, "a string");
  return v.Scalar();
}

std::string ParameterNode::choice(const std::string& key,
                                  const std::vector<std::string>& allowed) const {
  const std::string value = text(key);
  for (const auto& a : allowed) {
    if (a == value) return value;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "one of " + list);
}

std::vector<double> ParameterNode::numbers(const std::string& key, std::size_t count) const {
  ParameterNode c = child(key);
  YAML::Node v = has_metadata(c.node_) ? c.node_["value"] : c.node_;
  if (!v.IsSequence() || (count != 0 && v.size() != count)) {
    fail(key, count ? "a list of " + std::to_string(count) + " numbers" : "a list of numbers");
  }
  ParameterNode list(v, file_, c.path());
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(list.element(i).as_number());
  return out;
}

}  // namespace firmware_bridge::params
