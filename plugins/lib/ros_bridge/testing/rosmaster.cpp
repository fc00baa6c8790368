#include "ros_bridge/testing/rosmaster.h"

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

namespace pushflow::ros_bridge::testing {
namespace {

bool accepts_connections(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  close(fd);
  return ok;
}

}  // namespace

int free_local_port() {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return 0;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = 0;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0)
    port = ntohs(addr.sin_port);
  close(fd);
  return port;
}

Status Rosmaster::start(std::unique_ptr<Rosmaster>* out, double timeout_s) {
  std::unique_ptr<Rosmaster> m(new Rosmaster());
  m->port_ = free_local_port();
  PF_CHECK(m->port_ > 0) << "no free localhost port for rosmaster";
  m->uri_ = "http://127.0.0.1:" + std::to_string(m->port_);
  char home[] = "/tmp/pushflow_rosmaster_XXXXXX";
  PF_CHECK(mkdtemp(home)) << "cannot make a ROS_HOME folder under /tmp";
  m->home_ = home;
  const std::string port = std::to_string(m->port_);
  const pid_t pid = fork();
  PF_CHECK(pid >= 0) << "fork failed";
  if (pid == 0) {
    setpgid(0, 0);  // its own process group: the destructor stops whatever it started
    setenv("ROS_HOME", home, 1);
    execlp("rosmaster", "rosmaster", "--core", "-p", port.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  m->pid_ = pid;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      m->pid_ = -1;
      return StatusBuilder() << "rosmaster --core -p " << port << " exited at start (status " << status
                             << "; is ros-core installed?)";
    }
    if (accepts_connections(m->port_)) break;
    if (std::chrono::steady_clock::now() >= deadline)
      return StatusBuilder() << "rosmaster on port " << port << " did not come up within " << timeout_s << " s";
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  *out = std::move(m);
  return Status::Ok();
}

Rosmaster::~Rosmaster() {
  if (pid_ > 0) {
    kill(-pid_, SIGTERM);
    int status = 0;
    bool exited = false;
    for (int i = 0; i < 100 && !exited; ++i) {
      exited = waitpid(pid_, &status, WNOHANG) == pid_;
      if (!exited) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!exited) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
  }
  std::error_code ignored;
  if (!home_.empty()) std::filesystem::remove_all(home_, ignored);
}

bool spin_until(const std::function<bool()>& done, const std::function<void()>& step, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    if (step) step();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

bool send_until(const std::function<void()>& send, const std::function<bool()>& done,
                const std::function<void()>& step, double timeout_s) {
  int steps = 0;
  return spin_until(done, [&] {
    if (steps++ % 50 == 0) send();
    if (step) step();
  }, timeout_s);
}

std::unique_ptr<Rosmaster> RosmasterEnvironment::master_;

void RosmasterEnvironment::SetUp() {
  const Status status = Rosmaster::start(&master_);
  ASSERT_TRUE(status.ok()) << status.message();
  setenv("ROS_MASTER_URI", master_->uri().c_str(), 1);
}

void RosmasterEnvironment::TearDown() { master_.reset(); }

const Rosmaster* RosmasterEnvironment::master() { return master_.get(); }

}  // namespace pushflow::ros_bridge::testing
