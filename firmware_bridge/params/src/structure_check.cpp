#include "structure_check.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <sstream>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"

namespace firmware_bridge::params::detail {
namespace {

class StructureCheck final : public YAML::EventHandler {
 public:
  explicit StructureCheck(const std::string& origin) : origin_(origin) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) fail(mark, "a second document ('---'): one document per file");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, "~"); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    fail(mark, "an alias ('*name'): parameter files are plain data, write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& text) override {
    value(mark, text);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Container {
    bool is_map = false;
    bool expect_key = true;             // maps alternate key, value
    std::map<std::string, int> keys{};  // key -> line (1-based)
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const {
    throw ParameterError(origin_ + ":" + std::to_string(mark.line + 1) + ": " + what);
  }

  void count(const YAML::Mark& mark) {
    if (++nodes_ > kMaxNodes)
      fail(mark, "more than " + std::to_string(kMaxNodes) + " values (not a parameter file?)");
  }

  // A scalar or null: a key of the enclosing map, or a value.
  void value(const YAML::Mark& mark, const std::string& text) {
    count(mark);
    if (stack_.empty() || !stack_.back().is_map) return;
    Container& map = stack_.back();
    if (map.expect_key) {
      const auto [at, fresh] = map.keys.emplace(text, mark.line + 1);
      if (!fresh)
        fail(mark,
             "duplicate key '" + text + "' (first at line " + std::to_string(at->second) + ")");
    }
    map.expect_key = !map.expect_key;
  }

  void open(const YAML::Mark& mark, bool is_map) {
    count(mark);
    if (!stack_.empty() && stack_.back().is_map) {
      if (stack_.back().expect_key) fail(mark, "a key that is a map or list: keys are plain text");
      stack_.back().expect_key = true;
    }
    if (static_cast<int>(stack_.size()) >= kMaxNestingDepth)
      fail(mark, "nesting deeper than " + std::to_string(kMaxNestingDepth) + " levels");
    stack_.push_back({is_map});
  }

  void close() {
    if (!stack_.empty()) stack_.pop_back();
  }

  const std::string& origin_;
  int documents_ = 0;
  std::size_t nodes_ = 0;
  std::vector<Container> stack_;
};

}  // namespace

void check_structure(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  StructureCheck check(origin);
  while (parser.HandleNextDocument(check)) {
  }
}

}  // namespace firmware_bridge::params::detail
