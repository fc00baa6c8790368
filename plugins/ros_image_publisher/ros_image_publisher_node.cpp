#include "ros_image_publisher_node.h"

#include <ros_messages/ros_messages.h>

#include <algorithm>

namespace pushflow::ros_image_publisher {

RosImagePublisherNode::RosImagePublisherNode() {
  image_ = declare_input<ImageFrame>("image", "frames to publish, each with its K");
  RosImagePublisherOptions& o = options_;
  bind_param("master_uri", &o.session.master_uri, "ROS master, http://HOST:PORT; empty = $ROS_MASTER_URI");
  bind_param("master_timeout_s", &o.session.master_timeout_s, "open() fails when no master answers within this, s",
             {0.01, 3600});
  bind_param("image_topic", &o.image_topic, "sensor_msgs/Image topic");
  bind_param("camera_info_topic", &o.camera_info_topic, "sensor_msgs/CameraInfo topic; empty = none");
  bind_param("encoding", &o.encoding,
             "rgb8, bgr8, bgra8, mono8, 16UC1 or 32FC1 (must fit the pixel type); empty = by pixel type");
  bind_param("frame_id", &o.frame_id, "header.frame_id of both messages (the camera's optical frame)");
}

Status RosImagePublisherNode::open(Context& ctx) {
  const RosImagePublisherOptions& o = options_;
  PF_CHECK(!o.image_topic.empty()) << "image_topic: empty; name the sensor_msgs/Image topic";
  const auto& encodings = ros_messages::supported_encodings();
  PF_CHECK(o.encoding.empty() || std::find(encodings.begin(), encodings.end(), o.encoding) != encodings.end())
      << "encoding: '" << o.encoding << "' is none of rgb8, bgr8, bgra8, mono8, 16UC1, 32FC1";
  PF_RETURN_IF_ERROR(ros_bridge::RosSession::acquire(o.session, &session_));
  image_publisher_ = session_->handle().advertise<sensor_msgs::Image>(o.image_topic, 4);
  if (!o.camera_info_topic.empty())
    camera_info_publisher_ = session_->handle().advertise<sensor_msgs::CameraInfo>(o.camera_info_topic, 4);
  published_ = 0;
  ctx.log().info("publishing sensor_msgs/Image on {}{} ({})", o.image_topic,
                 o.camera_info_topic.empty() ? "" : " and CameraInfo on " + o.camera_info_topic,
                 session_->master_uri());
  return Status::Ok();
}

Status RosImagePublisherNode::process(ProcessContext& ctx) {
  const ImageFrame& frame = *ctx.input(image_);
  msg::Header header;
  header.set_stamp_ns(ctx.stamp_ns() + session_->graph_start_ros_ns(ctx.now_ns()));
  header.set_frame_id(options_.frame_id);
  // Publish through a shared pointer: roscpp hands it to subscribers in this process without serialising it.
  auto image = boost::make_shared<sensor_msgs::Image>();
  PF_RETURN_IF_ERROR(ros_messages::to_ros_image(frame, header, options_.encoding, image.get()));
  if (camera_info_publisher_) {
    msg::CameraInfo camera = frame.camera;
    *camera.mutable_header() = header;
    auto info = boost::make_shared<sensor_msgs::CameraInfo>();
    PF_RETURN_IF_ERROR(ros_messages::to_ros_camera_info(camera, info.get()));
    info->header.stamp = image->header.stamp;
    info->header.frame_id = options_.frame_id;
    camera_info_publisher_.publish(info);  // first, so a subscriber has K when the image comes
  }
  image_publisher_.publish(image);
  ++published_;
  return Status::Ok();
}

Status RosImagePublisherNode::close(Context& ctx) {
  ctx.record_metric("images_published", static_cast<double>(published_));
  image_publisher_.shutdown();
  camera_info_publisher_.shutdown();
  session_.reset();
  return Status::Ok();
}

}  // namespace pushflow::ros_image_publisher
