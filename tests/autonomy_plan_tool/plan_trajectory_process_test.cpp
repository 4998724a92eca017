// The real plan-trajectory process over pipes: a mix of good and malformed
// lines gives one answer per line, in order, and the process survives.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

// The program from HILRIG_BINARY_DIR, else next to this test's build folder
// (build/tests/ -> build/bin/).
std::string program() {
  if (const char* bin = std::getenv("HILRIG_BINARY_DIR")) {
    return std::string(bin) + "/bin/plan-trajectory";
  }
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "plan-trajectory";
  std::string path(self, static_cast<std::size_t>(n));
  path = path.substr(0, path.rfind('/'));  // build/tests
  return path.substr(0, path.rfind('/')) + "/bin/plan-trajectory";
}

TEST(PlanTrajectoryProcess, AnswersEveryLineAndSurvivesGarbage) {
  const std::string exe = program();
  char dir_template[] = "/tmp/plan_tool_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const std::string good =
      R"({"mode":"synchronized","start":{"p":[0,0,0]},"target":{"p":[10,5,2]},)"
      R"("limits":{"v_max":[8.33,8.33,1],"a_max":[4.73,4.73,10],"j_max":[5,5,50]}})";
  {
    std::ofstream in(dir + "/in.jsonl");
    in << good << "\n"
       << "{\"mode\":\n"
       << "\xff\xfe garbage\n"
       << "\n"
       << good << "\n";
  }
  const std::string cmd =
      exe + " < " + dir + "/in.jsonl > " + dir + "/out.jsonl 2> " + dir + "/err.txt";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  std::ifstream out(dir + "/out.jsonl");
  std::string line;
  std::vector<nlohmann::json> answers;
  while (std::getline(out, line)) answers.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(answers.size(), 4u);  // the blank line is skipped
  EXPECT_EQ(answers[0].at("status"), "ok");
  EXPECT_EQ(answers[1].at("status"), "error");
  EXPECT_EQ(answers[2].at("status"), "error");
  EXPECT_EQ(answers[3].at("status"), "ok");
  EXPECT_EQ(answers[0].at("duration"), answers[3].at("duration"));
  std::ifstream err(dir + "/err.txt");
  std::stringstream e;
  e << err.rdbuf();
  EXPECT_NE(e.str().find("4 requests, 2 errors"), std::string::npos) << e.str();
  std::system(("rm -rf " + dir).c_str());
}

TEST(PlanTrajectoryProcess, HelpDescribesTheTool) {
  const std::string exe = program() + " --help";
  FILE* p = popen(exe.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p) != nullptr) text += buf;
  EXPECT_EQ(pclose(p), 0);
  EXPECT_NE(text.find("JSON"), std::string::npos);
  EXPECT_NE(text.find("--sample-period"), std::string::npos);
}

}  // namespace
