#include "ws_server.h"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <random>
#include <thread>

namespace pushflow::foxglove_bridge {
namespace {

using Endpoint = websocketpp::server<websocketpp::config::asio>;
using websocketpp::connection_hdl;

// The kernel's send buffer per client. Left to autotuning it grows to megabytes, which a client that stops reading
// fills before the client's own queue bound (WsServerOptions::client_queue_bytes) would come into play: a fixed
// buffer keeps what a slow client has pending, and so its lag, bounded by that bound.
constexpr int kSocketSendBufferBytes = 128 << 10;

std::string random_session_id() {
  std::random_device device;
  return std::to_string(device()) + std::to_string(device());
}

}  // namespace

struct WsServer::Impl {
  struct Client {
    Endpoint::connection_ptr connection;
    std::map<uint32_t, uint32_t> channel_of_subscription;
  };

  Impl(std::vector<Channel> c, WsServerOptions o)
      : channels(std::move(c)), options(std::move(o)), subscribers(new std::atomic<int>[channels.size()]),
        close_timer(io) {
    for (size_t i = 0; i < channels.size(); ++i) {
      PUSHFLOW_DEMAND(channels[i].id == i);  // ids index the subscriber counts
      subscribers[i] = 0;
    }
  }

  // --- on the server thread -------------------------------------------------------------------------------------

  bool validate(connection_hdl hdl) {
    Endpoint::connection_ptr con = endpoint.get_con_from_hdl(hdl);
    const std::vector<std::string>& offered = con->get_requested_subprotocols();
    if (std::find(offered.begin(), offered.end(), kSubprotocol) == offered.end()) {
      con->set_status(websocketpp::http::status_code::bad_request);
      con->set_body(std::string("this server speaks the WebSocket subprotocol ") + kSubprotocol + "\n");
      return false;
    }
    con->select_subprotocol(kSubprotocol);
    return true;
  }

  void on_open(connection_hdl hdl) {
    Client& client = clients[hdl];
    client.connection = endpoint.get_con_from_hdl(hdl);
    asio::error_code ignored;  // a size the system refuses leaves its default
    client.connection->get_raw_socket().set_option(asio::socket_base::send_buffer_size(kSocketSendBufferBytes), ignored);
    const int now = static_cast<int>(clients.size());
    clients_now = now;
    clients_max = std::max(clients_max.load(), now);
    send_text(client, server_info_json(options.name, session_id));
    send_text(client, advertise_json(channels));
  }

  void on_close(connection_hdl hdl) {
    const auto it = clients.find(hdl);
    if (it == clients.end()) return;
    for (const auto& [id, channel] : it->second.channel_of_subscription) --subscribers[channel];
    clients.erase(it);
    clients_now = static_cast<int>(clients.size());
    if (stopping && clients.empty()) io.stop();
  }

  void on_message(connection_hdl hdl, const Endpoint::message_ptr& message) {
    const auto it = clients.find(hdl);
    if (it == clients.end()) return;
    Client& client = it->second;
    if (message->get_opcode() != websocketpp::frame::opcode::text) {
      send_text(client, status_json(StatusLevel::kError, "binary client messages (client publishing) are not supported"));
      return;
    }
    ClientOp op;
    if (Status parsed = parse_client_op(message->get_payload(), &op); !parsed.ok()) {
      send_text(client, status_json(StatusLevel::kError, parsed.message()));
      return;
    }
    if (op.kind == ClientOp::Kind::kSubscribe) {
      for (const Subscription& s : op.subscriptions) subscribe(client, s);
    } else {
      for (uint32_t id : op.subscription_ids) unsubscribe(client, id);
    }
  }

  void subscribe(Client& client, const Subscription& s) {
    std::string refused;
    if (s.channel_id >= channels.size()) refused = "no channel " + std::to_string(s.channel_id);
    else if (client.channel_of_subscription.count(s.id)) refused = "subscription id " + std::to_string(s.id) + " is in use";
    for (const auto& [id, channel] : client.channel_of_subscription)
      if (channel == s.channel_id) refused = "already subscribed to channel " + std::to_string(s.channel_id);
    if (!refused.empty()) return send_text(client, status_json(StatusLevel::kError, "subscribe: " + refused));
    client.channel_of_subscription[s.id] = s.channel_id;
    ++subscribers[s.channel_id];
  }

  void unsubscribe(Client& client, uint32_t id) {
    const auto it = client.channel_of_subscription.find(id);
    if (it == client.channel_of_subscription.end())
      return send_text(client, status_json(StatusLevel::kError, "unsubscribe: no subscription " + std::to_string(id)));
    --subscribers[it->second];
    client.channel_of_subscription.erase(it);
  }

  void send_text(Client& client, const std::string& text) {
    websocketpp::lib::error_code ec;
    endpoint.send(client.connection, text, websocketpp::frame::opcode::text, ec);
  }

  // Queues a binary frame for a client unless its queue is full; false when dropped.
  bool send_binary(Client& client, const std::string& frame) {
    if (client.connection->get_buffered_amount() + frame.size() > options.client_queue_bytes) return false;
    websocketpp::lib::error_code ec;
    endpoint.send(client.connection, frame, websocketpp::frame::opcode::binary, ec);
    return !ec;
  }

  void deliver(uint32_t channel_id, uint64_t log_time_ns, const std::string& payload) {
    for (auto& [hdl, client] : clients)
      for (const auto& [id, channel] : client.channel_of_subscription) {
        if (channel != channel_id) continue;
        if (send_binary(client, message_data_frame(id, log_time_ns, payload))) ++sent;
        else ++dropped;
      }
  }

  void shut_down() {
    stopping = true;
    websocketpp::lib::error_code ec;
    endpoint.stop_listening(ec);
    for (auto& [hdl, client] : clients) endpoint.close(hdl, websocketpp::close::status::going_away, "server stopping", ec);
    if (clients.empty()) return io.stop();
    // A client that never reads back the close handshake is not waited for.
    close_timer.expires_after(std::chrono::milliseconds(options.close_timeout_ms));
    close_timer.async_wait([this](const asio::error_code&) { io.stop(); });
  }

  std::vector<Channel> channels;
  WsServerOptions options;
  std::string session_id = random_session_id();
  asio::io_context io;  // before the endpoint, which uses it until destroyed
  Endpoint endpoint;
  std::map<connection_hdl, Client, std::owner_less<connection_hdl>> clients;  // server thread only
  bool stopping = false;                                                       // server thread only
  std::unique_ptr<std::atomic<int>[]> subscribers;                             // [channel id]
  std::atomic<uint64_t> sent{0}, dropped{0};
  std::atomic<int> clients_now{0}, clients_max{0};
  asio::steady_timer close_timer;
  std::thread thread;
  int bound_port = 0;
};

WsServer::WsServer(std::vector<Channel> channels, WsServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(channels), std::move(options))) {}

WsServer::~WsServer() { stop(); }

Status WsServer::start() {
  Impl& s = *impl_;
  const std::string where = s.options.address + ":" + std::to_string(s.options.port);
  asio::error_code ec;
  const asio::ip::address address = asio::ip::make_address(s.options.address, ec);
  PF_CHECK(!ec) << "address '" << s.options.address << "' is not an IP address: " << ec.message();
  s.endpoint.clear_access_channels(websocketpp::log::alevel::all);
  s.endpoint.clear_error_channels(websocketpp::log::elevel::all);
  s.endpoint.init_asio(&s.io, ec);
  PF_CHECK(!ec) << "cannot set up the server: " << ec.message();
  s.endpoint.set_reuse_addr(true);  // a restarted graph rebinds a port whose old connections linger in TIME_WAIT
  s.endpoint.set_validate_handler([&s](connection_hdl h) { return s.validate(h); });
  s.endpoint.set_open_handler([&s](connection_hdl h) { s.on_open(h); });
  s.endpoint.set_close_handler([&s](connection_hdl h) { s.on_close(h); });
  s.endpoint.set_fail_handler([&s](connection_hdl h) { s.on_close(h); });
  s.endpoint.set_message_handler([&s](connection_hdl h, Endpoint::message_ptr m) { s.on_message(h, m); });
  s.endpoint.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(s.options.port)), ec);
  PF_CHECK(!ec) << "cannot listen on " << where << ": " << ec.message();
  s.endpoint.start_accept(ec);
  PF_CHECK(!ec) << "cannot accept on " << where << ": " << ec.message();
  s.bound_port = s.endpoint.get_local_endpoint(ec).port();
  PF_CHECK(!ec) << "cannot read the port bound on " << where << ": " << ec.message();
  s.thread = std::thread([&s] { s.io.run(); });
  return Status::Ok();
}

void WsServer::stop() {
  Impl& s = *impl_;
  if (!s.thread.joinable()) return;
  asio::post(s.io, [&s] { s.shut_down(); });
  s.thread.join();
}

int WsServer::port() const { return impl_->bound_port; }

bool WsServer::subscribed(uint32_t channel_id) const {
  return channel_id < impl_->channels.size() && impl_->subscribers[channel_id] > 0;
}

void WsServer::publish(uint32_t channel_id, uint64_t log_time_ns, std::shared_ptr<const std::string> payload) {
  Impl& s = *impl_;
  asio::post(s.io, [&s, channel_id, log_time_ns, payload = std::move(payload)] {
    s.deliver(channel_id, log_time_ns, *payload);
  });
}

void WsServer::send_time(uint64_t time_ns) {
  Impl& s = *impl_;
  asio::post(s.io, [&s, time_ns] {
    const std::string frame = time_frame(time_ns);
    for (auto& [hdl, client] : s.clients) s.send_binary(client, frame);
  });
}

WsServerStats WsServer::stats() const {
  const Impl& s = *impl_;
  return {s.sent, s.dropped, s.clients_now, s.clients_max};
}

}  // namespace pushflow::foxglove_bridge
