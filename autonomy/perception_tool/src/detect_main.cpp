// detect: the autonomy's detectors on recorded images, as a JSON-lines filter
// (docs/perception-tools.md).
//   echo '{"id":1,"image":"f.png","camera":"picking_colour","detector":"objects",
//          "quaternion_wxyz":[1,0,0,0],"height_m":4}' | detect
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "autonomy/perception_tool/detect_service.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "detect: reads one JSON request per line (stdin or --input) and writes one JSON answer "
      "per line, in order: the landing-pattern, object (coloured disks, orange objects) or "
      "drop-box detector on an image file. Request: {\"id\", \"image\", \"camera\" (a file in "
      "models/cameras), \"detector\": \"landing_pattern\"|\"objects\"|\"drop_box\", "
      "\"quaternion_wxyz\" (body FRD to NED), \"height_m\" (body origin above ground), "
      "\"pattern_height_m\" (landing_pattern only)}. A bad line is answered with "
      "\"status\": \"error\" naming the field, and the next line is read."};
  std::string models = std::string(HILRIG_SOURCE_DIR) + "/models";
  std::string input;
  app.add_option("--models", models, "the models/ folder (cameras, autonomy parameters)")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  app.add_option("--input", input, "read requests from this file instead of stdin")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);

  std::ifstream file;
  if (!input.empty()) file.open(input);
  std::istream& in = input.empty() ? std::cin : file;
  std::ios::sync_with_stdio(false);
  autonomy::perception_tool::DetectService service(models);
  long lines = 0, errors = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines
    ++lines;
    const std::string out = service.answer_line(line);
    if (out.find("\"status\":\"error\"") != std::string::npos) ++errors;
    std::cout << out << '\n' << std::flush;
  }
  std::cerr << "detect: " << lines << " requests, " << errors << " errors\n";
  return 0;
}
