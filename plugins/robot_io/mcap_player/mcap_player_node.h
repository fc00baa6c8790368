#pragma once
// mcap_player: plays an MCAP recording into a graph, one output port per stream (the ports of mcap_recorder).
//
//   path --> [ mcap_player ] --> image, depth, roi, camera_info, robot_pose, object_pose, estimate, estimate_camera,
//                                prediction, robot_state, object_state, push_state, odometry, imu, cmd_vel,
//                                correspondences, confidence, event
//
// Each message is emitted at its log time, as the stamp it had when it was recorded (graph time, ns), in log-time
// order. On the SIM clock the file plays as fast as the graph takes it and always the same way; on the WALL clock
// at the recorded speed. A port plays the channel whose topic is its `<port>_topic` (mcap/streams.h has the
// defaults, the recorder's); channels no port names are listed at open and not played.
//
// open() checks the file before anything plays: a file that is not MCAP, a damaged summary, or a channel whose
// schema is not the port's message are errors naming the file, the topic and the port. A file without a summary (a
// recording killed mid-run) plays the complete chunks it holds, with a warning saying how much was dropped.
//
// Example config (see graphs/replay_mcap.pbtxt):
//   node { name: "recording" plugin: "mcap_player" param { key: "path" value: "run.mcap" } }

#include <mcap/reader.h>

#include <pushflow/pushflow.h>

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace pushflow::mcap_player {

class McapPlayerNode : public Node {
 public:
  McapPlayerNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  struct Stream {
    std::string port, topic;
    std::string message;  // the protobuf message name the port's type records as
    std::function<bool(ProcessContext&, const std::string& bytes, int64_t stamp_ns)> emit;  // false: no decode
    uint64_t played = 0, failed = 0;
  };
  struct DeclareStream;
  std::string describe() const { return "mcap_player '" + path_ + "'"; }
  Status load_next_chunk();

  std::string path_;
  std::deque<Stream> streams_;  // a deque: the topic parameters are bound to its elements
  std::unique_ptr<mcap::Reader> reader_;
  std::map<uint16_t, Stream*> by_channel_;
  size_t next_chunk_ = 0;
  std::multimap<uint64_t, mcap::Message> pending_;  // loaded, not yet played, by log time (file order among equals)
};

}  // namespace pushflow::mcap_player
