// The real programs on rendered Challenge 3 frames: c3_perception_evaluation
// writes a small seeded dataset (frames, detect requests, its in-process
// answers); the `detect` program must give the same detections for every
// frame. Bad request lines are answered with an error naming the field, and
// the program goes on. The colour training workflow runs end to end.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBin = std::string(HILRIG_TEST_BINARY_DIR) + "/bin/";

int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<json> lines(const fs::path& p) {
  std::vector<json> out;
  std::ifstream f(p);
  for (std::string line; std::getline(f, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

fs::path temp_dir() {
  char t[] = "/tmp/c3_detect_XXXXXX";
  if (!mkdtemp(t)) return "/tmp/c3_detect_fallback";
  return t;
}

TEST(C3DetectProcess, DetectAnswersTheEvaluationFramesAsTheEvaluationDid) {
  const fs::path dir = temp_dir();
  const std::string eval = kBin +
                           "c3_perception_evaluation --camera-scale 0.5 --samples-per-height 2 "
                           "--free-frames 6 --box-frames 4 --jobs 2 --seed 5 --dataset --out " +
                           (dir / "eval").string() + " > " + (dir / "eval.txt").string() + " 2>&1";
  ASSERT_EQ(shell(eval), 0) << slurp(dir / "eval.txt");
  // detect resolves image paths against its working directory.
  const std::string det = "cd " + (dir / "eval").string() + " && " + kBin +
                          "detect --input requests.jsonl > " + (dir / "answers.jsonl").string() +
                          " 2> " + (dir / "detect_err.txt").string();
  ASSERT_EQ(shell(det), 0) << slurp(dir / "detect_err.txt");
  const auto want = lines(dir / "eval/answers_in_process.jsonl");
  const auto got = lines(dir / "answers.jsonl");
  ASSERT_EQ(got.size(), want.size());
  ASSERT_EQ(want.size(), 7u * 2 + 6 + 4);
  int detections = 0, boxes = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(got[i]["id"], want[i]["id"]);
    ASSERT_EQ(got[i]["status"], "ok") << got[i].dump();
    const json& a = got[i]["detections"];
    const json& b = want[i]["detections"];
    ASSERT_EQ(a.size(), b.size()) << "frame " << i << ": " << a.dump() << " vs " << b.dump();
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k]["kind"], b[k]["kind"]);
      EXPECT_EQ(a[k].value("colour", ""), b[k].value("colour", ""));
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(a[k]["relative_ned_m"][c].get<double>(),
                    b[k]["relative_ned_m"][c].get<double>(), 1e-9);
      for (int c = 0; c < 2; ++c)
        EXPECT_NEAR(a[k]["center_px"][c].get<double>(), b[k]["center_px"][c].get<double>(), 1e-9);
      ++detections;
      boxes += a[k]["kind"] == "drop_box";
    }
  }
  EXPECT_GT(detections, 20);  // 14 object frames with four disks each, most in view
  EXPECT_GT(boxes, 0);
  fs::remove_all(dir);
}

TEST(C3DetectProcess, BadLinesAreAnsweredWithTheFieldAndTheNextLineIsRead) {
  const fs::path dir = temp_dir();
  // One good image to refer to, from the training-set writer.
  ASSERT_EQ(shell(kBin + "c3_perception_evaluation --training-set " + (dir / "t").string() +
                  " --training-images 1 --camera-scale 0.5 > /dev/null 2>&1"),
            0);
  const std::string img = (dir / "t/train_00.png").string();
  const std::string q = "\"quaternion_wxyz\":[1,0,0,0]";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json at all", "not JSON"},
      {"[1,2,3]", "request"},
      {"{\"id\":1,\"image\":\"" + img +
           "\",\"camera\":\"picking_colour\",\"detector\":\"objects\"," + q + "}",
       "height_m"},
      {"{\"id\":2,\"image\":\"/"
       "nonexistent.png\",\"camera\":\"picking_colour\",\"detector\":\"objects\"," +
           q + ",\"height_m\":4}",
       "image"},
      {"{\"id\":3,\"image\":\"" + img +
           "\",\"camera\":\"no_such_camera\",\"detector\":\"objects\"," + q + ",\"height_m\":4}",
       "camera"},
      {"{\"id\":4,\"image\":\"" + img +
           "\",\"camera\":\"../cameras/picking_colour\",\"detector\":\"objects\"," + q +
           ",\"height_m\":4}",
       "camera"},
      {"{\"id\":5,\"image\":\"" + img + "\",\"camera\":\"picking_colour\",\"detector\":\"faces\"," +
           q + ",\"height_m\":4}",
       "detector"},
      {"{\"id\":6,\"image\":\"" + img +
           "\",\"camera\":\"picking_colour\",\"detector\":\"objects\",\"quaternion_wxyz\":[1,0,0],"
           "\"height_m\":4}",
       "quaternion_wxyz"},
      {"{\"id\":7,\"image\":\"" + img +
           "\",\"camera\":\"picking_colour\",\"detector\":\"objects\",\"quaternion_wxyz\":[2,0,0,0]"
           ",\"height_m\":4}",
       "quaternion_wxyz"},
      {"{\"id\":8,\"image\":\"" + img +
           "\",\"camera\":\"picking_colour\",\"detector\":\"objects\"," + q +
           ",\"height_m\":\"high\"}",
       "height_m"},
      {"{\"id\":9,\"image\":\"" + img +
           "\",\"camera\":\"landing_front\",\"detector\":\"objects\"," + q + ",\"height_m\":4}",
       "camera"},
      {"{\"id\":10,\"image\":\"" + (dir / "t/marks.yaml").string() +
           "\",\"camera\":\"picking_colour\",\"detector\":\"objects\"," + q + ",\"height_m\":4}",
       "image"},
      {"{\"id\":11,\"image\":\"" + img +
           "\",\"camera\":\"picking_colour\",\"detector\":\"landing_pattern\"," + q +
           ",\"height_m\":4,\"pattern_height_m\":9}",
       "pattern_height_m"},
      {"{\"id\":12,\"image\":\"" + img +
           "\",\"camera\":\"picking_colour\",\"detector\":\"objects\"," + q + ",\"height_m\":4}",
       ""},
  };
  {
    std::ofstream in(dir / "requests.jsonl");
    for (const auto& [line, field] : cases) in << line << "\n";
  }
  ASSERT_EQ(shell(kBin + "detect --input " + (dir / "requests.jsonl").string() + " > " +
                  (dir / "answers.jsonl").string() + " 2> " + (dir / "err.txt").string()),
            0)
      << slurp(dir / "err.txt");
  const auto got = lines(dir / "answers.jsonl");
  ASSERT_EQ(got.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string& field = cases[i].second;
    if (field.empty()) {
      EXPECT_EQ(got[i]["status"], "ok") << got[i].dump();
      EXPECT_GE(got[i]["detections"].size(), 3u) << "the training frame shows every colour";
      continue;
    }
    EXPECT_EQ(got[i]["status"], "error") << cases[i].first;
    EXPECT_NE(got[i]["message"].get<std::string>().find(field), std::string::npos)
        << cases[i].first << " -> " << got[i]["message"];
  }
  EXPECT_NE(slurp(dir / "err.txt").find("14 requests, 13 errors"), std::string::npos)
      << slurp(dir / "err.txt");
  fs::remove_all(dir);
}

TEST(C3DetectProcess, TrainColoursLearnsFromMarkedFramesAndRefusesBadMarks) {
  const fs::path dir = temp_dir();
  ASSERT_EQ(shell(kBin + "c3_perception_evaluation --training-set " + (dir / "t").string() +
                  " --training-images 2 --camera-scale 0.5 > /dev/null 2>&1"),
            0);
  ASSERT_EQ(shell(kBin + "train_colours " + (dir / "t/marks.yaml").string() + " -o " +
                  (dir / "p.yaml").string() + " > " + (dir / "out.txt").string() + " 2>&1"),
            0)
      << slurp(dir / "out.txt");
  const std::string model = slurp(dir / "p.yaml");
  for (const char* c : {"red:", "green:", "blue:", "yellow:", "orange:"})
    EXPECT_NE(model.find(c), std::string::npos) << c << "\n" << model;
  // A mark outside the image, an unknown key, a wrong kind: exit 2 with file, line and key.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"images:\n  - image: train_00.png\n    objects:\n      - {colour: red, kind: disk, rect: "
       "[5000, 10, 20, 20]}\n",
       "colour"},
      {"images:\n  - image: train_00.png\n    objects:\n      - {colour: red, kind: disk, box: [1, "
       "1, 2, 2]}\n",
       "box"},
      {"images:\n  - image: train_00.png\n    objects:\n      - {colour: red, kind: sphere, rect: "
       "[1, 1, 20, 20]}\n",
       "kind"},
      {"images:\n  - image: missing.png\n    objects: []\n", "image"},
  };
  for (const auto& [text, key] : bad) {
    std::ofstream(dir / "t/bad.yaml") << text;
    const int rc = shell(kBin + "train_colours " + (dir / "t/bad.yaml").string() + " -o " +
                         (dir / "q.yaml").string() + " > " + (dir / "bad.txt").string() + " 2>&1");
    const std::string err = slurp(dir / "bad.txt");
    EXPECT_EQ(rc, 2) << text;
    EXPECT_NE(err.find(key), std::string::npos) << err;
    EXPECT_NE(err.find("bad.yaml"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / "q.yaml"));
  }
  fs::remove_all(dir);
}

}  // namespace

namespace {

// The goals on a seeded set the evaluation renders at full resolution (smaller
// than the documented run: docs/perception.md, "Challenge 3 evaluation"). The height
// given to the detectors is the true one, so the position error is the detector's own.
TEST(C3PerceptionGoals, ColoursDetectedWithoutConfusionOrFalsePositives) {
  const fs::path dir = temp_dir();
  const std::string eval = kBin +
                           "c3_perception_evaluation --samples-per-height 8 --free-frames 150 "
                           "--box-frames 30 --height-sigma 0 --jobs 2 --seed 11 --out " +
                           (dir / "eval").string() + " > " + (dir / "eval.txt").string() + " 2>&1";
  ASSERT_EQ(shell(eval), 0) << slurp(dir / "eval.txt");
  const json report = json::parse(slurp(dir / "eval/report.json"));
  for (const char* colour : {"red", "green", "blue", "yellow", "orange"})
    EXPECT_GE(report["rate"][colour]["all"].get<double>(), 0.95) << colour << "\n"
                                                                 << slurp(dir / "eval.txt");
  EXPECT_TRUE(report["confusions"].empty()) << report["confusions"].dump();
  EXPECT_EQ(report["false_positives_free"].get<int>(), 0) << slurp(dir / "eval.txt");
  EXPECT_EQ(report["false_positives_object_frames"].get<int>(), 0) << slurp(dir / "eval.txt");
  EXPECT_LE(report["position_error_4m_m"]["max"].get<double>(), 0.05) << slurp(dir / "eval.txt");
  const json& box = report["drop_box"];
  ASSERT_GT(box["in_view"].get<int>(), 20);
  // The drop-box goal: >= 95 % found from 8 m, every corner within 10 cm.
  EXPECT_GE(box["detected"].get<double>() / box["in_view"].get<double>(), 0.95)
      << slurp(dir / "eval.txt");
  EXPECT_LE(box["corner_error_max_m"].get<double>(), 0.1) << slurp(dir / "eval.txt");
  EXPECT_EQ(box["false"].get<int>(), 0);
  fs::remove_all(dir);
}

}  // namespace
