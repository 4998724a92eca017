#include "rig/live/live_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <charconv>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <unordered_map>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/live/web_assets.hpp"
#include "rig/live/ws_protocol.hpp"
#include "rig/record/foxglove_view.hpp"

namespace rig::live {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using record::ChannelId;

ListenAddress parse_listen_address(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("live address '" + std::string(text) + "': " + why +
                                 " (expected HOST:PORT, :PORT or PORT, e.g. " +
                                 std::string(kDefaultLiveAddress) + "; port 0 picks a free one)");
  };
  ListenAddress a;
  std::string_view port_text = text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find("]:");
    if (close == std::string_view::npos) throw bad("an IPv6 address needs [ADDR]:PORT");
    a.host = std::string(text.substr(1, close - 1));
    port_text = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    if (colon > 0) a.host = std::string(text.substr(0, colon));
    port_text = text.substr(colon + 1);
  }
  unsigned port = 0;
  const auto [end, ec] =
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || ec != std::errc() || end != port_text.data() + port_text.size() ||
      port > 65535)
    throw bad("the port must be a number in 0..65535");
  a.port = static_cast<std::uint16_t>(port);
  boost::system::error_code address_error;
  (void)asio::ip::make_address(a.host, address_error);
  if (address_error) throw bad("'" + a.host + "' is not an IP address");
  return a;
}

LiveServerOptions load_live_server_options(const std::filesystem::path& models_dir,
                                           ListenAddress listen) {
  const auto root =
      firmware_bridge::params::ParameterNode::load_file(models_dir / "live" / "live_server.yaml");
  const auto node = root.child("live_server");
  LiveServerOptions o;
  o.listen = std::move(listen);
  o.queue_messages = static_cast<std::size_t>(node.integer("queue_messages", 1, 1'000'000));
  o.queue_bytes = static_cast<std::size_t>(node.integer("queue_bytes", 1024, 1ll << 32));
  o.socket_send_buffer_bytes =
      static_cast<std::size_t>(node.integer("socket_send_buffer_bytes", 4096, 1 << 26));
  o.max_client_message_bytes =
      static_cast<std::size_t>(node.integer("max_client_message_bytes", 256, 1 << 24));
  return o;
}

namespace {

struct Counters {
  std::atomic<std::uint64_t> clients{0}, sent{0}, dropped{0}, bytes{0}, errors{0};
  std::atomic<std::uint64_t> pages{0}, calls{0}, call_failures{0};
};

// What the recorder's thread and the I/O thread share about one client: its
// subscriptions by channel and its queue of Message Data frames.
struct Outbox {
  std::mutex mutex;
  std::unordered_map<ChannelId, std::uint32_t> subscription_by_channel;
  std::deque<std::string> frames;
  std::size_t bytes = 0;
  bool wake_pending = false;   // a pump is posted or under way
  std::function<void()> wake;  // posts a pump to the I/O thread
};

// True if the comma-separated Sec-WebSocket-Protocol list offers ours.
bool offers_subprotocol(std::string_view list) {
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view token = list.substr(0, comma);
    while (!token.empty() && (token.front() == ' ' || token.front() == '\t'))
      token.remove_prefix(1);
    while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
    if (token == kSubprotocol) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

// A connection error that is not the client simply going away.
bool is_client_fault(const beast::error_code& ec) {
  return ec && ec != websocket::error::closed && ec != asio::error::eof &&
         ec != asio::error::operation_aborted && ec != asio::error::connection_reset &&
         ec != asio::error::broken_pipe && ec != beast::error::timeout;
}

}  // namespace

class Session;

struct LiveServer::Impl {
  LiveServerOptions options;
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  Counters counters;
  std::string session_id;
  // Shared by both threads (registry_mutex, taken before an Outbox's mutex).
  std::mutex registry_mutex;
  std::vector<ChannelInfo> channels;
  std::map<ChannelId, std::pair<std::uint64_t, std::string>> latched;  // last (t_ns, message)
  std::vector<std::shared_ptr<Outbox>> outboxes;
  std::atomic<std::size_t> outbox_count{0};
  std::vector<std::pair<ServiceInfo, ServiceHandler>> services;
  bool any_subscription = false;  // for wait_for_subscriber
  std::condition_variable subscribed;
  // The recorder's thread only.
  std::vector<bool> latched_channel;  // by channel id
  // The I/O thread only.
  std::set<std::shared_ptr<Session>> sessions;
  std::thread io_thread;
  std::uint16_t bound_port = 0;
  bool stopped = false;

  void accept_next();
  void register_outbox_locked(const std::shared_ptr<Outbox>& box);  // registry_mutex held
  void unregister_outbox(const std::shared_ptr<Outbox>& box);
  bool channel_known(std::uint32_t id);
  void enqueue(Outbox& box, std::uint32_t subscription, std::uint64_t t_ns,
               std::string_view payload, bool bounded);
};

// One client: the HTTP upgrade, then its requests and the writing out of its queue.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(LiveServer::Impl& server, tcp::socket socket)
      : server_(server), ws_(std::move(socket)), outbox_(std::make_shared<Outbox>()) {}

  void start() {
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
    http::async_read(
        ws_.next_layer(), buffer_, request_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  //! Advertises the channels declared since this client was last told.
  void advertise_new_channels() {
    if (!open_ || closed_) return;
    std::lock_guard lock(server_.registry_mutex);
    const auto& all = server_.channels;
    if (advertised_ >= all.size()) return;
    texts_.push_back(
        advertise_json({all.begin() + static_cast<std::ptrdiff_t>(advertised_), all.end()}));
    advertised_ = all.size();
    pump();
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    if (open_) server_.unregister_outbox(outbox_);
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
    server_.sessions.erase(shared_from_this());
  }

 private:
  void on_request(beast::error_code ec) {
    if (ec) {
      if (is_client_fault(ec) || ec == beast::error::timeout) ++server_.counters.errors;
      return close();
    }
    if (!websocket::is_upgrade(request_) && request_.method() == http::verb::get)
      return serve_page();
    if (!websocket::is_upgrade(request_) ||
        !offers_subprotocol(std::string(request_[http::field::sec_websocket_protocol]))) {
      return refuse();
    }
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, std::string(kSubprotocol));
      res.set(http::field::server, "hilrig rig live");
    }));
    ws_.read_message_max(server_.options.max_client_message_bytes);
    ws_.async_accept(request_,
                     [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  // Not a WebSocket upgrade offering foxglove.websocket.v1: HTTP 400, then close.
  void refuse() {
    ++server_.counters.errors;
    response_ = {http::status::bad_request, request_.version()};
    response_.set(http::field::content_type, "text/plain");
    response_.body() = "this is a Foxglove WebSocket server: connect with the subprotocol " +
                       std::string(kSubprotocol) + "\n";
    response_.prepare_payload();
    http::async_write(
        ws_.next_layer(), response_,
        [self = shared_from_this()](beast::error_code, std::size_t) { self->close(); });
  }

  // A GET that is not an upgrade: a file of the viewer page, or 404; then close.
  void serve_page() {
    std::string_view target(request_.target().data(), request_.target().size());
    target = target.substr(0, target.find('?'));
    const WebAsset* asset = find_web_asset(target);
    response_ = {asset ? http::status::ok : http::status::not_found, request_.version()};
    response_.set(http::field::server, "hilrig rig live");
    response_.set(http::field::cache_control, "no-cache");
    response_.set(http::field::content_type,
                  std::string(asset ? asset->content_type : std::string_view("text/plain")));
    response_.body() = asset ? std::string(asset->body) : "no such file: the page is at /\n";
    response_.keep_alive(false);
    response_.prepare_payload();
    if (asset) ++server_.counters.pages;
    http::async_write(
        ws_.next_layer(), response_,
        [self = shared_from_this()](beast::error_code, std::size_t) { self->close(); });
  }

  void on_accept(beast::error_code ec) {
    if (ec) {
      ++server_.counters.errors;
      return close();
    }
    ++server_.counters.clients;
    open_ = true;
    asio::io_context& ioc = server_.ioc;
    outbox_->wake = [&ioc, weak = weak_from_this()] {
      asio::post(ioc, [weak] {
        if (auto self = weak.lock()) self->pump();
      });
    };
    {
      // Advertised and registered at once: a channel declared meanwhile is in
      // this advertise or in a later one (channel_added), never in neither.
      std::lock_guard lock(server_.registry_mutex);
      std::vector<ServiceInfo> services;
      for (const auto& s : server_.services) services.push_back(s.first);
      texts_.push_back(
          server_info_json(server_.options.server_name, server_.session_id, !services.empty()));
      if (!services.empty()) texts_.push_back(advertise_services_json(services));
      texts_.push_back(advertise_json(server_.channels));
      advertised_ = server_.channels.size();
      server_.register_outbox_locked(outbox_);
    }
    pump();
    read_next();
  }

  void read_next() {
    buffer_.consume(buffer_.size());
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_read(ec);
    });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      if (is_client_fault(ec)) ++server_.counters.errors;
      return close();
    }
    if (!ws_.got_text()) {
      handle_binary(beast::buffers_to_string(buffer_.data()));
    } else {
      handle(beast::buffers_to_string(buffer_.data()));
    }
    read_next();
  }

  void handle(const std::string& text) {
    const auto request = parse_client_text(text);
    if (const auto* s = std::get_if<SubscribeRequest>(&request)) {
      for (const auto& sub : s->subscriptions) subscribe(sub);
    } else if (const auto* u = std::get_if<UnsubscribeRequest>(&request)) {
      for (const auto id : u->subscription_ids) unsubscribe(id);
    } else {
      bad_request(std::get<BadRequest>(request).why);
    }
  }

  void handle_binary(const std::string& bytes) {
    const auto parsed = parse_client_binary(bytes);
    if (const auto* bad = std::get_if<BadRequest>(&parsed)) return bad_request(bad->why);
    const auto& call = std::get<ServiceCallRequest>(parsed);
    ServiceHandler handler;
    {
      std::lock_guard lock(server_.registry_mutex);
      for (const auto& [info, h] : server_.services) {
        if (info.id == call.service_id) handler = h;
      }
    }
    const auto refuse_call = [&](const std::string& why) {
      ++server_.counters.errors;
      texts_.push_back(service_call_failure_json(call.service_id, call.call_id, why));
      pump();
    };
    if (!handler) return refuse_call("no service " + std::to_string(call.service_id));
    if (call.encoding != "json")
      return refuse_call("encoding '" + call.encoding + "': this server's services speak json");
    ++server_.counters.calls;
    handler(call.payload, responder(call.service_id, call.call_id));
  }

  // Where a call's reply goes: posted to the I/O thread, to this session if it is still open.
  ServiceResponder responder(std::uint32_t service_id, std::uint32_t call_id) {
    auto answered = std::make_shared<std::atomic<bool>>(false);
    asio::io_context& ioc = server_.ioc;
    return [&ioc, &counters = server_.counters, weak = weak_from_this(), answered, service_id,
            call_id](ServiceReply reply) {
      if (answered->exchange(true)) return;
      if (!reply.ok) ++counters.call_failures;
      asio::post(ioc, [weak, service_id, call_id, reply = std::move(reply)] {
        auto self = weak.lock();
        if (!self || self->closed_) return;
        if (reply.ok) {
          self->replies_.push_back(
              service_call_response_frame(service_id, call_id, "json", reply.text));
        } else {
          self->texts_.push_back(service_call_failure_json(service_id, call_id, reply.text));
        }
        self->pump();
      });
    };
  }

  void subscribe(const Subscription& sub) {
    const std::string which = "subscription " + std::to_string(sub.id) + ": ";
    if (channel_by_subscription_.count(sub.id))
      return bad_request(which + "id already in use (unsubscribe it first)");
    if (!server_.channel_known(sub.channel_id))
      return bad_request(which + "no channel " + std::to_string(sub.channel_id));
    const auto channel = static_cast<ChannelId>(sub.channel_id);
    std::lock_guard registry(server_.registry_mutex);
    std::unique_lock lock(outbox_->mutex);
    if (outbox_->subscription_by_channel.count(channel)) {
      lock.unlock();
      return bad_request(which + "channel " + std::to_string(channel) + " already subscribed");
    }
    outbox_->subscription_by_channel[channel] = sub.id;
    channel_by_subscription_[sub.id] = channel;
    lock.unlock();
    server_.any_subscription = true;
    server_.subscribed.notify_all();
    if (const auto it = server_.latched.find(channel); it != server_.latched.end())
      server_.enqueue(*outbox_, sub.id, it->second.first, it->second.second, false);
  }

  void unsubscribe(std::uint32_t id) {
    const auto it = channel_by_subscription_.find(id);
    if (it == channel_by_subscription_.end())
      return bad_request("unsubscribe: no subscription " + std::to_string(id));
    std::lock_guard lock(outbox_->mutex);
    outbox_->subscription_by_channel.erase(it->second);
    channel_by_subscription_.erase(it);
  }

  void bad_request(const std::string& why) {
    ++server_.counters.errors;
    texts_.push_back(status_json(StatusLevel::error, why));
    pump();
  }

  // Writes the next control message, else the next service reply, else the
  // next queued frame; one write at a time.
  void pump() {
    if (writing_ || closed_) return;
    out_message_ = false;
    if (!texts_.empty()) {
      out_ = std::move(texts_.front());
      texts_.pop_front();
      out_binary_ = false;
    } else if (!replies_.empty()) {
      out_ = std::move(replies_.front());
      replies_.pop_front();
      out_binary_ = true;
    } else {
      std::lock_guard lock(outbox_->mutex);
      if (outbox_->frames.empty()) {
        outbox_->wake_pending = false;
        return;
      }
      out_ = std::move(outbox_->frames.front());
      outbox_->frames.pop_front();
      outbox_->bytes -= out_.size();
      out_binary_ = true;
      out_message_ = true;
    }
    writing_ = true;
    ws_.binary(out_binary_);
    ws_.async_write(asio::buffer(out_),
                    [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                      self->on_write(ec, n);
                    });
  }

  void on_write(beast::error_code ec, std::size_t n) {
    writing_ = false;
    if (ec) {
      if (out_message_) ++server_.counters.dropped;
      if (is_client_fault(ec)) ++server_.counters.errors;
      return close();
    }
    server_.counters.bytes += n;
    if (out_message_) ++server_.counters.sent;
    pump();
  }

  LiveServer::Impl& server_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  http::response<http::string_body> response_;
  std::shared_ptr<Outbox> outbox_;
  std::map<std::uint32_t, ChannelId> channel_by_subscription_;
  std::deque<std::string> texts_;    // serverInfo, advertise, status: before any frame
  std::deque<std::string> replies_;  // Service Call Responses: before any message frame
  std::size_t advertised_ = 0;       // channels [0, advertised_) were advertised to it
  std::string out_;                  // what is being written
  bool out_binary_ = false, writing_ = false, open_ = false, closed_ = false;
  bool out_message_ = false;  // out_ is a Message Data frame (counted sent or dropped)
};

void LiveServer::Impl::accept_next() {
  acceptor.async_accept(ioc, [this](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) {
      beast::error_code ignored;  // small messages (status, truth) go out at once
      socket.set_option(tcp::no_delay(true), ignored);
      // A fixed send buffer (no autotuning to megabytes): a slow client's data
      // waits in its bounded queue, where it is counted, not in the kernel.
      socket.set_option(
          asio::socket_base::send_buffer_size(static_cast<int>(options.socket_send_buffer_bytes)),
          ignored);
      auto session = std::make_shared<Session>(*this, std::move(socket));
      sessions.insert(session);
      session->start();
    }
    accept_next();
  });
}

void LiveServer::Impl::register_outbox_locked(const std::shared_ptr<Outbox>& box) {
  outboxes.push_back(box);
  outbox_count = outboxes.size();
}

void LiveServer::Impl::unregister_outbox(const std::shared_ptr<Outbox>& box) {
  std::lock_guard lock(registry_mutex);
  std::erase(outboxes, box);
  outbox_count = outboxes.size();
  std::lock_guard box_lock(box->mutex);
  counters.dropped += box->frames.size();  // queued, never sent
  box->frames.clear();
  box->bytes = 0;
  box->subscription_by_channel.clear();
}

bool LiveServer::Impl::channel_known(std::uint32_t id) {
  std::lock_guard lock(registry_mutex);
  for (const auto& c : channels) {
    if (c.id == id) return true;
  }
  return false;
}

// With the box's owner holding registry_mutex or not; takes the box's mutex.
void LiveServer::Impl::enqueue(Outbox& box, std::uint32_t subscription, std::uint64_t t_ns,
                               std::string_view payload, bool bounded) {
  bool wake = false;
  {
    std::lock_guard lock(box.mutex);
    const std::size_t size = kMessageDataHeaderBytes + payload.size();
    if (bounded &&
        (box.frames.size() >= options.queue_messages || box.bytes + size > options.queue_bytes)) {
      ++counters.dropped;
      return;
    }
    box.frames.push_back(message_data_frame(subscription, t_ns, payload));
    box.bytes += size;
    wake = !box.wake_pending;
    box.wake_pending = true;
  }
  if (wake && box.wake) box.wake();
}

LiveServer::LiveServer(LiveServerOptions options) : impl_(std::make_unique<Impl>()) {
  auto& s = *impl_;
  s.options = std::move(options);
  s.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  const tcp::endpoint endpoint(asio::ip::make_address(s.options.listen.host),
                               s.options.listen.port);
  try {
    s.acceptor.open(endpoint.protocol());
    s.acceptor.set_option(asio::socket_base::reuse_address(true));
    s.acceptor.bind(endpoint);
    s.acceptor.listen();
    s.bound_port = s.acceptor.local_endpoint().port();
  } catch (const boost::system::system_error& e) {
    throw std::system_error(e.code().value(), std::generic_category(),
                            "live view: cannot listen on " + s.options.listen.host + ":" +
                                std::to_string(s.options.listen.port));
  }
  s.accept_next();
  s.io_thread = std::thread([&s] {
    try {
      s.ioc.run();
    } catch (const std::exception& e) {  // a bug, not a client: say so, the run goes on
      std::fprintf(stderr, "[rig] live view stopped: %s\n", e.what());
    }
  });
}

LiveServer::~LiveServer() {
  stop();
}

std::uint16_t LiveServer::port() const {
  return impl_->bound_port;
}

std::string LiveServer::url() const {
  const auto& host = impl_->options.listen.host;
  const bool v6 = host.find(':') != std::string::npos;
  return "ws://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port());
}

void LiveServer::stop() {
  auto& s = *impl_;
  if (s.stopped) return;
  s.stopped = true;
  // Closing the acceptor and every socket aborts every operation; the aborted
  // completions (a write stalled on a full socket among them) then run here,
  // after the thread ended, so each session is released and counted.
  asio::post(s.ioc, [&s] {
    beast::error_code ignored;
    s.acceptor.close(ignored);
    const auto sessions = s.sessions;
    for (const auto& session : sessions) session->close();
    s.ioc.stop();
  });
  if (s.io_thread.joinable()) s.io_thread.join();
  try {
    s.ioc.restart();
    s.ioc.poll();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[rig] live view: %s\n", e.what());
  }
  std::lock_guard lock(s.registry_mutex);
  for (const auto& box : s.outboxes) s.counters.dropped += box->frames.size();
  s.outboxes.clear();
  s.outbox_count = 0;
}

void LiveServer::add_service(ServiceDefinition definition, ServiceHandler handler) {
  auto& s = *impl_;
  std::lock_guard lock(s.registry_mutex);
  const auto id = static_cast<std::uint32_t>(s.services.size() + 1);
  s.services.push_back(
      {{id, std::move(definition.name), std::move(definition.type),
        std::move(definition.request_schema), std::move(definition.response_schema)},
       std::move(handler)});
}

bool LiveServer::wait_for_subscriber(std::chrono::milliseconds timeout) {
  auto& s = *impl_;
  std::unique_lock lock(s.registry_mutex);
  return s.subscribed.wait_for(lock, timeout, [&s] { return s.any_subscription; });
}

LiveStats LiveServer::stats() const {
  const auto& c = impl_->counters;
  return {.clients = c.clients,
          .messages_sent = c.sent,
          .messages_dropped = c.dropped,
          .bytes_sent = c.bytes,
          .client_errors = c.errors,
          .pages_served = c.pages,
          .service_calls = c.calls,
          .service_failures = c.call_failures};
}

std::string LiveServer::stats_json() const {
  const auto s = stats();
  return nlohmann::json{{"url", url()},
                        {"clients", s.clients},
                        {"messages_sent", s.messages_sent},
                        {"messages_dropped", s.messages_dropped},
                        {"bytes_sent", s.bytes_sent},
                        {"client_errors", s.client_errors},
                        {"pages_served", s.pages_served},
                        {"service_calls", s.service_calls},
                        {"service_failures", s.service_failures}}
      .dump();
}

void LiveServer::channel_added(ChannelId id, std::string_view topic, std::string_view schema_name,
                               std::string_view json_schema) {
  auto& s = *impl_;
  if (s.latched_channel.size() <= id) s.latched_channel.resize(id + 1, false);
  s.latched_channel[id] = schema_name == record::kSceneUpdateSchemaName;
  std::lock_guard lock(s.registry_mutex);
  s.channels.push_back(
      {id, std::string(topic), std::string(schema_name), std::string(json_schema)});
  if (s.outboxes.empty()) return;
  // A channel declared while clients are connected: tell them.
  asio::post(s.ioc, [&s] {
    for (const auto& session : s.sessions) session->advertise_new_channels();
  });
}

void LiveServer::message_written(ChannelId channel, std::uint64_t log_time_ns,
                                 std::string_view json_payload) {
  auto& s = *impl_;
  const bool latch = channel < s.latched_channel.size() && s.latched_channel[channel];
  if (!latch && s.outbox_count.load(std::memory_order_relaxed) == 0) return;
  std::lock_guard lock(s.registry_mutex);
  if (latch) s.latched[channel] = {log_time_ns, std::string(json_payload)};
  for (const auto& box : s.outboxes) {
    std::uint32_t subscription = 0;
    {
      std::lock_guard box_lock(box->mutex);
      const auto it = box->subscription_by_channel.find(channel);
      if (it == box->subscription_by_channel.end()) continue;
      subscription = it->second;
    }
    s.enqueue(*box, subscription, log_time_ns, json_payload, true);
  }
}

}  // namespace rig::live
