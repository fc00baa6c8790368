#pragma once
// The Foxglove WebSocket protocol (subprotocol "foxglove.websocket.v1") as this bridge speaks it: the JSON of the
// server's text messages, the layout of its binary ones, and the parsing of the client operations it accepts. Pure
// functions of their arguments, so that the framing is tested without a socket.
//
//   server -> client   text   serverInfo, advertise, status
//                      binary 0x01 messageData: opcode, uint32 subscription id, uint64 log time (ns), payload
//                             0x02 time:        opcode, uint64 time (ns)              (integers little-endian)
//   client -> server   text   subscribe {subscriptions: [{id, channelId}]}, unsubscribe {subscriptionIds: [...]}
//
// Everything else a client sends is refused with a status message of level error.

#include <pushflow/status.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pushflow::foxglove_bridge {

inline constexpr char kSubprotocol[] = "foxglove.websocket.v1";

// One advertised stream. `schema` is the serialized FileDescriptorSet for "protobuf" channels (sent base64-encoded,
// as the protocol asks) and the JSON Schema text for "json" ones.
struct Channel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding;         // "protobuf" or "json"
  std::string schema_name;      // e.g. "foxglove.CompressedImage"
  std::string schema_encoding;  // "protobuf" or "jsonschema"
  std::string schema;
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

std::string server_info_json(const std::string& name, const std::string& session_id);
std::string advertise_json(const std::vector<Channel>& channels);
std::string status_json(StatusLevel level, const std::string& message);

// The binary messageData frame of one message for one subscription.
std::string message_data_frame(uint32_t subscription_id, uint64_t log_time_ns, const std::string& payload);
// The binary time frame: the server's clock, for clients that play along it.
std::string time_frame(uint64_t time_ns);

struct Subscription {
  uint32_t id = 0;  // chosen by the client
  uint32_t channel_id = 0;
};

// A parsed client text message.
struct ClientOp {
  enum class Kind { kSubscribe, kUnsubscribe };
  Kind kind = Kind::kSubscribe;
  std::vector<Subscription> subscriptions;  // kSubscribe
  std::vector<uint32_t> subscription_ids;   // kUnsubscribe
};

// Parses a client's text message. Errors (the message says why): not JSON, no "op", an op this server does not
// support, fields missing or of the wrong type.
Status parse_client_op(const std::string& text, ClientOp* op);

}  // namespace pushflow::foxglove_bridge
