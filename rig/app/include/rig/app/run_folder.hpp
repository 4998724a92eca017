#pragma once
// What a run folder already holds, and what a new `rig run` or `rig serve` does
// about it (docs/run-folder.md, "Reusing a folder").
//
// rig run: a folder that holds a run (result.json or run.mcap) is refused, so a
// second run cannot silently mix its files with the first's; `--force` removes
// the earlier run's files first (only the files a run writes, nothing else).
//
// rig serve: restarting on the same folder is the point (a bench PC configured
// with its device paths reconnects without reconfiguration): the pty symlinks
// and camera sockets have fixed names anyway, and the UDP ports of the earlier
// devices.json are asked for again. The earlier session's recording and map move
// to previous/ (a crashed session is what one wants to look at).
//
//   if (const auto why = refuse_reuse(out, force)) { print *why; exit 2; }
//   clear_previous_run(out);                       // rig run --force
//   options.preferred_udp_ports = keep_serve_session(out);  // rig serve

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace rig::app {

//! True if `out` holds a run: its result.json or its run.mcap.
bool holds_a_run(const std::filesystem::path& out);

//! The message refusing `out` for a new `rig run`, or none (empty, new, or `force`).
std::optional<std::string> refuse_reuse(const std::filesystem::path& out, bool force);

//! Removes what an earlier run wrote into `out` (result.json, run.mcap, series/, logs/,
//! devices/, the pictures and generated configurations); other files stay.
void clear_previous_run(const std::filesystem::path& out);

//! For `rig serve` on `out`: moves an earlier session's files (result.json, run.mcap,
//! series/, logs/, devices.json) to out/previous/ and returns the UDP ports of its devices.json by
//! "<mav>/downlink" and "<mav>/payload_bus" (empty without one, or if unreadable).
std::map<std::string, std::uint16_t> keep_serve_session(const std::filesystem::path& out);

//! The UDP ports a device map names (devices.json, run_report.hpp), by the keys above.
std::map<std::string, std::uint16_t> udp_ports_of_device_map(const nlohmann::json& map);

}  // namespace rig::app
