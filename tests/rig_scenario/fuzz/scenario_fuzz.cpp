// libFuzzer target: the scenario loader as `rig run` and `rig check` call it
// (Scenario::load, then the fault schedule's validation). The input is the
// scenario file's text, written to a file because that is what the loader
// reads. Refusal must be a ParameterError naming the file; any other
// exception, a crash or a sanitizer report is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "rig/faults/fault_schedule.hpp"
#include "rig/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      "/tmp/hilrig-fuzz-scenario-" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const auto scenario = rig::scenario::Scenario::load(path);
    (void)rig::faults::FaultSchedule::load(scenario);
  } catch (const firmware_bridge::params::ParameterError& e) {
    if (std::string(e.what()).rfind(path, 0) != 0) std::abort();  // names the file first
  }
  return 0;
}
