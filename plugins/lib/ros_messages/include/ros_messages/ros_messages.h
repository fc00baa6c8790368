#pragma once
// Conversions between ROS 1 messages and the project's messages (proto/pushflow/messages.proto, pushflow/image.h),
// both ways, for the types a ROS robot and its bags carry: sensor_msgs/Image, CameraInfo and Imu, geometry_msgs/
// PoseStamped and Twist, nav_msgs/Odometry and tf2_msgs/TFMessage.
//
// Stamps. The graph's int64 nanoseconds map one to one onto ros::Time (seconds and nanoseconds since 1970): 0 ns
// is ros::Time(0, 0). ros::Time holds no time before 1970 or after 2106, so those stamps are an error.
// Frames. Frame ids are copied as they are, both ways ("W", "map", ...): naming the frames is the graph's concern.
// Where a ROS message has no child frame (PoseStamped) or no stamp (Twist), the caller gives it. TF frame names are
// compared without a leading '/' (bags from older ROS versions write "/base_link").
// Errors. Every reader checks what it reads (encodings, sizes, non-finite numbers, quaternions that are not
// rotations) and returns an error that names the message (`what`, e.g. "/zed/image_raw") and what is wrong; nothing
// is normalized silently into some other value.

#include <pushflow/image.h>
#include <pushflow/messages.pb.h>
#include <pushflow/status.h>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/Header.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rosbag {
class Bag;
}

namespace pushflow::ros_messages {

// ---------------------------------------------------------------------------------------------------------------
// Stamps and headers.

// Error for a negative stamp or one past ros::Time's last second (2^32 - 1 s).
Status to_ros_time(int64_t stamp_ns, ros::Time* out);
int64_t from_ros_time(const ros::Time& t);

Status to_ros_header(const msg::Header& header, std_msgs::Header* out);
msg::Header from_ros_header(const std_msgs::Header& header);

// ---------------------------------------------------------------------------------------------------------------
// Images. The project's pixel types and the ROS encodings (REP 118 for depth):
//   encoding  ROS pixels                 project cv::Mat
//   rgb8      R, G, B bytes              CV_8UC3, RGB (the project's colour image)
//   bgr8      B, G, R bytes              CV_8UC3, RGB (channels swapped on the way)
//   bgra8     B, G, R, A bytes (the ZED) CV_8UC3, RGB (alpha dropped; written back with alpha 255)
//   mono8     one byte                   CV_8UC1 (e.g. a mask)
//   16UC1     uint16, millimetres        CV_16UC1 (depth_in_metres() turns it into the project's depth)
//   32FC1     float, metres              CV_32FC1 (the project's depth: metres along z_C, 0 = no hit)
// Any other encoding is an error that names it and lists these.

// The encodings above, in that order.
const std::vector<std::string>& supported_encodings();

// The encoding a frame is written with by default: rgb8, mono8, 16UC1 or 32FC1 by its cv::Mat type; empty when
// the type has none.
std::string default_encoding(const cv::Mat& pixels);

// frame.pixels -> image, with `encoding` (empty: default_encoding). The stamp and frame id come from `header`.
// Error when the encoding is unknown or does not fit the pixel type (rgb8/bgr8/bgra8 need CV_8UC3, mono8 CV_8UC1,
// 16UC1 CV_16UC1, 32FC1 CV_32FC1), or the frame is empty.
Status to_ros_image(const ImageFrame& frame, const msg::Header& header, const std::string& encoding,
                    sensor_msgs::Image* out);

// image -> frame->pixels (a copy, continuous). frame->camera is left as it is (see from_ros_camera_info). Error
// when the encoding is unknown, the sizes do not agree (step < width * pixel size, data shorter than step * height),
// or the image is empty. Big-endian 16UC1/32FC1 data is byte-swapped.
Status from_ros_image(const sensor_msgs::Image& image, const std::string& what, ImageFrame* frame);

// 16UC1 millimetres -> CV_32FC1 metres (0 stays 0: no hit); a CV_32FC1 image is copied as it is. Error for any other
// type.
Status depth_in_metres(const cv::Mat& depth, const std::string& what, cv::Mat* metres);

// ---------------------------------------------------------------------------------------------------------------
// Camera intrinsics. The project's camera is a pinhole without distortion: K = [fx 0 cx; 0 fy cy; 0 0 1].
// Written as distortion model plumb_bob with zero coefficients, R = identity and P = [K | 0]. T_R_C (the camera in
// the robot frame) has no place in CameraInfo: on a ROS robot it comes from TF (from_ros_tf).

Status to_ros_camera_info(const msg::CameraInfo& camera, sensor_msgs::CameraInfo* out);

// Reads K; error when K is not a calibration (fx or fy not positive, or non-finite entries), when the image size is
// 0, or when the distortion coefficients are not all zero (the project's camera model has none: a distorted image
// would give wrong poses). camera->T_R_C is left as it is.
Status from_ros_camera_info(const sensor_msgs::CameraInfo& info, const std::string& what, msg::CameraInfo* camera);

// ---------------------------------------------------------------------------------------------------------------
// Poses. A msg::Pose is T_parent_child: header.frame_id is the parent, child_frame_id the child, as in a ROS
// PoseStamped (pose of the child in header.frame_id) and a TransformStamped (transform child -> parent).

Status to_ros_pose(const msg::Pose& pose, geometry_msgs::PoseStamped* out);
// PoseStamped has no child frame: `child_frame_id` names it. Error for a non-finite position or a quaternion that
// is not a rotation (pushflow::check_pose).
Status from_ros_pose(const geometry_msgs::PoseStamped& pose, const std::string& child_frame_id,
                     const std::string& what, msg::Pose* out);

// ---------------------------------------------------------------------------------------------------------------
// Odometry: the pose of child_frame_id in header.frame_id, and the twist in child_frame_id.

// A pose alone: the twist and covariances are zero.
Status to_ros_odometry(const msg::Pose& pose, nav_msgs::Odometry* out);
// The planar robot state: pose (x, y, theta) at z = 0, twist v along x and w about z of the child frame.
Status to_ros_odometry(const msg::RobotState& state, const std::string& child_frame_id, nav_msgs::Odometry* out);
Status from_ros_odometry(const nav_msgs::Odometry& odometry, const std::string& what, msg::Pose* out);
// x, y, the yaw of the orientation, v = twist.linear.x and w = twist.angular.z (the child frame's).
Status from_ros_odometry(const nav_msgs::Odometry& odometry, const std::string& what, msg::RobotState* out);

// ---------------------------------------------------------------------------------------------------------------
// A base's own sensors (wheel odometry, a gyro) <-> msg::Odometry and msg::Imu, the planar part that odometry_ekf
// fuses. ROS's covariances are 6 x 6 row-major over (x, y, z, rot x, rot y, rot z); the planar ones are picked out
// of them: the pose's over (x, y, yaw) = rows and columns 0, 1, 5, the twist's over (v, w) = 0, 5. A picked block
// of zeros is ROS's "unknown" and becomes an empty covariance; written back, the other entries are 0.

// x, y, the yaw of the orientation, v = twist.linear.x, w = twist.angular.z (the child frame's), the planar
// covariances; frames as they are. Error for a pose that is not one (check_pose), a non-finite twist, or a picked
// covariance with a non-finite entry or a negative variance.
Status from_ros_odometry(const nav_msgs::Odometry& odometry, const std::string& what, msg::Odometry* out);
// Error for a non-finite value or a covariance that is neither empty nor 3 x 3 (pose) / 2 x 2 (twist).
Status to_ros_odometry(const msg::Odometry& odometry, nav_msgs::Odometry* out);

// The angular velocity and the variance of its z (angular_velocity_covariance[8]; 0 = unknown, as ROS's zeros).
// Error when the message says it has no angular velocity (angular_velocity_covariance[0] = -1, REP 145), for a
// non-finite rate or a variance that is negative or not finite. Orientation and acceleration are not read.
Status from_ros_imu(const sensor_msgs::Imu& imu, const std::string& what, msg::Imu* out);
// A gyro only: the angular velocity with the variance on the diagonal (zeros when unknown), orientation and linear
// acceleration marked as absent (covariance[0] = -1).
Status to_ros_imu(const msg::Imu& imu, sensor_msgs::Imu* out);

// ---------------------------------------------------------------------------------------------------------------
// TF.

// Appends the pose as one transform (parent header.frame_id, child child_frame_id).
Status append_ros_transform(const msg::Pose& pose, tf2_msgs::TFMessage* out);

// The transform whose child frame is `child_frame_id` (and whose parent is `parent_frame_id`, unless it is empty),
// the last one when several match. *found is false when none does: a TF message carries whichever frames its
// publisher had, so that is not an error. Error when the matching transform is not a pose (check_pose).
Status from_ros_tf(const tf2_msgs::TFMessage& tf, const std::string& child_frame_id,
                   const std::string& parent_frame_id, const std::string& what, msg::Pose* out, bool* found);

// ---------------------------------------------------------------------------------------------------------------
// Commands: geometry_msgs/Twist <-> the differential-drive Control (v = linear.x, w = angular.z; the other
// components of a Twist are not a differential drive's and are ignored). Twist has no header: the stamp is the
// caller's, and Control.final has no ROS counterpart (it is read as false).

Status to_ros_twist(const msg::Control& control, geometry_msgs::Twist* out);
Status from_ros_twist(const geometry_msgs::Twist& twist, int64_t stamp_ns, const std::string& what,
                      msg::Control* out);

// ---------------------------------------------------------------------------------------------------------------
// Bags: the topics a reader of a bag asks for, checked before it reads them.

// The datatype of every topic of an open bag, by topic. rosbag's exceptions (a bag cut short) are the caller's.
std::map<std::string, std::string> bag_topic_types(const rosbag::Bag& bag);
// Ok when `topic` is in `types` with one of the `accepted` datatypes. Else an error that starts with `bag` (e.g.
// "bag 'x.bag'") and names the topic and its `role` (e.g. "output robot_pose", "--cmd-vel-topic"):
//   bag 'x.bag' has no topic '/box' (output object_pose); its topics: /cmd_vel (geometry_msgs/Twist), ...
//   bag 'x.bag': topic '/cmd_vel' (output object_pose) is geometry_msgs/Twist, expected geometry_msgs/PoseStamped or ...
Status check_bag_topic(const std::map<std::string, std::string>& types, const std::string& bag,
                       const std::string& topic, const std::string& role, const std::vector<std::string>& accepted);

}  // namespace pushflow::ros_messages
