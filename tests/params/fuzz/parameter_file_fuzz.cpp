// libFuzzer target: the parameter file loader (ParameterNode over YAML), which
// reads every scenario and model file. The input is a file's text; the target
// loads it and reads every key of every map in every typed way the loaders
// use. The loader's contract is that bad input raises ParameterError naming
// file, line and key (exit code 2 in the programs); any other exception, a
// crash or a sanitizer report is a bug. The walk is bounded so that the
// harness itself stays fast.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"

using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

namespace {

template <typename Read>
void attempt(Read read) {
  try {
    read();
  } catch (const ParameterError& e) {
    if (std::string(e.what()).rfind("fuzz.yaml:", 0) != 0) std::abort();  // names the file
  }
}

void walk(const ParameterNode& node, int depth, int& budget) {
  if (depth > 8 || --budget < 0) return;
  attempt([&] { (void)node.as_number(); });
  if (node.is_sequence()) {
    for (std::size_t i = 0; i < node.size() && i < 8; ++i) walk(node.element(i), depth + 1, budget);
    return;
  }
  std::vector<std::string> keys;
  attempt([&] { keys = node.keys(); });
  for (const auto& key : keys) {
    attempt([&] { (void)node.number(key); });
    attempt([&] { (void)node.number(key, -1.0, 1.0); });
    attempt([&] { (void)node.integer(key, -100, 100); });
    attempt([&] { (void)node.boolean(key); });
    attempt([&] { (void)node.text(key); });
    attempt([&] { (void)node.choice(key, {"a", "b"}); });
    attempt([&] { (void)node.numbers(key); });
    attempt([&] { (void)node.numbers(key, 3); });
    attempt([&] { walk(node.child(key), depth + 1, budget); });
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto root = ParameterNode::load_text(text, "fuzz.yaml");
    int budget = 2000;
    walk(root, 0, budget);
  } catch (const ParameterError& e) {
    if (std::string(e.what()).rfind("fuzz.yaml", 0) != 0) std::abort();
  }
  return 0;
}
