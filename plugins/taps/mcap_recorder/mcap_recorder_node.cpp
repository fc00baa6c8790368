#include "mcap_recorder_node.h"

#include <mcap/streams.h>
#include <message_schema/message_schema.h>
#include <output_files/overwrite.h>

#include <chrono>
#include <map>

namespace pushflow::mcap_recorder {

// Declares one ANY input per stream of mcap/streams.h, and its topic parameter.
struct McapRecorderNode::DeclareStream {
  McapRecorderNode* node;
  template <class T>
  void operator()(const mcap::Stream<T>& s) {
    const InputPort<T> port = node->declare_input<T>(s.port, s.doc, InputWiring::any().optional());
    Stream& stream = node->streams_.emplace_back();
    stream.port = s.port;
    stream.topic = s.topic;
    stream.type = port_type_of<T>();
    stream.packet = [port](const ProcessContext& ctx) -> const void* { return ctx.input(port); };
    node->bind_param(stream.port + "_topic", &stream.topic, "topic of " + stream.port + " in the file");
  }
};

McapRecorderNode::McapRecorderNode() {
  DeclareStream declare{this};
  mcap::for_each_stream(declare);
  bind_required_param("path", &options_.path, "the MCAP file to write");
  bind_param("overwrite", &options_.overwrite, "replace an existing file at path");
  bind_choice("compression", &options_.compression, {"zstd", "lz4", "none"}, "chunk compression");
  bind_param("chunk_size", &options_.chunk_size,
             "uncompressed bytes of a chunk before it is written (what a killed run can lose at most)",
             {1024, 1 << 28});
}

Status McapRecorderNode::open(Context& ctx) {
  for (Stream& s : streams_) s.channel = 0;
  schemas_.clear();
  write_s_ = 0;
  bytes_ = 0;
  PF_RETURN_IF_ERROR(output_files::check_overwrite("path", options_.path, options_.overwrite));
  mcap::WriterOptions w;
  w.compression = options_.compression == "zstd" ? mcap::Compression::kZstd
                  : options_.compression == "lz4" ? mcap::Compression::kLz4
                                                  : mcap::Compression::kNone;
  w.chunk_size = static_cast<uint64_t>(options_.chunk_size);
  PF_RETURN_IF_ERROR(mcap::Writer::open(options_.path, w, &writer_).prepend("path: "));
  ctx.log().info("recording into '{}' ({} chunks of {} kB)", options_.path, options_.compression,
                 options_.chunk_size / 1024);
  return Status::Ok();
}

Status McapRecorderNode::process(ProcessContext& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  for (Stream& s : streams_) {
    const void* value = s.packet(ctx);
    if (!value) continue;
    if (ctx.stamp_ns() < 0)
      return StatusBuilder() << s.port << ": a packet stamped " << ctx.stamp_ns() << " ns (before 0) is not recorded";
    if (s.channel == 0) {
      const google::protobuf::Descriptor* message = message_schema::recorded_message(s.type.name);
      if (!message) return StatusBuilder() << s.port << ": type " << s.type.name << " has no protobuf schema";
      auto [schema, added] = schemas_.emplace(message->full_name(), 0);
      if (added)
        schema->second =
            writer_->add_schema(message->full_name(), "protobuf", message_schema::file_descriptor_set(*message));
      s.channel = writer_->add_channel(schema->second, s.topic, "protobuf", {{"port", s.port}});
    }
    std::string bytes;
    if (!s.type.encode(value, &bytes)) return StatusBuilder() << s.port << ": the packet does not serialize";
    PF_RETURN_IF_ERROR(writer_->write(s.channel, static_cast<uint64_t>(ctx.stamp_ns()), bytes).prepend(s.port + ": "));
    bytes_ += bytes.size();
  }
  write_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return Status::Ok();
}

Status McapRecorderNode::close(Context& ctx) {
  if (!writer_) return Status::Ok();
  const uint64_t messages = writer_->message_count();
  const auto t0 = std::chrono::steady_clock::now();
  Status s = writer_->close();
  write_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double mb = static_cast<double>(bytes_) * 1e-6;
  const double file_mb = static_cast<double>(writer_->bytes_written()) * 1e-6;
  ctx.log().info("wrote {} messages ({:.1f} MB, {:.1f} MB in the file) into '{}': {:.0f} MB/s of messages", messages,
                 mb, file_mb, options_.path, write_s_ > 0 ? mb / write_s_ : 0.0);
  ctx.record_metric("mcap_messages", static_cast<double>(messages));
  ctx.record_metric("mcap_file_mb", file_mb);
  if (write_s_ > 0) ctx.record_metric("mcap_write_mb_per_s", mb / write_s_);
  writer_.reset();
  return s;
}

}  // namespace pushflow::mcap_recorder
