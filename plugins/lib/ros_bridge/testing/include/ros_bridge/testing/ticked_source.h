#pragma once
// A ROS source node under test (ros_image_source, ros_pose_source), ticked in real time against the test binary's
// rosmaster (rosmaster.h): each tick() advances the fake graph clock by 2 ms and lets ROS deliver. The test's own
// publishers share the process's ROS session with the node.
//
//   TickedSource<RosPoseSourceNode> s([](FakeProcessContext& c) { c.set_param("topic", std::string("/a/pose")); });
//   ASSERT_TRUE(s.open().ok());
//   ros::Publisher p = s.advertise_connected<geometry_msgs::PoseStamped>("/a/pose");
//   p.publish(...);
//   ASSERT_TRUE(s.wait_outputs<msg::Pose>("pose", 1));

#include <pushflow/testing/fake_process_context.h>
#include <ros_bridge/ros_session.h>
#include <ros_bridge/testing/rosmaster.h>

#include <ros/publisher.h>
#include <ros/time.h>

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

namespace pushflow::ros_bridge::testing {

// ROS time of a stamp in ns since 1970.
inline ros::Time ros_time(int64_t ns) {
  return ros::Time(static_cast<uint32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000));
}

template <class SourceNode>
class TickedSource {
 public:
  static constexpr int64_t kTickNs = 2'000'000;

  explicit TickedSource(const std::function<void(pushflow::testing::FakeProcessContext&)>& set = {}) : ctx_(node_) {
    if (set) set(ctx_);
  }
  ~TickedSource() {
    if (opened_) (void)node_.close(ctx_);
  }

  // Opens the node and ticks it once, which fixes the graph's start in ROS time.
  Status open() {
    Status s = node_.open(ctx_);
    opened_ = s.ok();
    if (s.ok()) s = RosSession::acquire({}, &session_);
    if (s.ok()) tick();
    return s;
  }
  // Closes the node now (its metrics are in ctx().metrics() afterwards).
  Status close() {
    opened_ = false;
    return node_.close(ctx_);
  }
  void tick() {
    ASSERT_TRUE(ctx_.run_source(node_, t_).ok());
    t_ += kTickNs;
  }
  // Ticks until `count` packets are on `port` (or 5 s of wall time).
  template <class T>
  bool wait_outputs(const std::string& port, size_t count) {
    return spin_until([&] { return ctx_.outputs<T>(port).size() >= count; }, [&] { tick(); });
  }
  // Ticks for `seconds` of wall time (to see that nothing more comes).
  void tick_for(double seconds) {
    spin_until([] { return false; }, [&] { tick(); }, seconds);
  }
  // A publisher of M on `topic`, once the node has subscribed to it.
  template <class M>
  ros::Publisher advertise_connected(const std::string& topic) {
    ros::Publisher p = session_->handle().advertise<M>(topic, 20);
    EXPECT_TRUE(spin_until([&] { return p.getNumSubscribers() > 0; }, [&] { tick(); })) << topic;
    return p;
  }

  int64_t graph_start() const { return *session_->graph_start_ros_ns(); }
  pushflow::testing::FakeProcessContext& ctx() { return ctx_; }
  SourceNode& node() { return node_; }

 private:
  SourceNode node_;
  pushflow::testing::FakeProcessContext ctx_;
  std::shared_ptr<RosSession> session_;
  int64_t t_ = 0;
  bool opened_ = false;
};

}  // namespace pushflow::ros_bridge::testing
