#include "ros_image_publisher_node.h"

#include <ros_messages/ros_messages.h>

#include <algorithm>

namespace pushflow::ros_image_publisher {

RosImagePublisherNode::RosImagePublisherNode() {
  image_ = declare_input<ImageFrame>("image", "frames to publish, each with its K");
  RosImagePublisherOptions& o = options_;
  bind_param("image_topic", &o.image_topic, "sensor_msgs/Image topic");
  bind_param("camera_info_topic", &o.camera_info_topic, "sensor_msgs/CameraInfo topic; empty = none");
  bind_param("encoding", &o.encoding,
             "rgb8, bgr8, bgra8, mono8, 16UC1 or 32FC1 (must fit the pixel type); empty = by pixel type");
  bind_param("frame_id", &o.frame_id, "header.frame_id of both messages (the camera's optical frame)");
}

Status RosImagePublisherNode::open(Context& ctx) {
  const RosImagePublisherOptions& o = options_;
  const auto& encodings = ros_messages::supported_encodings();
  PF_CHECK(o.encoding.empty() || std::find(encodings.begin(), encodings.end(), o.encoding) != encodings.end())
      << "encoding: '" << o.encoding << "' is none of rgb8, bgr8, bgra8, mono8, 16UC1, 32FC1";
  PF_RETURN_IF_ERROR(acquire_session());
  PF_RETURN_IF_ERROR(image_out_.advertise<sensor_msgs::Image>(session(), "image_topic", o.image_topic, queue_size()));
  if (!o.camera_info_topic.empty())
    PF_RETURN_IF_ERROR(camera_info_out_.advertise<sensor_msgs::CameraInfo>(session(), "camera_info_topic",
                                                                           o.camera_info_topic, queue_size()));
  ctx.log().info("publishing {}{} ({})", image_out_.description(),
                 camera_info_out_.advertised() ? " and " + camera_info_out_.description() : "",
                 session().master_uri());
  return Status::Ok();
}

Status RosImagePublisherNode::process(ProcessContext& ctx) {
  const ImageFrame& frame = *ctx.input(image_);
  msg::Header header;
  int64_t stamp_ns = 0;
  PF_RETURN_IF_ERROR(ros_stamp_ns(ctx, ctx.stamp_ns(), &stamp_ns));
  header.set_stamp_ns(stamp_ns);
  header.set_frame_id(options_.frame_id);
  auto image = boost::make_shared<sensor_msgs::Image>();
  PF_RETURN_IF_ERROR(ros_messages::to_ros_image(frame, header, options_.encoding, image.get()));
  if (camera_info_out_.advertised()) {
    msg::CameraInfo camera = frame.camera;
    *camera.mutable_header() = header;
    auto info = boost::make_shared<sensor_msgs::CameraInfo>();
    PF_RETURN_IF_ERROR(ros_messages::to_ros_camera_info(camera, info.get()));
    camera_info_out_.publish(info);  // first, so a subscriber has K when the image comes
  }
  image_out_.publish(image);
  return Status::Ok();
}

Status RosImagePublisherNode::close(Context& ctx) {
  image_out_.close(ctx);
  camera_info_out_.close(ctx);
  release_session();
  return Status::Ok();
}

}  // namespace pushflow::ros_image_publisher
