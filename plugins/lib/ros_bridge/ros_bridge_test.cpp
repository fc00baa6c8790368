// The shared ROS node: one per process, refcounted, a clear error when there is no master (within the timeout,
// never a hang), and one graph-start offset for all the bridge nodes of a graph, which on simulated ROS time waits
// for the clock.
#include "ros_bridge/publication.h"
#include "ros_bridge/ros_session.h"
#include "ros_bridge/testing/rosmaster.h"

#include <pushflow/testing/fake_process_context.h>

#include <geometry_msgs/Twist.h>
#include <ros/master.h>
#include <rosgraph_msgs/Clock.h>

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>

namespace pushflow::ros_bridge {
namespace {

using testing::RosmasterEnvironment;

const ::testing::Environment* const kMaster = ::testing::AddGlobalTestEnvironment(new RosmasterEnvironment);

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(RosSession, NoMasterOnAPortIsAnErrorNamingItWithinTheTimeout) {
  const std::string uri = "http://127.0.0.1:" + std::to_string(testing::free_local_port());
  SessionOptions options;
  options.master_uri = uri;
  options.master_timeout_s = 0.5;
  std::shared_ptr<RosSession> session;
  const auto t0 = std::chrono::steady_clock::now();
  const Status status = RosSession::acquire(options, &session);
  const double took_s = seconds_since(t0);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(session, nullptr);
  EXPECT_NE(status.message().find("no ROS master answers at " + uri), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("master_timeout_s = 0.5"), std::string::npos) << status.message();
  EXPECT_GE(took_s, 0.45);
  EXPECT_LT(took_s, 2.0);
}

// A port that accepts connections and never replies (a listening socket nobody serves): roscpp's own check would
// wait for the reply forever; the deadline holds.
TEST(RosSession, APortThatAcceptsButNeverRepliesIsAnErrorWithinTheTimeout) {
  const int server = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(server, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(server, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(server, 8), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(getsockname(server, reinterpret_cast<sockaddr*>(&address), &length), 0);
  SessionOptions options;
  options.master_uri = "http://127.0.0.1:" + std::to_string(ntohs(address.sin_port));
  options.master_timeout_s = 0.5;
  std::shared_ptr<RosSession> session;
  const auto t0 = std::chrono::steady_clock::now();
  const Status status = RosSession::acquire(options, &session);
  const double took_s = seconds_since(t0);
  close(server);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no ROS master answers at " + options.master_uri), std::string::npos)
      << status.message();
  EXPECT_LT(took_s, 2.0);
}

// A host that drops packets (or, behind some proxies, accepts and never replies): the deadline holds all the same.
TEST(RosSession, AHostThatDoesNotAnswerIsAnErrorWithinTheTimeout) {
  SessionOptions options;
  options.master_uri = "http://10.255.255.1:11311";
  options.master_timeout_s = 0.5;
  std::shared_ptr<RosSession> session;
  const auto t0 = std::chrono::steady_clock::now();
  const Status status = RosSession::acquire(options, &session);
  EXPECT_FALSE(status.ok());
  EXPECT_LT(seconds_since(t0), 2.0);
}

TEST(RosSession, AMalformedUriIsAnError) {
  SessionOptions options;
  options.master_uri = "127.0.0.1:11311";
  std::shared_ptr<RosSession> session;
  const Status status = RosSession::acquire(options, &session);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("is not of the form http://HOST:PORT"), std::string::npos) << status.message();
}

TEST(RosSession, WithoutRosMasterUriOrParameterIsAnError) {
  const std::string saved = std::getenv("ROS_MASTER_URI") ? std::getenv("ROS_MASTER_URI") : "";
  unsetenv("ROS_MASTER_URI");
  std::shared_ptr<RosSession> session;
  const Status status = RosSession::acquire(SessionOptions{}, &session);
  setenv("ROS_MASTER_URI", saved.c_str(), 1);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("set ROS_MASTER_URI"), std::string::npos) << status.message();
}

TEST(RosSession, IsSharedAndFixesOneGraphStartForAllItsUsers) {
  ASSERT_NE(RosmasterEnvironment::master(), nullptr);
  std::shared_ptr<RosSession> a, b;
  ASSERT_TRUE(RosSession::acquire(SessionOptions{}, &a).ok());  // from ROS_MASTER_URI
  ASSERT_TRUE(RosSession::acquire(SessionOptions{}, &b).ok());
  EXPECT_EQ(a, b);
  EXPECT_EQ(a->master_uri(), RosmasterEnvironment::master()->uri());
  EXPECT_FALSE(a->graph_start_ros_ns().has_value());
  const int64_t before = ros_now_ns();
  const int64_t start = *a->graph_start_ros_ns(/*graph_now_ns=*/2'000'000'000);
  const int64_t after = ros_now_ns();
  EXPECT_GE(start, before - 2'000'000'000);
  EXPECT_LE(start, after - 2'000'000'000);
  EXPECT_EQ(*b->graph_start_ros_ns(/*graph_now_ns=*/5'000'000'000), start) << "the first caller fixes it";
}

TEST(RosSession, AnotherMasterWhileOneIsInUseIsAnError) {
  std::shared_ptr<RosSession> a, b;
  ASSERT_TRUE(RosSession::acquire(SessionOptions{}, &a).ok());
  SessionOptions other;
  other.master_uri = "http://127.0.0.1:1";
  const Status status = RosSession::acquire(other, &b);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("one process has one master"), std::string::npos) << status.message();
}

TEST(RosSession, StartsAgainAfterItsLastUserLetGo) {
  std::shared_ptr<RosSession> a;
  ASSERT_TRUE(RosSession::acquire(SessionOptions{}, &a).ok());
  a->graph_start_ros_ns(0);
  a.reset();  // roscpp shut down
  ASSERT_TRUE(RosSession::acquire(SessionOptions{}, &a).ok());
  EXPECT_FALSE(a->graph_start_ros_ns().has_value()) << "a new graph, a new offset";
  EXPECT_TRUE(ros::master::check());
}

// A bag played with `rosbag play --clock` after the graph started: ROS time is simulated (/use_sim_time) and stands
// at 0 until the first /clock message, so there is no offset until then; the first call after it fixes the offset
// from the clock's time, and a later clock does not move it.
TEST(RosSession, OnSimulatedTimeTheOffsetIsFixedOnceTheClockHasStarted) {
  {
    std::shared_ptr<RosSession> s;
    ASSERT_TRUE(RosSession::acquire(SessionOptions{}, &s).ok());
    s->handle().setParam("/use_sim_time", true);
  }  // roscpp shut down: it reads /use_sim_time when it starts again
  std::shared_ptr<RosSession> a;
  ASSERT_TRUE(RosSession::acquire(SessionOptions{}, &a).ok());
  a->handle().setParam("/use_sim_time", false);  // for whatever starts after this test
  EXPECT_FALSE(a->graph_start_ros_ns(/*graph_now_ns=*/1'000'000'000).has_value()) << "no clock yet";
  EXPECT_FALSE(a->graph_start_ros_ns().has_value());
  ros::Publisher clock = a->handle().advertise<rosgraph_msgs::Clock>("/clock", 1);
  rosgraph_msgs::Clock now;
  now.clock = ros::Time(1000, 0);
  ASSERT_TRUE(testing::send_until([&] { clock.publish(now); }, [] { return ros::Time::isValid(); }, {}))
      << "the clock did not reach roscpp";
  EXPECT_EQ(*a->graph_start_ros_ns(/*graph_now_ns=*/3'000'000'000), 997'000'000'000);
  now.clock = ros::Time(2000, 0);
  clock.publish(now);
  EXPECT_EQ(*a->graph_start_ros_ns(/*graph_now_ns=*/4'000'000'000), 997'000'000'000) << "fixed once";
}

// What every publisher node shares: an empty topic is an error that names the parameter, each send is counted, and
// the count is the metric <name>_published.
TEST(Publication, AnEmptyTopicIsAnErrorNamingItsParameterAndEachSendIsCounted) {
  std::shared_ptr<RosSession> session;
  ASSERT_TRUE(RosSession::acquire(SessionOptions{}, &session).ok());
  Publication out("cmd_vel");
  const Status status = out.advertise<geometry_msgs::Twist>(*session, "topic", "", 1);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(), "topic: empty; name the geometry_msgs/Twist topic");
  EXPECT_FALSE(out.advertised());
  ASSERT_TRUE(out.advertise<geometry_msgs::Twist>(*session, "topic", "/publication/cmd_vel", 1).ok());
  EXPECT_TRUE(out.advertised());
  EXPECT_EQ(out.description(), "geometry_msgs/Twist on /publication/cmd_vel");
  out.publish(boost::make_shared<geometry_msgs::Twist>());
  out.publish(boost::make_shared<geometry_msgs::Twist>());
  pushflow::testing::FakeProcessContext ctx{NodeContract{}};
  out.close(ctx);
  EXPECT_EQ(ctx.metrics().at("cmd_vel_published"), 2.0);
  EXPECT_FALSE(out.advertised());
}

}  // namespace
}  // namespace pushflow::ros_bridge
