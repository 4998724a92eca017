#include "rig/devices/radio_relay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace rig::devices {

namespace transport = firmware_bridge::transport;

RadioParams RadioParams::load(const firmware_bridge::params::ParameterNode& n) {
  return load(n, RadioParams{});
}

RadioParams RadioParams::load(const firmware_bridge::params::ParameterNode& n,
                              const RadioParams& defaults) {
  RadioParams p = defaults;
  for (const auto& key : n.keys()) {
    if (key != "latency_s" && key != "loss_probability" && key != "queue_limit")
      n.fail(key, "one of the radio keys latency_s, loss_probability, queue_limit");
  }
  if (n.has("latency_s")) p.latency_s = n.number("latency_s", 0.0, 10.0);
  if (n.has("loss_probability")) p.loss_probability = n.number("loss_probability", 0.0, 1.0);
  if (n.has("queue_limit"))
    p.queue_limit = static_cast<std::size_t>(n.integer("queue_limit", 1, 1'000'000));
  return p;
}

struct RadioRelay::Endpoint {
  std::string name;
  std::unique_ptr<transport::UdpEndpoint> socket;  // none for a local node
  std::optional<transport::UdpAddress> listen;
  LocalSink sink;
  RadioFaults faults;
  RadioEndpointCounters counters;
};

struct RadioRelay::Link {
  std::size_t from = 0, to = 0;
  std::mt19937_64 rng;
  struct InFlight {
    std::int64_t deliver_at_ns;
    std::uint64_t order;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<InFlight> queue;  // in stamping order, so sorted by order
  RadioLinkCounters counters;
};

namespace {

// FNV-1a: a stable hash of a link's name for its seed (std::hash may differ between builds).
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

double compound(std::initializer_list<double> probabilities) {
  double pass = 1.0;
  for (double p : probabilities) pass *= 1.0 - std::clamp(p, 0.0, 1.0);
  return 1.0 - pass;
}

}  // namespace

RadioRelay::RadioRelay(RadioParams params, std::uint64_t seed, std::int64_t period_ns)
    : params_(params), seed_(seed), period_ns_(period_ns) {
  if (period_ns_ <= 0) throw std::invalid_argument("RadioRelay: period_ns <= 0");
}

RadioRelay::~RadioRelay() = default;

std::size_t RadioRelay::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    if (endpoints_[i]->name == name) return i;
  }
  throw std::invalid_argument("RadioRelay: no node '" + name + "'");
}

void RadioRelay::add_endpoint(const std::string& name, std::optional<transport::UdpAddress> listen,
                              std::uint16_t port) {
  auto e = std::make_unique<Endpoint>();
  e->name = name;
  e->socket = std::make_unique<transport::UdpEndpoint>(transport::UdpAddress{"127.0.0.1", port});
  e->listen = std::move(listen);
  e->counters.name = name;
  endpoints_.push_back(std::move(e));
}

void RadioRelay::add_local_endpoint(const std::string& name, LocalSink sink) {
  auto e = std::make_unique<Endpoint>();
  e->name = name;
  e->sink = std::move(sink);
  e->counters.name = name;
  endpoints_.push_back(std::move(e));
}

void RadioRelay::add_route(const std::string& from, const std::string& to) {
  auto l = std::make_unique<Link>();
  l->from = index_of(from);
  l->to = index_of(to);
  l->rng.seed(seed_ ^ fnv1a(from + ">" + to));
  l->counters.from = from;
  l->counters.to = to;
  links_.push_back(std::move(l));
}

transport::UdpAddress RadioRelay::port_of(const std::string& name) const {
  const auto& e = *endpoints_[index_of(name)];
  if (!e.socket) throw std::invalid_argument("RadioRelay: node '" + name + "' is inside the rig");
  return e.socket->local_address();
}

void RadioRelay::receive(std::int64_t t_ns) {
  std::vector<std::uint8_t> buffer(65536);
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    Endpoint& e = *endpoints_[i];
    if (!e.socket) continue;
    while (const auto n = e.socket->receive(buffer)) {
      ++e.counters.transmitted;
      if (*n > buffer.size()) {
        ++e.counters.truncated;
        continue;
      }
      transmit(i, std::span(buffer.data(), *n), t_ns);
    }
  }
}

void RadioRelay::send(const std::string& from, std::span<const std::uint8_t> datagram,
                      std::int64_t t_ns) {
  const std::size_t i = index_of(from);
  ++endpoints_[i]->counters.transmitted;
  transmit(i, datagram, t_ns);
}

void RadioRelay::transmit(std::size_t from, std::span<const std::uint8_t> datagram,
                          std::int64_t t_ns) {
  // The boundary at or after the stamp, then whole periods of latency, at least one.
  const std::int64_t boundary_ns = (t_ns + period_ns_ - 1) / period_ns_ * period_ns_;
  const std::uint64_t order = order_++;
  for (auto& link : links_) {
    if (link->from != from) continue;
    Link& l = *link;
    const RadioFaults& f_from = endpoints_[l.from]->faults;
    const RadioFaults& f_to = endpoints_[l.to]->faults;
    ++l.counters.sent;
    // One draw per datagram and link whatever the faults, so switching a fault
    // on or off does not shift the draws of the datagrams after it.
    const double u = std::uniform_real_distribution<double>(0.0, 1.0)(l.rng);
    if (all_faults_.partitioned || f_from.partitioned || f_to.partitioned) {
      ++l.counters.partitioned;
      continue;
    }
    const double p = compound({params_.loss_probability, all_faults_.loss_probability,
                               f_from.loss_probability, f_to.loss_probability});
    if (u < p) {
      ++l.counters.lost;
      continue;
    }
    if (l.queue.size() >= params_.queue_limit) {
      ++l.counters.overflow;
      continue;
    }
    const double latency_s =
        params_.latency_s + all_faults_.latency_s + f_from.latency_s + f_to.latency_s;
    const std::int64_t latency_ns = std::llround(std::max(0.0, latency_s) * 1e9);
    const std::int64_t periods =
        std::max<std::int64_t>(1, (latency_ns + period_ns_ - 1) / period_ns_);
    l.queue.push_back({boundary_ns + periods * period_ns_, order,
                       std::vector<std::uint8_t>(datagram.begin(), datagram.end())});
  }
}

void RadioRelay::deliver(std::int64_t t_ns) {
  struct Due {
    std::int64_t at_ns;
    std::uint64_t order;
    Link* link;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Due> due;
  for (auto& link : links_) {
    auto& q = link->queue;
    auto keep = q.begin();
    for (auto it = q.begin(); it != q.end(); ++it) {
      if (it->deliver_at_ns <= t_ns) {
        due.push_back({it->deliver_at_ns, it->order, link.get(), std::move(it->bytes)});
      } else {
        if (keep != it) *keep = std::move(*it);
        ++keep;
      }
    }
    q.erase(keep, q.end());
  }
  std::sort(due.begin(), due.end(), [](const Due& a, const Due& b) {
    return a.at_ns != b.at_ns   ? a.at_ns < b.at_ns
           : a.order != b.order ? a.order < b.order
                                : a.link->to < b.link->to;
  });
  for (auto& d : due) {
    Link& l = *d.link;
    Endpoint& to = *endpoints_[l.to];
    if (to.sink) {
      to.sink(d.at_ns, endpoints_[l.from]->name, d.bytes);
    } else if (to.listen) {
      if (!to.socket->send_to(*to.listen, d.bytes)) {
        ++l.counters.send_failures;
        continue;
      }
    } else {
      continue;  // a node that only sends hears nothing (no route should lead to it)
    }
    ++l.counters.delivered;
    l.counters.bytes_delivered += d.bytes.size();
  }
}

std::size_t RadioRelay::in_flight() const {
  std::size_t n = 0;
  for (const auto& l : links_) n += l->queue.size();
  return n;
}

void RadioRelay::set_faults(const std::string& node, const RadioFaults& faults) {
  if (node.empty()) {
    all_faults_ = faults;
  } else {
    endpoints_[index_of(node)]->faults = faults;
  }
}

const RadioFaults& RadioRelay::faults(const std::string& node) const {
  return node.empty() ? all_faults_ : endpoints_[index_of(node)]->faults;
}

std::vector<RadioLinkCounters> RadioRelay::link_counters() const {
  std::vector<RadioLinkCounters> out;
  for (const auto& l : links_) out.push_back(l->counters);
  return out;
}

std::vector<RadioEndpointCounters> RadioRelay::endpoint_counters() const {
  std::vector<RadioEndpointCounters> out;
  for (const auto& e : endpoints_) out.push_back(e->counters);
  return out;
}

}  // namespace rig::devices
