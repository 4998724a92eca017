// plan-trajectory: the time-optimal planner as a JSON-lines filter.
//   echo '{"mode":"synchronized","start":{"p":[0,0,0]},"target":{"p":[10,5,2]},
//          "limits":{"v_max":[8.33,8.33,1],"a_max":[4.73,4.73,10],"j_max":[5,5,50]}}' |
//          plan-trajectory
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "autonomy/plan_tool/plan_request.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "plan-trajectory: reads one JSON request per line on stdin and writes one JSON answer per "
      "line on stdout: jerk-limited time-optimal, synchronised or intercepting trajectories for "
      "x, y, z (see docs/planning.md). A malformed line gets {\"status\": \"error\"} naming what "
      "was wrong, and the next line is read."};
  autonomy::plan_tool::AnswerOptions options;
  app.add_option("--sample-period", options.sample_period_s,
                 "also list the planned state every this many seconds [s]")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  std::ios::sync_with_stdio(false);
  std::string line;
  long lines = 0;
  long errors = 0;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines
    ++lines;
    const std::string out = autonomy::plan_tool::answer_line(line, options);
    if (out.find("\"status\":\"error\"") != std::string::npos) ++errors;
    std::cout << out << '\n' << std::flush;
  }
  std::cerr << "plan-trajectory: " << lines << " requests, " << errors << " errors\n";
  return 0;
}
