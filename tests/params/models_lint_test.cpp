// Lints every YAML file in models/: each parameter written with metadata must
// carry a unit and a description, a range with min <= max, and a value inside
// it. Catches the PX4 kind of mistake where a max disagrees with the values.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "firmware_bridge/params/parameter_file.hpp"

namespace fs = std::filesystem;
using firmware_bridge::params::ParameterNode;

namespace {

void lint(const YAML::Node& node, const std::string& file, const std::string& path,
          std::vector<std::string>& problems, int& checked) {
  if (node.IsMap() && node["value"]) {
    ++checked;
    const auto line = std::to_string(node.Mark().line + 1);
    auto problem = [&](const std::string& what) {
      problems.push_back(file + ":" + line + ": " + path + ": " + what);
    };
    if (!node["unit"]) problem("no unit");
    if (!node["description"]) problem("no description");
    if (node["value"].IsScalar() && node["min"] && node["max"]) {
      const double lo = node["min"].as<double>();
      const double hi = node["max"].as<double>();
      const double v = node["value"].as<double>();
      if (lo > hi) problem("min > max");
      if (v < lo || v > hi) problem("value outside [min, max]");
    }
    return;
  }
  if (node.IsMap()) {
    for (const auto& e : node) {
      const auto key = e.first.as<std::string>();
      lint(e.second, file, path.empty() ? key : path + "." + key, problems, checked);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      lint(node[i], file, path + "[" + std::to_string(i) + "]", problems, checked);
    }
  }
}

TEST(ModelsLint, EveryParameterHasUnitDescriptionAndAValueInRange) {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "ctest sets HILRIG_SOURCE_DIR";
  const fs::path models = fs::path(source) / "models";
  std::vector<std::string> problems;
  int files = 0;
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(models)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    auto root = ParameterNode::load_file(entry.path());  // throws on a syntax error
    lint(root.yaml(), entry.path().string(), "", problems, checked);
  }
  for (const auto& p : problems) ADD_FAILURE() << p;
  RecordProperty("files", files);
  RecordProperty("parameters", checked);
  EXPECT_GT(files, 0) << "models/ holds no YAML file";
}

}  // namespace
