// What a running `rig serve` exposes to the network: every socket it listens
// on (TCP in LISTEN, every bound UDP socket) must be bound to loopback, found
// the way an administrator would, from the process's descriptors and the
// kernel's tables in /proc/net (tcp, tcp6, udp, udp6).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "rig/supervisor/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using rig::supervisor::ChildProcess;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = HILRIG_TEST_BINARY_DIR;

// Socket inodes among a process's descriptors ("socket:[12345]").
std::set<std::string> socket_inodes(pid_t pid) {
  std::set<std::string> inodes;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd")) {
    std::error_code ec;
    const std::string target = fs::read_symlink(e.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  return inodes;
}

struct Listener {
  std::string table, local_address;  // local_address as the kernel prints it (hex ip:port)
};

// Rows of /proc/net/<table> owned by `inodes`: TCP in LISTEN (state 0A), all UDP.
std::vector<Listener> listeners(const std::set<std::string>& inodes) {
  std::vector<Listener> out;
  for (const std::string table : {"tcp", "tcp6", "udp", "udp6"}) {
    std::ifstream in("/proc/net/" + table);
    std::string line;
    std::getline(in, line);  // column names
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
      row >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >>
          inode;
      if (!inodes.count(inode)) continue;
      if (table.rfind("tcp", 0) == 0 && state != "0A") continue;
      out.push_back({table, local});
    }
  }
  return out;
}

bool is_loopback(const Listener& l) {
  const std::string ip = l.local_address.substr(0, l.local_address.find(':'));
  if (l.table == "tcp" || l.table == "udp") return ip.size() == 8 && ip.substr(6) == "7F";  // 127.x
  return ip == "00000000000000000000000001000000";                                          // ::1
}

TEST(RigServeExposure, EveryListeningSocketIsOnLoopback) {
  const fs::path out =
      fs::temp_directory_path() / ("hilrig-exposure-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  // The picking bench has the most sockets: cameras, the CAN-over-UDP hub, the radio.
  ChildProcess rig({.name = "rig serve",
                    .argv = {(kBinary / "bin/rig").string(), "serve",
                             (kSource / "models/scenarios/c3_picking_bench.yaml").string(), "--out",
                             (out / "run").string(), "--camera-scale", "0.25"},
                    .log_path = out / "serve.log"});
  for (int i = 0; i < 400 && !fs::exists(out / "run/devices.json"); ++i)
    std::this_thread::sleep_for(25ms);
  ASSERT_TRUE(fs::exists(out / "run/devices.json"));
  const auto found = listeners(socket_inodes(rig.pid()));
  EXPECT_FALSE(found.empty()) << "rig serve listens on nothing?";
  for (const auto& l : found) EXPECT_TRUE(is_loopback(l)) << l.table << " " << l.local_address;
  rig.terminate();
  fs::remove_all(out);
}

}  // namespace
