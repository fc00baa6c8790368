#pragma once
// A ROS master for tests: `rosmaster --core -p PORT` on a free localhost port, started by the test and stopped with
// it, so tests need no roscore running, use no fixed port and leave no process behind.
//
//   std::unique_ptr<pushflow::ros_bridge::testing::Rosmaster> master;
//   ASSERT_TRUE(Rosmaster::start(&master).ok());
//   setenv("ROS_MASTER_URI", master->uri().c_str(), 1);
//   ...                                         // the destructor stops it (SIGTERM, then SIGKILL)
//
// roscpp keeps the first master it was given for the life of the process (see ros_bridge/ros_session.h), so a test
// binary starts one master for all its tests, e.g. in a ::testing::Environment (RosmasterEnvironment below).
// The master's log folder is a temporary ROS_HOME that is removed with it.

#include <pushflow/status.h>

#include <gtest/gtest.h>

#include <sys/types.h>

#include <functional>
#include <memory>
#include <string>

namespace pushflow::ros_bridge::testing {

class Rosmaster {
 public:
  // Starts a master and waits until it accepts connections (up to timeout_s); error when rosmaster is missing or
  // does not come up.
  static Status start(std::unique_ptr<Rosmaster>* out, double timeout_s = 20.0);
  ~Rosmaster();  // stops the master and its process group, waits for them
  Rosmaster(const Rosmaster&) = delete;
  Rosmaster& operator=(const Rosmaster&) = delete;

  int port() const { return port_; }
  const std::string& uri() const { return uri_; }  // http://127.0.0.1:PORT
  pid_t pid() const { return pid_; }

 private:
  Rosmaster() = default;
  pid_t pid_ = -1;
  int port_ = 0;
  std::string uri_, home_;
};

// A free TCP port on 127.0.0.1 (bound and released; the caller should take it at once).
int free_local_port();

// Calls `step` (e.g. spins a callback queue, ticks a node) every millisecond until `done` holds or timeout_s passes
// (wall time); returns done(). For waiting on ROS connections and deliveries, which take real time.
bool spin_until(const std::function<bool()>& done, const std::function<void()>& step = {}, double timeout_s = 5.0);

// Calls `send` about every 50 ms, and `step` every millisecond, until `done` holds or timeout_s passes; returns
// done(). For a first message from a publisher under test: a subscriber lists the publisher before the publisher has
// finished the connection, and ROS 1 delivers nothing published in between, so one send after the subscriber sees
// the publisher may reach nobody.
bool send_until(const std::function<void()>& send, const std::function<bool()>& done,
                const std::function<void()>& step, double timeout_s = 5.0);

// One master for a whole test binary: registered with ::testing::AddGlobalTestEnvironment, it starts the master and
// sets ROS_MASTER_URI before the first test, and stops it after the last.
class RosmasterEnvironment : public ::testing::Environment {
 public:
  void SetUp() override;
  void TearDown() override;
  static const Rosmaster* master();  // null before SetUp or when it failed

 private:
  static std::unique_ptr<Rosmaster> master_;
};

}  // namespace pushflow::ros_bridge::testing
