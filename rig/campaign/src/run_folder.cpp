#include "rig/campaign/run_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "rig/supervisor/child_process.hpp"

namespace rig::campaign {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::optional<nlohmann::json> read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // cut short or edited: as if absent
  }
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string host_name() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

// Single quotes where a shell would split or expand the text.
std::string shell_quoted(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-./:=+,") == std::string::npos)
    return text;
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<std::string> rig_run_argv(const fs::path& dir, const nlohmann::json& spec,
                                      const ExecOptions& options) {
  std::ostringstream scale;
  scale << spec.at("camera_scale").get<double>();
  std::vector<std::string> argv = {options.rig_binary.string(),
                                   "run",
                                   (dir / "scenario.yaml").string(),
                                   "--seed",
                                   std::to_string(spec.at("seed").get<std::uint64_t>()),
                                   "--camera-scale",
                                   scale.str(),
                                   "--out",
                                   dir.string(),
                                   "--plot-script",
                                   ""};
  if (!options.models_dir.empty()) argv.insert(argv.end(), {"--models", options.models_dir});
  if (!options.autonomy_binary.empty())
    argv.insert(argv.end(), {"--autonomy", options.autonomy_binary});
  return argv;
}

}  // namespace

volatile int RunFolder::stop_requested = 0;

std::string to_string(RunState s) {
  switch (s) {
    case RunState::pending:
      return "pending";
    case RunState::interrupted:
      return "interrupted";
    case RunState::done:
      return "done";
  }
  return "?";
}

void write_file_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void RunFolder::prepare(const RunSpec& spec) const {
  fs::create_directories(dir_);
  const std::string text = spec.spec_text();
  const fs::path spec_file = dir_ / "spec.json";
  if (fs::exists(spec_file)) {
    const auto present = read_json(spec_file);
    if (present && *present == spec.spec_json()) {
      if (!fs::exists(dir_ / "scenario.yaml"))
        write_file_atomically(dir_ / "scenario.yaml", spec.scenario_yaml);
      return;
    }
    if (present) {
      throw std::runtime_error(spec_file.string() +
                               ": holds another run specification than its folder name says");
    }
  }
  write_file_atomically(dir_ / "scenario.yaml", spec.scenario_yaml);
  write_file_atomically(spec_file, text);
}

std::optional<nlohmann::json> RunFolder::result() const {
  return read_json(dir_ / "result.json");
}

std::optional<nlohmann::json> RunFolder::record() const {
  return read_json(dir_ / "run.json");
}

RunState RunFolder::state() const {
  const auto rec = record();
  if (rec) {
    // Done only if what run.json says about result.json still holds.
    const bool had_result = rec->value("result", false);
    if (!had_result) return RunState::done;
    const auto res = result();
    const auto spec = read_json(dir_ / "spec.json");
    if (res && spec &&
        res->value("seed", std::uint64_t{0}) == spec->value("seed", std::uint64_t{1}))
      return RunState::done;
  }
  return starts() > 0 ? RunState::interrupted : RunState::pending;
}

int RunFolder::count_attempts(const std::string& word) const {
  std::ifstream in(dir_ / "attempts.log");
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.rfind(word + " ", 0) == 0) ++n;
  return n;
}

int RunFolder::starts() const {
  return count_attempts("start");
}
int RunFolder::ends() const {
  return count_attempts("end");
}

void RunFolder::append_attempt(const std::string& line) const {
  // One write with O_APPEND: lines of concurrent writers never interleave.
  const int fd = ::open((dir_ / "attempts.log").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + (dir_ / "attempts.log").string());
  const std::string text = line + "\n";
  const ssize_t n = ::write(fd, text.data(), text.size());
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size()))
    throw std::runtime_error("cannot append to " + (dir_ / "attempts.log").string());
}

int RunFolder::execute(const ExecOptions& options) const {
  const auto spec = read_json(dir_ / "spec.json");
  if (!spec) throw std::runtime_error((dir_ / "spec.json").string() + ": missing or unreadable");
  append_attempt("start " + utc_now() + " " + host_name() + " " + std::to_string(::getpid()));
  fs::remove(dir_ / "run.json");
  fs::remove(dir_ / "result.json");
  const auto t0 = std::chrono::steady_clock::now();
  // The folder is the campaign's: an attempt replaces what an interrupted one left
  // (run.mcap, series, logs), which `rig run` refuses to overwrite without --force.
  auto argv = rig_run_argv(dir_, *spec, options);
  argv.emplace_back("--force");
  supervisor::ChildProcess rig({"rig", std::move(argv), dir_ / "rig.log", {}, {}});
  std::optional<supervisor::ExitStatus> status;
  while (!(status = rig.wait_for(100ms))) {
    if (stop_requested) status = rig.terminate(5000ms);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int code = status->exited ? status->code : 128 + status->signal;
  const bool has_result = result().has_value();
  nlohmann::json rec = {{"exit_code", code},   {"exit", status->describe()}, {"wall_s", wall_s},
                        {"host", host_name()}, {"finished", utc_now()},      {"result", has_result},
                        {"attempt", starts()}};
  const auto height = max_mav_height_m(dir_);
  rec["max_height_m"] = height ? nlohmann::json(*height) : nlohmann::json(nullptr);
  if (stop_requested) {
    // Stopped from outside (scancel, Ctrl-C): not a result, runs again on resume.
    append_attempt("stopped " + utc_now());
    return code;
  }
  write_file_atomically(dir_ / "run.json", rec.dump(2) + "\n");
  append_attempt("end " + utc_now() + " exit " + std::to_string(code));
  return code;
}

std::string RunFolder::reproduce_command(const fs::path& rig_binary,
                                         const std::string& out_dir) const {
  const auto spec = read_json(dir_ / "spec.json");
  if (!spec) return "(spec.json missing in " + dir_.string() + ")";
  const auto argv = rig_run_argv(fs::absolute(dir_), *spec, {rig_binary, {}, {}});
  std::string cmd;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const bool is_out = i > 0 && argv[i - 1] == "--out";
    if (i + 2 == argv.size() && argv[i] == "--plot-script") break;  // pictures are wanted here
    if (!cmd.empty()) cmd += ' ';
    cmd += shell_quoted(is_out ? out_dir : argv[i]);
  }
  return cmd;
}

std::optional<double> max_mav_height_m(const fs::path& run_dir) {
  std::ifstream in(run_dir / "series" / "trajectories.csv");
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  // Columns t_s,body,kind,p_x_m,p_y_m,p_z_m,yaw_rad (docs/run-folder.md): find them by name.
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
  std::size_t kind_col = header.size(), z_col = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "kind") kind_col = i;
    if (header[i] == "p_z_m") z_col = i;
  }
  if (kind_col == header.size() || z_col == header.size()) return std::nullopt;
  std::optional<double> best;
  std::vector<std::string> fields;
  while (std::getline(in, line)) {
    fields.clear();
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (fields.size() <= std::max(kind_col, z_col) || fields[kind_col] != "mav") continue;
    char* end = nullptr;
    const double z = std::strtod(fields[z_col].c_str(), &end);
    if (end == fields[z_col].c_str()) continue;  // malformed row: skipped
    if (!best || z > *best) best = z;
  }
  return best;
}

}  // namespace rig::campaign
