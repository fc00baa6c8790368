#include "protocol.h"

#include <nlohmann/json.hpp>
#include <websocketpp/base64/base64.hpp>

namespace pushflow::foxglove_bridge {
namespace {

using nlohmann::json;

void append_le(uint64_t value, int bytes, std::string* out) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

// The unsigned 32-bit integer at `key` of `object`, or an error naming `what`.
Status read_id(const json& object, const char* key, const std::string& what, uint32_t* id) {
  const auto it = object.find(key);
  PF_CHECK(it != object.end() && it->is_number_unsigned() && it->get<uint64_t>() <= UINT32_MAX)
      << what << ": '" << key << "' must be an unsigned 32-bit integer";
  *id = it->get<uint32_t>();
  return Status::Ok();
}

}  // namespace

std::string server_info_json(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", {"time"}},
              {"supportedEncodings", json::array()},  // for client publishing, which this server does not take
              {"metadata", {{"framework", "pushflow"}}},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels) {
    const bool binary_schema = c.schema_encoding == "protobuf";
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schemaEncoding", c.schema_encoding},
                    {"schema", binary_schema ? websocketpp::base64_encode(c.schema) : c.schema}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status_json(StatusLevel level, const std::string& message) {
  // Replaces invalid UTF-8 (a client's bytes quoted back) instead of throwing.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string message_data_frame(uint32_t subscription_id, uint64_t log_time_ns, const std::string& payload) {
  std::string frame;
  frame.reserve(1 + 4 + 8 + payload.size());
  frame.push_back(0x01);
  append_le(subscription_id, 4, &frame);
  append_le(log_time_ns, 8, &frame);
  frame += payload;
  return frame;
}

std::string time_frame(uint64_t time_ns) {
  std::string frame(1, 0x02);
  append_le(time_ns, 8, &frame);
  return frame;
}

Status parse_client_op(const std::string& text, ClientOp* op) {
  const json message = json::parse(text, nullptr, /*allow_exceptions=*/false);
  PF_CHECK(!message.is_discarded()) << "client message is not JSON";
  PF_CHECK(message.is_object() && message.contains("op") && message["op"].is_string())
      << "client message has no \"op\" string";
  const std::string name = message["op"].get<std::string>();
  *op = ClientOp{};
  if (name == "subscribe") {
    op->kind = ClientOp::Kind::kSubscribe;
    PF_CHECK(message.contains("subscriptions") && message["subscriptions"].is_array())
        << "subscribe: 'subscriptions' must be an array";
    for (const json& s : message["subscriptions"]) {
      PF_CHECK(s.is_object()) << "subscribe: each subscription must be an object {id, channelId}";
      Subscription sub;
      PF_RETURN_IF_ERROR(read_id(s, "id", "subscribe", &sub.id));
      PF_RETURN_IF_ERROR(read_id(s, "channelId", "subscribe", &sub.channel_id));
      op->subscriptions.push_back(sub);
    }
    return Status::Ok();
  }
  if (name == "unsubscribe") {
    op->kind = ClientOp::Kind::kUnsubscribe;
    PF_CHECK(message.contains("subscriptionIds") && message["subscriptionIds"].is_array())
        << "unsubscribe: 'subscriptionIds' must be an array";
    for (const json& id : message["subscriptionIds"]) {
      PF_CHECK(id.is_number_unsigned() && id.get<uint64_t>() <= UINT32_MAX)
          << "unsubscribe: each subscription id must be an unsigned 32-bit integer";
      op->subscription_ids.push_back(id.get<uint32_t>());
    }
    return Status::Ok();
  }
  return StatusBuilder() << "unsupported op '" << name << "' (this server takes subscribe and unsubscribe)";
}

}  // namespace pushflow::foxglove_bridge
