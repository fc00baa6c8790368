#include "ros_bridge/source_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace pushflow::ros_bridge {

SourceNode::SourceNode() {
  declare_source();
  bind_param("poll_period_s", &poll_period_s_, "period of the ticks that emit what arrived, s", {1e-4, 10});
}

Status SourceNode::subscribe(Context& ctx, Subscription* subscription, Subscription::Topic topic,
                             Subscription::Handler on_message) {
  if (!queue_) queue_ = std::make_unique<ros::CallbackQueue>();
  PF_RETURN_IF_ERROR(subscription->subscribe(session(), queue_.get(), &ctx.log(), topic, queue_size(), on_message));
  subscriptions_.push_back(subscription);
  ctx.log().info("{}: subscribed to {} ({}) on {}", topic.output, topic.topic, topic.type, session().master_uri());
  return Status::Ok();
}

void SourceNode::take_arrived(ProcessContext& ctx) {
  graph_start_ros_ns_ = graph_start_ros_ns(ctx);
  queue_->callAvailable(ros::WallDuration(0));
}

void SourceNode::schedule_next_poll(ProcessContext& ctx) {
  ctx.schedule_tick(ctx.now_ns() + std::max<int64_t>(1, std::llround(poll_period_s_ * 1e9)));
}

void SourceNode::close_subscriptions(Context& ctx) {
  for (Subscription* s : subscriptions_) s->close(ctx);
  subscriptions_.clear();
  queue_.reset();
}

}  // namespace pushflow::ros_bridge
