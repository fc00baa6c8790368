#pragma once
// One topic a publisher node advertises (ros_*_publisher): advertising it with an error that names the parameter,
// publishing with a count, and the count as the metric <name>_published.
//
//   Publication image_("image");
//   open():    PF_RETURN_IF_ERROR(image_.advertise<sensor_msgs::Image>(session(), "image_topic", topic, queue));
//   process(): image_.publish(message);
//   close():   image_.close(ctx);

#include <ros_bridge/ros_session.h>

#include <pushflow/node.h>

#include <ros/message_traits.h>
#include <ros/publisher.h>

#include <boost/shared_ptr.hpp>

#include <cstdint>
#include <string>

namespace pushflow::ros_bridge {

class Publication {
 public:
  // `name`: what goes out, e.g. the input port ("image", "camera_info", "pose", "cmd_vel").
  explicit Publication(std::string name) : name_(std::move(name)) {}

  // Advertises M on `topic`. Error when the topic is empty or roscpp refuses it; `param` names the parameter that
  // set it.
  template <class M>
  Status advertise(RosSession& session, const std::string& param, const std::string& topic, uint32_t queue_size) {
    type_ = ros::message_traits::datatype<M>();
    topic_ = topic;
    PF_CHECK(!topic.empty()) << param << ": empty; name the " << type_ << " topic";
    publisher_ = session.handle().advertise<M>(topic, queue_size);
    PF_CHECK(publisher_) << param << ": cannot advertise " << type_ << " on " << topic;
    published_ = 0;
    return Status::Ok();
  }

  // Through a shared pointer: roscpp hands the message to subscribers in this process without serialising it.
  template <class M>
  void publish(const boost::shared_ptr<M>& message) {
    publisher_.publish(message);
    ++published_;
  }

  bool advertised() const { return static_cast<bool>(publisher_); }
  uint32_t num_subscribers() const { return publisher_ ? publisher_.getNumSubscribers() : 0; }
  // "sensor_msgs/Image on /zed/left/image_rect_color", for logs.
  std::string description() const { return type_ + " on " + topic_; }

  // Records <name>_published (when it was advertised) and stops publishing.
  void close(Context& ctx);

 private:
  std::string name_, type_, topic_;
  ros::Publisher publisher_;
  int64_t published_ = 0;
};

}  // namespace pushflow::ros_bridge
