#include "ros_bridge/publication.h"

namespace pushflow::ros_bridge {

void Publication::close(Context& ctx) {
  if (!publisher_) return;
  ctx.record_metric(name_ + "_published", static_cast<double>(published_));
  publisher_.shutdown();
  publisher_ = ros::Publisher();
}

}  // namespace pushflow::ros_bridge
