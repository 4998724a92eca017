#include "rig/app/radio_network.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <thread>

namespace rig::app {

namespace fs = std::filesystem;
namespace gnss = firmware_bridge::gnss;
namespace transport = firmware_bridge::transport;
using firmware_bridge::params::ParameterNode;
using SteadyClock = std::chrono::steady_clock;

struct RadioNetwork::Basestation {
  devices::GnssReceiverConfig config;
  std::unique_ptr<devices::GnssReceiverEmulator> emulator;
  std::unique_ptr<transport::VirtualSerialDevice> link;
  std::unique_ptr<sensors::GnssReceiverModel> receiver;  // realistic sensors only
  sensors::GnssReceiverParams ideal{};                   // figures of an ideal fix
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();     // antenna, NED from the field centre
  gnss::Geodetic surveyed{};
  double geoid_separation_m = 0;
  std::int64_t utc_at_start_ns = 0;
  std::int64_t broadcast_period_ns = 1'000'000'000;
  std::uint64_t next_epoch = 0;
  std::optional<std::int64_t> last_broadcast_period;
  bool owed = false;  // an epoch that starts a broadcast period is on the line
  std::uint64_t transmitted_before = 0;
  std::unique_ptr<supervisor::ChildProcess> child;
  std::optional<supervisor::ExitStatus> exit;
  BasestationCounters counters;
};

namespace {

std::uint16_t free_udp_port() {
  // Bound and released at once: the autonomy binds it a moment later. Another
  // process taking it in between is possible but would have to be very quick.
  return transport::UdpEndpoint(transport::UdpAddress{"127.0.0.1", 0}).local_address().port;
}

std::uint64_t transmitted_by(const devices::RadioRelay& relay, const std::string& node) {
  for (const auto& c : relay.endpoint_counters()) {
    if (c.name == node) return c.transmitted;
  }
  return 0;
}

}  // namespace

RadioNetwork::RadioNetwork(RadioNetworkSetup setup,
                           const firmware_bridge::field_frame::FieldFrame& field)
    : setup_(std::move(setup)), field_(field) {
  auto params = devices::RadioParams::load(
      ParameterNode::load_file(setup_.models_dir / "devices/radio.yaml"));
  if (setup_.radio_override) params = devices::RadioParams::load(*setup_.radio_override, params);
  relay_ = std::make_unique<devices::RadioRelay>(params, setup_.seed_for("radio/relay"),
                                                 setup_.period_ns);
  relay_->add_local_endpoint(
      kGroundNode, [this](std::int64_t, const std::string&, std::span<const std::uint8_t> d) {
        downlink_.emplace_back(d.begin(), d.end());
      });
  if (!setup_.basestation) return;

  relay_->add_endpoint(kBasestationNode, std::nullopt);  // it only sends, for now
  auto b = std::make_unique<Basestation>();
  const auto receiver_node =
      ParameterNode::load_file(setup_.models_dir / "devices/gnss_receiver.yaml");
  b->config = devices::GnssReceiverConfig::load(receiver_node);
  b->utc_at_start_ns = static_cast<std::int64_t>(
                           receiver_node.integer("utc_at_sim_start_s", 315964800, 4102444800)) *
                       1'000'000'000LL;
  b->emulator = std::make_unique<devices::GnssReceiverEmulator>(b->config);
  const auto arena =
      ParameterNode::load_file(setup_.models_dir / "arenas" / (setup_.arena + ".yaml"));
  b->geoid_separation_m = arena.child("geodetic").number("geoid_separation_m");
  const auto antenna = arena.child("basestation").numbers("antenna_p_world_m", 3);
  const Eigen::Vector3d p_world(antenna[0], antenna[1], antenna[2]);
  b->p_ned_m = field_.ned_from_field(p_world);
  b->surveyed = field_.geodetic_from_field(p_world);
  const auto station = ParameterNode::load_file(setup_.models_dir / "basestation/station.yaml");
  b->broadcast_period_ns = std::llround(station.child("broadcast").number("period_s") * 1e9);
  const auto receiver_params = sensors::GnssReceiverParams::load(
      ParameterNode::load_file(setup_.models_dir / "sensors/gnss.yaml").child("receiver"));
  b->ideal = receiver_params;
  if (setup_.atmosphere)
    b->receiver = std::make_unique<sensors::GnssReceiverModel>(
        receiver_params, setup_.seed_for("basestation/gnss/receiver"));
  b->link = std::make_unique<transport::VirtualSerialDevice>(
      transport::VirtualSerialConfig{.link_path = setup_.out_dir / "devices/basestation/gnss",
                                     .baud_rate = b->config.baud_rate,
                                     .throttle = true,
                                     .seed = setup_.seed_for("basestation/gnss/line")});
  basestation_ = std::move(b);
}

RadioNetwork::~RadioNetwork() {
  if (basestation_ && basestation_->child && !basestation_->exit)
    basestation_->exit = basestation_->child->terminate(std::chrono::milliseconds(500));
}

void RadioNetwork::add_mav(const std::string& id) {
  std::optional<transport::UdpAddress> listen;
  std::uint16_t port = 0;
  if (basestation_) {
    port = free_udp_port();
    listen = transport::UdpAddress{"127.0.0.1", port};
  }
  const auto wanted = setup_.preferred_udp_ports.find(id + "/downlink");
  bool added = false;
  if (wanted != setup_.preferred_udp_ports.end()) {
    try {
      relay_->add_endpoint(id, listen, wanted->second);
      added = true;
    } catch (const std::system_error& e) {
      std::fprintf(stderr, "[rig] %s's downlink port %u is taken (%s); using another\n", id.c_str(),
                   unsigned{wanted->second}, e.what());
    }
  }
  if (!added) relay_->add_endpoint(id, listen);
  relay_->add_route(id, kGroundNode);
  if (basestation_) relay_->add_route(kBasestationNode, id);
  mavs_.push_back(id);
  corrections_ports_.push_back(port);
}

std::uint16_t RadioNetwork::downlink_port(const std::string& id) const {
  return relay_->port_of(id).port;
}

std::optional<std::uint16_t> RadioNetwork::corrections_port(const std::string& id) const {
  if (!basestation_) return std::nullopt;
  for (std::size_t i = 0; i < mavs_.size(); ++i) {
    if (mavs_[i] == id) return corrections_ports_[i];
  }
  return std::nullopt;
}

void RadioNetwork::start_basestation(const fs::path& binary) {
  if (!basestation_) return;
  auto& b = *basestation_;
  const fs::path config = setup_.out_dir / "basestation.yaml";
  std::ostringstream y;
  y << std::setprecision(12);
  y << "# Generated by rig run; the same format as on the base-station PC.\n"
    << "station: base\n"
    << "models: " << fs::absolute(setup_.models_dir).string() << "\n"
    << "gnss: {device: " << fs::absolute(b.link->link_path()).string()
    << ", baud: " << b.config.baud_rate << ", messages: ubx}\n"
    << "surveyed: {latitude_deg: " << b.surveyed.latitude_deg
    << ", longitude_deg: " << b.surveyed.longitude_deg << ", height_m: " << b.surveyed.height_m
    << "}\n"
    << "field: {latitude_deg: " << field_.origin().latitude_deg
    << ", longitude_deg: " << field_.origin().longitude_deg
    << ", height_m: " << field_.origin().height_m
    << ", x_bearing_deg: " << field_.x_bearing_rad() * 180.0 / std::numbers::pi << "}\n"
    << "corrections: udp:" << relay_->port_of(kBasestationNode).to_string() << "\n";
  std::ofstream(config) << y.str();
  b.child = std::make_unique<supervisor::ChildProcess>(
      supervisor::ChildSpec{.name = "basestation",
                            .argv = {binary.string(), "--config", config.string(), "--verbose"},
                            .log_path = setup_.out_dir / "logs" / "basestation.log"});
}

void RadioNetwork::stop_basestation(std::chrono::milliseconds grace) {
  if (!basestation_ || !basestation_->child || basestation_->exit) return;
  basestation_->exit = basestation_->child->terminate(grace);
}

std::optional<supervisor::ExitStatus> RadioNetwork::basestation_exit() {
  if (!basestation_ || !basestation_->child) return std::nullopt;
  if (!basestation_->exit) basestation_->exit = basestation_->child->poll();
  return basestation_->exit;
}

void RadioNetwork::step(const StepTime& t) {
  const std::int64_t t_ns = t.t_ns;
  if (!basestation_) return;
  auto& b = *basestation_;
  const double period_s = 1.0 / b.config.rate_hz;
  const double t_s = t_ns * 1e-9;
  if (t_s + 1e-9 < static_cast<double>(b.next_epoch) * period_s) return;
  // Epoch n at n / rate: the same grid as the MAVs' receivers, so the shared
  // atmosphere is stepped at the same times whether a base station runs or not.
  const std::int64_t utc_ns =
      b.utc_at_start_ns + std::llround(static_cast<double>(b.next_epoch) * period_s * 1e9);
  sensors::GnssMeasurement m;
  if (b.receiver) {
    setup_.atmosphere->advance_to(t_s);
    m = b.receiver->step(period_s, b.p_ned_m, Eigen::Vector3d::Zero(),
                         setup_.atmosphere->error_ned_m());
  } else {
    // Ideal sensors: the truth, with the open-sky figures of the receiver model.
    const auto& r = b.ideal;
    m.has_fix = true;
    m.p_ned_m = b.p_ned_m;
    m.satellites_used = r.satellites_nominal;
    m.hdop = r.hdop_nominal;
    m.vdop = r.hdop_nominal * r.vdop_ratio;
    m.pdop = std::hypot(m.hdop, m.vdop);
    m.horizontal_accuracy_m = m.hdop * r.uere_m;
    m.vertical_accuracy_m = m.vdop * r.uere_m;
  }
  ++b.next_epoch;
  const auto fix = devices::gnss_fix_from_measurement(m, gnss::LocalTangentFrame(field_.origin()),
                                                      b.geoid_separation_m, utc_ns);
  b.link->send(b.emulator->make_epoch(fix), transport::sim_time_point(t_ns));
  ++b.counters.epochs;
  // The station broadcasts on the first fix of each broadcast period.
  const std::int64_t period = utc_ns / b.broadcast_period_ns;
  if (!b.last_broadcast_period || period > *b.last_broadcast_period) {
    b.last_broadcast_period = period;
    if (b.child) {
      b.owed = true;
      ++b.counters.broadcasts_expected;
    }
  }
}

void RadioNetwork::write_outputs(std::int64_t t_ns) {
  if (basestation_) {
    basestation_->link->service(transport::sim_time_point(t_ns));
  }
  relay_->deliver(t_ns);
}

bool RadioNetwork::wait_for_basestation(std::int64_t t_ns, std::chrono::nanoseconds timeout) {
  if (!basestation_ || !basestation_->owed) return true;
  auto& b = *basestation_;
  if (b.link->next_deadline()) return true;  // the epoch is still crossing the line
  b.owed = false;
  if (basestation_exit()) return false;
  const auto deadline = SteadyClock::now() + timeout;
  for (;;) {
    relay_->receive(t_ns);
    const std::uint64_t n = transmitted_by(*relay_, kBasestationNode);
    if (n > b.transmitted_before) {
      b.transmitted_before = n;
      ++b.counters.broadcasts_waited;
      return true;
    }
    if (SteadyClock::now() >= deadline || basestation_exit()) break;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  ++b.counters.broadcasts_missed;
  return false;
}

void RadioNetwork::receive(std::int64_t t_ns) {
  relay_->receive(t_ns);
  if (basestation_) basestation_->transmitted_before = transmitted_by(*relay_, kBasestationNode);
}

std::vector<std::vector<std::uint8_t>> RadioNetwork::take_downlink() {
  return std::exchange(downlink_, {});
}

std::optional<fs::path> RadioNetwork::basestation_gnss_link() const {
  if (!basestation_) return std::nullopt;
  return basestation_->link->link_path();
}

nlohmann::json RadioNetwork::summary() const {
  nlohmann::json links = nlohmann::json::array();
  for (const auto& l : relay_->link_counters()) {
    links.push_back({{"from", l.from},
                     {"to", l.to},
                     {"sent", l.sent},
                     {"delivered", l.delivered},
                     {"lost", l.lost},
                     {"partitioned", l.partitioned},
                     {"overflow", l.overflow},
                     {"send_failures", l.send_failures},
                     {"bytes_delivered", l.bytes_delivered}});
  }
  nlohmann::json nodes = nlohmann::json::object();
  for (const auto& e : relay_->endpoint_counters())
    nodes[e.name] = {{"transmitted", e.transmitted}, {"truncated", e.truncated}};
  const auto& p = relay_->params();
  nlohmann::json j = {{"latency_s", p.latency_s},
                      {"loss_probability", p.loss_probability},
                      {"links", links},
                      {"nodes", nodes}};
  if (basestation_) {
    const auto& c = basestation_->counters;
    j["basestation"] = {{"gnss_epochs", c.epochs},
                        {"broadcasts_expected", c.broadcasts_expected},
                        {"broadcasts_waited", c.broadcasts_waited},
                        {"broadcasts_missed", c.broadcasts_missed},
                        {"exit", basestation_->exit ? basestation_->exit->describe()
                                                    : std::string("stopped by the rig")}};
  }
  return j;
}

}  // namespace rig::app
