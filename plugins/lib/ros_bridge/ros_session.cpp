#include "ros_bridge/ros_session.h"

#include <ros/init.h>
#include <ros/master.h>
#include <ros/time.h>

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <thread>

namespace pushflow::ros_bridge {
namespace {

std::mutex g_mu;
std::weak_ptr<RosSession> g_session;
// roscpp reads the master URI at its first ros::init only and keeps it for the life of the process, even across
// ros::shutdown (checked with roscpp 1.15): the URI of that first init.
std::string g_first_master_uri;
// Sessions constructed and not yet destroyed: the last one to go shuts roscpp down. (A session whose last user let
// go may still be waiting for g_mu in its destructor while acquire() makes a new one; it then leaves roscpp up.)
int g_alive = 0;

// Host and port of an http://host:port[/] URI; false when it is not one.
bool parse_uri(const std::string& uri, std::string* host, std::string* port) {
  const std::string scheme = "http://";
  if (uri.compare(0, scheme.size(), scheme) != 0) return false;
  std::string rest = uri.substr(scheme.size());
  if (const size_t slash = rest.find('/'); slash != std::string::npos) rest.resize(slash);
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size()) return false;
  *host = rest.substr(0, colon);
  *port = rest.substr(colon + 1);
  return true;
}

// Whether an XML-RPC server at host:port answers a call (the master's getPid) within timeout_ms. ros::master::check()
// blocks for as long as the system's connect() timeout on a host that does not answer (minutes), and forever on one
// that accepts the connection but never replies (a firewall or proxy can), so it is only called after this says yes.
bool xmlrpc_answers(const std::string& host, const std::string& port, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  const auto ms_left = [&deadline] {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    return static_cast<int>(std::max<int64_t>(0, left.count()));
  };
  // Waits for `events` on fd until the deadline.
  const auto ready = [&ms_left](int fd, short events) {
    pollfd p{fd, events, 0};
    return poll(&p, 1, ms_left()) == 1 && (p.revents & events);
  };
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), port.c_str(), &hints, &found) != 0 || !found) return false;
  const std::string body =
      "<?xml version=\"1.0\"?><methodCall><methodName>getPid</methodName><params><param><value>"
      "<string>/pushflow_probe</string></value></param></params></methodCall>";
  const std::string request = "POST / HTTP/1.0\r\nHost: " + host + "\r\nContent-Type: text/xml\r\nContent-Length: " +
                              std::to_string(body.size()) + "\r\n\r\n" + body;
  bool answered = false;
  for (addrinfo* a = found; a && !answered && ms_left() > 0; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    int error = 0;
    socklen_t len = sizeof error;
    bool connected = connect(fd, a->ai_addr, a->ai_addrlen) == 0 ||
                     (errno == EINPROGRESS && ready(fd, POLLOUT) &&
                      getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &len) == 0 && error == 0);
    size_t sent = 0;
    while (connected && sent < request.size()) {
      const ssize_t n = send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
      if (n > 0) sent += static_cast<size_t>(n);
      else if (n < 0 && errno == EAGAIN && ready(fd, POLLOUT)) continue;
      else connected = false;
    }
    std::string reply;
    char buffer[4096];
    while (connected && reply.find("</methodResponse>") == std::string::npos && ready(fd, POLLIN)) {
      const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      reply.append(buffer, static_cast<size_t>(n));
    }
    answered = reply.rfind("HTTP/1.", 0) == 0 && reply.find("</methodResponse>") != std::string::npos;
    close(fd);
  }
  freeaddrinfo(found);
  return answered;
}

using Clock = std::chrono::steady_clock;

Status no_master(const std::string& uri, double timeout_s) {
  return StatusBuilder() << "no ROS master answers at " << uri << " within master_timeout_s = " << timeout_s
                         << " s (start one with `roscore` or `rosmaster --core -p PORT`, and point ROS_MASTER_URI "
                            "or the master_uri parameter at it)";
}

// Waits until the master answers an XML-RPC call. This runs before ros::init: roscpp takes the master URI
// of its first init for good, so a process must not init roscpp with a master that is not there.
Status wait_for_xmlrpc(const std::string& uri, double timeout_s, Clock::time_point deadline) {
  std::string host, port;
  PF_CHECK(parse_uri(uri, &host, &port)) << "ROS master URI '" << uri << "' is not of the form http://HOST:PORT";
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (xmlrpc_answers(host, port, static_cast<int>(std::clamp<int64_t>(left, 1, 500)))) return Status::Ok();
    if (Clock::now() >= deadline) return no_master(uri, timeout_s);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// Then until the master answers roscpp (ros::master::check: an XML-RPC call).
Status wait_for_answer(const std::string& uri, double timeout_s, Clock::time_point deadline) {
  for (;;) {
    if (ros::master::check()) return Status::Ok();
    if (Clock::now() >= deadline) return no_master(uri, timeout_s);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace

int64_t ros_now_ns() {
  const ros::Time t = ros::Time::now();
  return static_cast<int64_t>(t.sec) * 1'000'000'000 + static_cast<int64_t>(t.nsec);
}

Status RosSession::acquire(const SessionOptions& options, std::shared_ptr<RosSession>* out) {
  std::string uri = options.master_uri;
  if (uri.empty()) {
    const char* env = std::getenv("ROS_MASTER_URI");
    PF_CHECK(env && *env) << "no ROS master given: set ROS_MASTER_URI (e.g. http://127.0.0.1:11311) or the "
                             "master_uri parameter";
    uri = env;
  }
  std::lock_guard<std::mutex> lock(g_mu);
  if (std::shared_ptr<RosSession> running = g_session.lock()) {
    PF_CHECK(running->master_uri_ == uri) << "this process's ROS node already talks to the master at "
                                          << running->master_uri_ << "; one process has one master, not also " << uri;
    *out = std::move(running);
    return Status::Ok();
  }
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(options.master_timeout_s));
  PF_RETURN_IF_ERROR(wait_for_xmlrpc(uri, options.master_timeout_s, deadline));
  PF_CHECK(g_first_master_uri.empty() || g_first_master_uri == uri)
      << "this process's ROS node was started with the master at " << g_first_master_uri
      << ", and roscpp keeps that master for the life of the process: cannot use " << uri;
  const ros::M_string remappings{{"__master", uri}};
  ros::init(remappings, options.node_name,
            ros::init_options::NoSigintHandler | ros::init_options::AnonymousName | ros::init_options::NoRosout);
  g_first_master_uri = uri;
  // roscpp's own calls to the master (advertise, subscribe, ...) give up after this instead of retrying forever.
  ros::master::setRetryTimeout(ros::WallDuration(options.master_timeout_s));
  Status status = wait_for_answer(uri, options.master_timeout_s, deadline);
  if (!status.ok()) {
    if (g_alive == 0) ros::shutdown();
    return status;
  }
  std::shared_ptr<RosSession> session(new RosSession());
  session->master_uri_ = uri;
  session->handle_ = std::make_unique<ros::NodeHandle>();  // starts the node (ros::start)
  ++g_alive;
  g_session = session;
  *out = std::move(session);
  return Status::Ok();
}

RosSession::~RosSession() {
  std::lock_guard<std::mutex> lock(g_mu);
  handle_.reset();
  if (--g_alive == 0) ros::shutdown();
}

std::optional<int64_t> RosSession::graph_start_ros_ns(int64_t graph_now_ns) {
  std::lock_guard<std::mutex> lock(mu_);
  // ros::Time::isValid() is false while /use_sim_time is set and no /clock has come (ROS time stands at 0).
  if (!graph_start_ros_ns_ && ros::Time::isValid()) graph_start_ros_ns_ = ros_now_ns() - graph_now_ns;
  return graph_start_ros_ns_;
}

std::optional<int64_t> RosSession::graph_start_ros_ns() const {
  std::lock_guard<std::mutex> lock(mu_);
  return graph_start_ros_ns_;
}

}  // namespace pushflow::ros_bridge
