#pragma once
// Process plumbing the three programs (rig, autonomy, basestation) share, so that they
// stop on the same signals and report failures with the same exit codes:
// 0 done or stopped, 1 runtime failure, 2 bad configuration or parameter file.

#include <functional>

namespace firmware_bridge::program {

inline constexpr int kExitRuntimeFailure = 1;
inline constexpr int kExitBadConfiguration = 2;

//! Calls `on_stop` on SIGINT and SIGTERM, without SA_RESTART so that a blocking poll
//! returns at once; ignores SIGPIPE so that a closed peer is an error code, not a death.
void install_stop_signals(void (*on_stop)(int));

//! Runs `body` and returns its exit code; a ParameterError (file, line, key) prints as
//! "<program>: bad parameter file: ..." and gives 2, any other exception gives 1.
int run_reporting_errors(const char* program, const std::function<int()>& body);

}  // namespace firmware_bridge::program
