// Writes the synthetic recording of synthetic_run.hpp to an MCAP file, for the
// rig_record integration tests (independent reader, killed writer).
//
//   mcap_test_writer OUT.mcap STEPS [--forever] [--sleep-us N]
//
// STEPS 10 ms steps, then a proper close. With --forever it never closes: it
// prints each reached simulated time (ns) on stdout after the step and runs
// until it is killed, sleeping N µs per step.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "synthetic_run.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT.mcap STEPS [--forever] [--sleep-us N]\n", argv[0]);
    return 2;
  }
  const std::uint64_t steps = std::strtoull(argv[2], nullptr, 10);
  bool forever = false;
  unsigned sleep_us = 0;
  for (int i = 3; i < argc; ++i) {
    if (std::strcmp(argv[i], "--forever") == 0) forever = true;
    if (std::strcmp(argv[i], "--sleep-us") == 0 && i + 1 < argc) sleep_us = std::atoi(argv[++i]);
  }
  using namespace rig::record;
  Recorder rec(argv[1]);
  const auto channels = testing::add_synthetic_channels(rec);
  for (std::uint64_t step = 0; forever || step < steps; ++step) {
    testing::write_synthetic_step(rec, channels, step);
    if (forever) {
      std::printf("%llu\n", static_cast<unsigned long long>((step + 1) * testing::kStepNs));
      std::fflush(stdout);
      if (sleep_us) ::usleep(sleep_us);
    }
  }
  rec.close();
  return rec.healthy() ? 0 : 1;
}
