#include "ros_messages/ros_messages.h"

#include <limits>

namespace pushflow::ros_messages {

Status to_ros_time(int64_t stamp_ns, ros::Time* out) {
  constexpr int64_t kNsPerS = 1'000'000'000;
  PF_CHECK(stamp_ns >= 0) << "stamp " << stamp_ns << " ns is before 1970: ros::Time cannot hold it";
  const int64_t seconds = stamp_ns / kNsPerS;
  PF_CHECK(seconds <= std::numeric_limits<uint32_t>::max())
      << "stamp " << stamp_ns << " ns is after 2106: ros::Time cannot hold it";
  *out = ros::Time(static_cast<uint32_t>(seconds), static_cast<uint32_t>(stamp_ns % kNsPerS));
  return Status::Ok();
}

int64_t from_ros_time(const ros::Time& t) {
  return static_cast<int64_t>(t.sec) * 1'000'000'000 + static_cast<int64_t>(t.nsec);
}

Status to_ros_header(const msg::Header& header, std_msgs::Header* out) {
  PF_RETURN_IF_ERROR(to_ros_time(header.stamp_ns(), &out->stamp));
  out->frame_id = header.frame_id();
  return Status::Ok();
}

msg::Header from_ros_header(const std_msgs::Header& header) {
  msg::Header out;
  out.set_stamp_ns(from_ros_time(header.stamp));
  out.set_frame_id(header.frame_id);
  return out;
}

}  // namespace pushflow::ros_messages
