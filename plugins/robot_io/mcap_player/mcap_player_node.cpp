#include "mcap_player_node.h"

#include <mcap/streams.h>
#include <message_schema/message_schema.h>

#include <spdlog/spdlog.h>

namespace pushflow::mcap_player {

// Declares one output per stream of mcap/streams.h, and its topic parameter.
struct McapPlayerNode::DeclareStream {
  McapPlayerNode* node;
  template <class T>
  void operator()(const mcap::Stream<T>& s) {
    const OutputPort<T> port = node->declare_output<T>(s.port, s.doc);
    Stream& stream = node->streams_.emplace_back();
    stream.port = s.port;
    stream.topic = s.topic;
    stream.message = message_schema::recorded_message(port_type_of<T>().name)->full_name();
    stream.emit = [port](ProcessContext& ctx, const std::string& bytes, int64_t stamp_ns) {
      T value;
      if (!PortTraits<T>::decode(bytes, &value)) return false;
      ctx.emit(port, std::move(value), stamp_ns);
      return true;
    };
    node->bind_param(stream.port + "_topic", &stream.topic, "topic played on " + stream.port);
  }
};

McapPlayerNode::McapPlayerNode() {
  declare_source();
  DeclareStream declare{this};
  mcap::for_each_stream(declare);
  bind_required_param("path", &path_, "the MCAP file to play");
}

Status McapPlayerNode::open(Context& ctx) {
  by_channel_.clear();
  pending_.clear();
  next_chunk_ = 0;
  for (Stream& s : streams_) s.played = s.failed = 0;
  PF_RETURN_IF_ERROR(mcap::Reader::open(path_, &reader_).prepend("path: "));
  const mcap::Contents& c = reader_->contents();
  if (!c.complete)
    ctx.log().warn("{} has no summary (a recording cut short): {} complete chunks recovered by scanning, the {} bytes "
                   "after them dropped",
                   describe(), c.chunks.size(), c.dropped_bytes);
  std::string unplayed;
  for (const auto& [id, channel] : c.channels) {
    Stream* stream = nullptr;
    for (Stream& s : streams_)
      if (s.topic == channel.topic) stream = &s;
    if (!stream) {
      unplayed += (unplayed.empty() ? "'" : ", '") + channel.topic + "'";
      continue;
    }
    const auto schema = c.schemas.find(channel.schema_id);
    const std::string name = schema == c.schemas.end() ? "(none)" : schema->second.name;
    if (channel.message_encoding != "protobuf" || name != stream->message)
      return StatusBuilder() << describe() << " topic '" << channel.topic << "' holds " << channel.message_encoding
                             << " messages of schema " << name << ", but port " << stream->port << " plays "
                             << stream->message << " (protobuf)";
    by_channel_[id] = stream;
    const auto count = c.channel_message_counts.find(id);
    ctx.log().info("{}: {} plays '{}'{}", describe(), stream->port, channel.topic,
                   count == c.channel_message_counts.end() ? "" : fmt::format(" ({} messages)", count->second));
  }
  if (!unplayed.empty()) ctx.log().info("{}: no port plays {}", describe(), unplayed);
  return Status::Ok();
}

Status McapPlayerNode::load_next_chunk() {
  std::vector<mcap::Message> messages;
  PF_RETURN_IF_ERROR(reader_->read_chunk(next_chunk_++, &messages).prepend(describe() + ": "));
  for (mcap::Message& m : messages)
    if (by_channel_.count(m.channel_id)) pending_.emplace(m.log_time, std::move(m));
  return Status::Ok();
}

Status McapPlayerNode::process(ProcessContext& ctx) {
  if (!reader_) return Status::Ok();
  const std::vector<mcap::ChunkInfo>& chunks = reader_->contents().chunks;
  for (;;) {
    // A chunk is loaded before any message after its start is played, so that messages play in log-time order.
    while (next_chunk_ < chunks.size() &&
           (pending_.empty() || chunks[next_chunk_].start_time <= pending_.begin()->first))
      if (Status s = load_next_chunk(); !s.ok()) {
        reader_.reset();  // the rest of the file cannot be trusted: the stream ends here
        return s;
      }
    if (pending_.empty()) break;
    const uint64_t t = pending_.begin()->first;
    if (static_cast<int64_t>(t) > ctx.now_ns()) {
      ctx.schedule_tick(static_cast<int64_t>(t));
      return Status::Ok();
    }
    const mcap::Message m = std::move(pending_.begin()->second);
    pending_.erase(pending_.begin());
    Stream& s = *by_channel_.at(m.channel_id);
    if (!s.emit(ctx, m.data, static_cast<int64_t>(t))) {
      if (s.failed++ == 0)
        ctx.log().warn("{} topic '{}': a message at {} ns does not decode as {}; skipping such messages", describe(),
                       s.topic, t, s.message);
    } else {
      ++s.played;
    }
  }
  for (const Stream& s : streams_)
    if (s.played || s.failed)
      ctx.log().info("{}: {} played {} messages of '{}'{}", describe(), s.port, s.played, s.topic,
                     s.failed ? fmt::format(", skipped {} that did not decode", s.failed) : "");
  reader_.reset();
  return Status::Ok();
}

Status McapPlayerNode::close(Context& ctx) {
  (void)ctx;
  reader_.reset();
  return Status::Ok();
}

}  // namespace pushflow::mcap_player
