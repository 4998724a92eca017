#include "rig/campaign/progress.hpp"

#include <cstdio>

namespace rig::campaign {

Progress::Progress(int total, bool terminal)
    : total_(total), terminal_(terminal), start_(std::chrono::steady_clock::now()) {}

std::string Progress::duration_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

void Progress::update(int done, int failed, const std::string& last) {
  const bool changed = done != done_ || failed != failed_;
  done_ = done;
  failed_ = failed;
  if (terminal_) {
    const auto now = std::chrono::steady_clock::now();
    if (changed || now - last_draw_ > std::chrono::milliseconds(500)) draw();
    return;
  }
  if (!changed) return;
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string eta = done_ == 0        ? "?"
                          : done_ >= total_ ? "0s"
                                            : duration_text(elapsed_s / done_ * (total_ - done_));
  std::printf("campaign: %d/%d done, %d failed, ETA %s%s%s\n", done_, total_, failed_, eta.c_str(),
              last.empty() ? "" : ": ", last.c_str());
  std::fflush(stdout);
}

void Progress::draw() {
  last_draw_ = std::chrono::steady_clock::now();
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '.');
  const double elapsed_s = std::chrono::duration<double>(last_draw_ - start_).count();
  const std::string eta = done_ == 0        ? "?"
                          : done_ >= total_ ? "0s"
                                            : duration_text(elapsed_s / done_ * (total_ - done_));
  std::printf("\r[%s] %d/%d done, %d failed, %s elapsed, ETA %s   ", bar.c_str(), done_, total_,
              failed_, duration_text(elapsed_s).c_str(), eta.c_str());
  std::fflush(stdout);
}

void Progress::finish() {
  if (terminal_) {
    draw();
    std::printf("\n");
    std::fflush(stdout);
  }
}

}  // namespace rig::campaign
