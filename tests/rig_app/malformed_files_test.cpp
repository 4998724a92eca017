// Every file in tests/rig_app/malformed/ is a scenario or model file with one
// mistake, and says in its first lines what `rig check` must answer:
//   # expect: FRAGMENT          the message must contain this
//   # replaces: PATH            (model files) it stands for models/PATH
// The real `rig check` runs on each: exit code 2, a message "rig: FILE:..."
// naming the file that is wrong and containing the fragment, no crash (a
// signal) and no hang (10 s). The valid scenarios in models/ must pass.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "rig/supervisor/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using rig::supervisor::ChildProcess;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = HILRIG_TEST_BINARY_DIR;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The value of "# KEY: value" among the first lines, empty when absent.
std::string header(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  for (int i = 0; i < 3 && std::getline(in, line); ++i) {
    const std::string prefix = "# " + key + ": ";
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  }
  return "";
}

struct CheckResult {
  int code = -1;
  std::string output;
};

CheckResult rig_check(const fs::path& scenario, const fs::path& models, const fs::path& log) {
  fs::remove(log);
  ChildProcess rig({.name = "rig check",
                    .argv = {(kBinary / "bin/rig").string(), "check", scenario.string(), "--models",
                             models.string()},
                    .log_path = log});
  const auto status = rig.wait_for(std::chrono::seconds(10));
  if (!status) {
    rig.terminate();
    return {-1, "hung: " + read_text(log)};
  }
  if (!status->exited) return {-1, status->describe() + ": " + read_text(log)};
  return {status->code, read_text(log)};
}

std::vector<fs::path> malformed_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kSource / "tests/rig_app/malformed"))
    files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class MalformedFile : public ::testing::TestWithParam<fs::path> {};

TEST_P(MalformedFile, IsRefusedWithExitCode2AndTheMessage) {
  const fs::path file = GetParam();
  const std::string text = read_text(file);
  const std::string expect = header(text, "expect");
  ASSERT_FALSE(expect.empty()) << file << " has no '# expect:' line";
  const fs::path work =
      fs::temp_directory_path() /
      ("hilrig-malformed-" + std::to_string(::getpid()) + "-" + file.stem().string());
  fs::remove_all(work);
  fs::create_directories(work);
  fs::path scenario = file;
  fs::path models = kSource / "models";
  fs::path wrong_file = file;
  if (const std::string replaces = header(text, "replaces"); !replaces.empty()) {
    models = work / "models";
    fs::copy(kSource / "models", models, fs::copy_options::recursive);
    wrong_file = models / replaces;
    fs::copy_file(file, wrong_file, fs::copy_options::overwrite_existing);
    scenario = kSource / "models/scenarios/c1_landing.yaml";
  }
  const auto result = rig_check(scenario, models, work / "check.log");
  EXPECT_EQ(result.code, 2) << result.output;
  EXPECT_THAT(result.output, StartsWith("rig: " + wrong_file.string())) << "names the file";
  EXPECT_THAT(result.output, HasSubstr(expect));
  fs::remove_all(work);
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedFile, ::testing::ValuesIn(malformed_files()),
                         [](const ::testing::TestParamInfo<fs::path>& p) {
                           return p.param.stem().string();
                         });

TEST(MalformedFiles, TheCorpusHasAtLeastFiftyFiles) {
  EXPECT_GE(malformed_files().size(), 50u);
}

TEST(MalformedFiles, TheShippedScenariosPass) {
  for (const auto& e : fs::directory_iterator(kSource / "models/scenarios")) {
    const auto result = rig_check(e.path(), kSource / "models",
                                  fs::temp_directory_path() / "hilrig-check-valid.log");
    EXPECT_EQ(result.code, 0) << e.path() << ": " << result.output;
  }
}

}  // namespace
