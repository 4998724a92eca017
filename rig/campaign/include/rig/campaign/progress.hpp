#pragma once
// Progress of a campaign on stdout: on a terminal one bar redrawn in place
// ("[#####.....] 12/200 done, 1 failed, ETA 5m12s"), otherwise one plain line
// per finished run, so logs and CI show it too.

#include <chrono>
#include <string>

namespace rig::campaign {

class Progress {
 public:
  //! `total`: runs handed to the backend this time; `terminal`: stdout is a terminal.
  Progress(int total, bool terminal);
  //! `done` and `failed` of those so far; `last`: what just finished (plain lines only).
  void update(int done, int failed, const std::string& last = "");
  //! Ends the bar's line.
  void finish();
  //! "5m12s", "1h03m", "12s".
  static std::string duration_text(double seconds);

 private:
  void draw();

  int total_;
  bool terminal_;
  int done_ = 0;
  int failed_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace rig::campaign
