#include "firmware_bridge/program/program.hpp"

#include <csignal>
#include <cstdio>
#include <exception>

#include "firmware_bridge/params/parameter_file.hpp"

namespace firmware_bridge::program {

void install_stop_signals(void (*on_stop)(int)) {
  struct sigaction action {};
  action.sa_handler = on_stop;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

int run_reporting_errors(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const params::ParameterError& e) {
    std::fprintf(stderr, "%s: bad parameter file: %s\n", program, e.what());
    return kExitBadConfiguration;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitRuntimeFailure;
  }
}

}  // namespace firmware_bridge::program
