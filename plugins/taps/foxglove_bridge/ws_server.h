#pragma once
// WsServer: a Foxglove WebSocket server (protocol.h) on websocketpp, serving a fixed set of channels.
//
// Threading. start() binds, listens and starts one thread that runs the server's asio io_context; every websocketpp
// call happens on that thread. publish() and send_time() may be called from any thread: they only post the
// message to the server thread and return at once, so a caller never waits on a socket. subscribed() reads a
// counter kept by the server thread.
//
// Drop policy. Each client has a bounded send queue: a message for a client whose queued bytes (websocketpp's
// buffered amount) would pass `client_queue_bytes` is dropped for that client and counted; the client keeps its
// subscriptions and gets the messages that fit once it reads again. The kernel's send buffer of a client socket is
// fixed (128 KiB asked), so that what a slow client has pending stays near that bound. Clients may come and go at
// any time.
//
// stop() (and the destructor) closes the connections, waits at most `close_timeout_ms` for them to close, and
// joins the thread.

#include "protocol.h"

#include <pushflow/status.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pushflow::foxglove_bridge {

struct WsServerOptions {
  std::string address = "127.0.0.1";  // interface to listen on
  int port = 8765;                     // 0: an ephemeral port (port() tells which)
  uint64_t client_queue_bytes = 1u << 20;  // per client: bytes queued for sending before new messages are dropped
  std::string name = "pushflow";       // the serverInfo name
  int close_timeout_ms = 1000;         // stop(): how long to wait for clients to close
};

struct WsServerStats {
  uint64_t messages_sent = 0;     // messageData frames handed to a client's queue
  uint64_t messages_dropped = 0;  // messageData frames dropped for a full client queue
  int clients = 0;                // connected now
  int clients_max = 0;            // most connected at once
};

class WsServer {
 public:
  WsServer(std::vector<Channel> channels, WsServerOptions options);
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  // Binds address:port and starts the server thread. Errors: an address that does not parse, a port in use or not
  // permitted (the message names address:port).
  Status start();
  void stop();
  int port() const;  // the bound port, once started

  // True when a client subscribes to the channel: encode a message only then.
  bool subscribed(uint32_t channel_id) const;
  // Sends `payload` to the channel's subscribers, stamped log_time_ns.
  void publish(uint32_t channel_id, uint64_t log_time_ns, std::shared_ptr<const std::string> payload);
  // Sends a time message to every client.
  void send_time(uint64_t time_ns);

  WsServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushflow::foxglove_bridge
