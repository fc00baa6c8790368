#pragma once
// mcap_recorder: writes graph streams into an MCAP file (the format of ROS 2 bags and Foxglove), with no ROS.
//
//   image, depth, roi, camera_info, robot_pose, object_pose, estimate, estimate_camera, prediction, robot_state,
//   object_state, push_state, odometry, imu, cmd_vel, correspondences, confidence, event  -->  [ mcap_recorder ] --> path
//
// Every input is ANY and optional: each packet is written on its own, at its stamp (log time = publish time = the
// packet's stamp, graph time in ns), so one node records streams of every rate. A connected input becomes a channel
// at its first packet, on the topic `<port>_topic` (mcap/streams.h has the defaults), in protobuf encoding with the
// project's messages.proto embedded as the schema: Foxglove, the MCAP tools and mcap_player read it.
//
// The file is chunked (chunk_size, compressed with zstd or lz4); each chunk reaches the file whole when it is full.
// close() writes the last chunk and the summary (schemas, channels, chunk index, statistics with per-channel
// counts). The executor closes every node when a run ends, also on SIGINT and SIGTERM, so such a run leaves a
// complete file. A run killed with SIGKILL leaves every complete chunk, which mcap_player recovers by scanning.
// An existing file at path is refused at open unless overwrite is true.
//
// Example config (see graphs/record_mcap.pbtxt):
//   node { name: "record" plugin: "mcap_recorder" param { key: "path" value: "run.mcap" }
//          input { port: "image" from: "world.image" } input { port: "estimate" from: "pnp.object_pose" } }

#include <mcap/writer.h>

#include <pushflow/pushflow.h>

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace pushflow::mcap_recorder {

struct McapRecorderOptions {
  std::string path;              // the file to write (its folder must exist)
  bool overwrite = false;        // replace an existing file at path
  std::string compression = "zstd";  // zstd, lz4 or none
  int64_t chunk_size = 1 << 20;  // uncompressed bytes per chunk: what a SIGKILL can lose at most
};

class McapRecorderNode : public Node {
 public:
  McapRecorderNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  struct Stream {
    std::string port, topic;
    PortType type;
    std::function<const void*(const ProcessContext&)> packet;  // this firing's packet on the port, or null
    uint16_t channel = 0;                                      // 0 until its first packet
  };
  struct DeclareStream;

  McapRecorderOptions options_;
  std::deque<Stream> streams_;  // a deque: the topic parameters are bound to its elements
  std::unique_ptr<mcap::Writer> writer_;
  std::map<std::string, uint16_t> schemas_;  // by message name
  double write_s_ = 0;  // time spent encoding and writing
  uint64_t bytes_ = 0;  // message bytes written
};

}  // namespace pushflow::mcap_recorder
