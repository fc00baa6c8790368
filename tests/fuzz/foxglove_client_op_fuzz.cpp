// libFuzzer harness: what a Foxglove client sends the bridge (foxglove_bridge's parse_client_op, the text a
// WebSocket peer controls). Whatever the bytes, parsing returns a Status without throwing, an error names what is
// wrong, and the status message the server sends back about it is valid JSON, whatever bytes it quotes.
#include "fuzz_util.h"

#include "protocol.h"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pushflow::foxglove_bridge::ClientOp op;
  const pushflow::Status status = pushflow::foxglove_bridge::parse_client_op(text, &op);
  if (status.ok()) {
    PUSHFLOW_FUZZ_CHECK(op.kind == pushflow::foxglove_bridge::ClientOp::Kind::kSubscribe || op.subscriptions.empty());
    return 0;
  }
  PUSHFLOW_FUZZ_CHECK(!status.message().empty());
  const std::string reply = pushflow::foxglove_bridge::status_json(pushflow::foxglove_bridge::StatusLevel::kError,
                                                                   status.message() + ": " + text);
  PUSHFLOW_FUZZ_CHECK(!nlohmann::json::parse(reply, nullptr, false).is_discarded());
  return 0;
}
