#include "ros_bridge/source_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace pushflow::ros_bridge {

SourceNode::SourceNode() {
  declare_source();
  bind_param("poll_period_s", &poll_period_s_, "period of the ticks that emit what arrived, s", {1e-4, 10});
  bind_param("silence_warn_s", &silence_warn_s_,
             "warn this often, naming each topic that has sent nothing for this long, s; 0 = never", {0, 3600});
  bind_param("silence_timeout_s", &silence_timeout_s_,
             "stop the run with an error once a topic has sent nothing for this long, s; 0 = never", {0, 1e6});
}

Status SourceNode::subscribe(Context& ctx, Subscription* subscription, Subscription::Topic topic,
                             Subscription::Handler on_message) {
  if (!queue_) queue_ = std::make_unique<ros::CallbackQueue>();
  PF_RETURN_IF_ERROR(subscription->subscribe(session(), queue_.get(), &ctx.log(), topic, queue_size(), on_message));
  subscriptions_.push_back({subscription});
  ctx.log().info("{}: subscribed to {} ({}) on {}", topic.output, topic.topic, topic.type, session().master_uri());
  return Status::Ok();
}

Status SourceNode::take_arrived(ProcessContext& ctx) {
  graph_start_ros_ns_ = graph_start_ros_ns(ctx);
  queue_->callAvailable(ros::WallDuration(0));
  return watch_silence(ctx);
}

Status SourceNode::watch_silence(ProcessContext& ctx) {
  const int64_t now = ctx.now_ns();
  if (!first_tick_done_) {
    first_tick_done_ = true;
    for (Heard& h : subscriptions_) h.last_heard_ns = now;
    last_warning_ns_ = now;
  }
  const auto silent_for_s = [now](const Heard& h) { return static_cast<double>(now - h.last_heard_ns) * 1e-9; };
  const auto since = [](const Heard& h) {
    return h.heard_any ? fmt::format("since its last message at {:.2f} s", h.last_heard_ns * 1e-9)
                       : std::string("since the graph started (nothing received yet)");
  };
  // A topic that may send once (stream() false) is watched only until it has.
  const auto watched = [](const Heard& h) { return h.subscription->stream() || !h.heard_any; };
  for (Heard& h : subscriptions_) {
    if (h.subscription->received() != h.received) {
      h.received = h.subscription->received();
      h.last_heard_ns = now;
      h.heard_any = true;
    }
    if (watched(h) && silence_timeout_s_ > 0 && silent_for_s(h) >= silence_timeout_s_) {
      const std::string what = fmt::format("topic {} ({}) sent nothing for {:.1f} s {} (silence_timeout_s {}): stopping",
                                           h.subscription->topic(), h.subscription->type(), silent_for_s(h), since(h),
                                           silence_timeout_s_);
      ctx.log().error("{}", what);
      ctx.request_stop(what);
      return Status::Error(what);
    }
  }
  if (silence_warn_s_ <= 0 || static_cast<double>(now - *last_warning_ns_) * 1e-9 < silence_warn_s_) return Status::Ok();
  last_warning_ns_ = now;
  for (const Heard& h : subscriptions_) {
    if (!watched(h) || silent_for_s(h) < silence_warn_s_) continue;
    ctx.log().warn("topic {} ({}) has sent nothing for {:.1f} s {}; is it published (rostopic info {})?",
                   h.subscription->topic(), h.subscription->type(), silent_for_s(h), since(h),
                   h.subscription->topic());
  }
  return Status::Ok();
}

bool SourceNode::source_graph_ns(Subscription& subscription, int64_t ros_ns, int64_t* graph_ns) {
  if (!graph_start_ros_ns_) {
    subscription.reject("no_clock", "ROS time has not started: /use_sim_time is true and nothing has published "
                                    "/clock yet");
    return false;
  }
  return subscription.to_graph_ns(ros_ns, *graph_start_ros_ns_, graph_ns);
}

void SourceNode::schedule_next_poll(ProcessContext& ctx) {
  ctx.schedule_tick(ctx.now_ns() + std::max<int64_t>(1, std::llround(poll_period_s_ * 1e9)));
}

void SourceNode::close_subscriptions(Context& ctx) {
  for (Heard& h : subscriptions_) h.subscription->close(ctx);
  subscriptions_.clear();
  last_warning_ns_.reset();
  first_tick_done_ = false;
  queue_.reset();
}

}  // namespace pushflow::ros_bridge
