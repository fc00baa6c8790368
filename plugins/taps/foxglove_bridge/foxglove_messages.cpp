#include "foxglove_messages.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <pushflow/pose_conversions.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <vector>

namespace pushflow::foxglove_bridge {
namespace {

// Foxglove's image coordinates put (0, 0) at the top-left corner of the top-left pixel; pushflow's (OpenCV's) at
// its centre.
constexpr double kPixelCentre = 0.5;

foxglove::Color colour_of(const Rgba& c) {
  foxglove::Color out;
  out.set_r(c.r);
  out.set_g(c.g);
  out.set_b(c.b);
  out.set_a(c.a);
  return out;
}

void add_point(foxglove::PointsAnnotation* a, const Eigen::Vector2d& opencv_px) {
  foxglove::Point2* p = a->add_points();
  p->set_x(opencv_px.x() + kPixelCentre);
  p->set_y(opencv_px.y() + kPixelCentre);
}

// T_parent_child of a pose, or nullopt when it is no rigid transform (a value not finite, a quaternion off unit).
std::optional<Eigen::Isometry3d> isometry_of(const msg::Pose& pose) {
  Eigen::Isometry3d T;
  if (!pose_from_msg(pose, "pose", &T).ok()) return std::nullopt;
  return T;
}

}  // namespace

google::protobuf::Timestamp timestamp_of(int64_t stamp_ns) {
  google::protobuf::Timestamp t;
  t.set_seconds(stamp_ns / 1'000'000'000);
  t.set_nanos(static_cast<int32_t>(stamp_ns % 1'000'000'000));
  return t;
}

foxglove::Pose pose_of(const msg::Pose& pose) {
  foxglove::Pose out;
  out.mutable_position()->set_x(pose.position().x());
  out.mutable_position()->set_y(pose.position().y());
  out.mutable_position()->set_z(pose.position().z());
  out.mutable_orientation()->set_x(pose.orientation().x());
  out.mutable_orientation()->set_y(pose.orientation().y());
  out.mutable_orientation()->set_z(pose.orientation().z());
  out.mutable_orientation()->set_w(pose.orientation().w());
  return out;
}

Status jpeg_image(const ImageFrame& frame, int quality, int64_t stamp_ns, foxglove::CompressedImage* image) {
  const int type = frame.pixels.type();
  PF_CHECK(type == CV_8UC3 || type == CV_8UC1) << "image: pixel type " << type << " is neither CV_8UC3 nor CV_8UC1";
  cv::Mat bgr = frame.pixels;
  if (type == CV_8UC3) cv::cvtColor(frame.pixels, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> bytes;
  PF_CHECK(cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality})) << "image: JPEG encoding failed";
  *image->mutable_timestamp() = timestamp_of(stamp_ns);
  image->set_frame_id("C");
  image->set_format("jpeg");
  image->set_data(bytes.data(), bytes.size());
  return Status::Ok();
}

Status raw_image(const ImageFrame& frame, int64_t stamp_ns, foxglove::RawImage* image) {
  const int type = frame.pixels.type();
  PF_CHECK(type == CV_8UC3 || type == CV_8UC1) << "image: pixel type " << type << " is neither CV_8UC3 nor CV_8UC1";
  const cv::Mat pixels = frame.pixels.isContinuous() ? frame.pixels : frame.pixels.clone();
  *image->mutable_timestamp() = timestamp_of(stamp_ns);
  image->set_frame_id("C");
  image->set_width(static_cast<uint32_t>(pixels.cols));
  image->set_height(static_cast<uint32_t>(pixels.rows));
  image->set_encoding(type == CV_8UC3 ? "rgb8" : "mono8");
  image->set_step(static_cast<uint32_t>(pixels.cols * pixels.channels()));
  image->set_data(pixels.data, pixels.total() * pixels.elemSize());
  return Status::Ok();
}

std::optional<foxglove::PointsAnnotation> roi_outline(const msg::Roi& roi, const Rgba& colour) {
  if (!roi.valid()) return std::nullopt;
  // RoI pixel i covers [i - 0.5, i + 0.5): the square spans [-0.5, size - 0.5] RoI pixels.
  const double lo = -0.5 * roi.scale(), hi = (roi.size() - 0.5) * roi.scale();
  foxglove::PointsAnnotation a;
  *a.mutable_timestamp() = timestamp_of(roi.header().stamp_ns());
  a.set_type(foxglove::PointsAnnotation::LINE_LOOP);
  for (const auto& [dx, dy] : std::array<std::pair<double, double>, 4>{{{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}}})
    add_point(&a, {roi.x0() + dx, roi.y0() + dy});
  *a.mutable_outline_color() = colour_of(colour);
  a.set_thickness(2);
  return a;
}

std::optional<foxglove::PointsAnnotation> box_outline(const msg::Pose& T_C_O,
                                                      const std::array<Eigen::Vector3d, 8>& corners_O,
                                                      const camera::PinholeCamera& camera, int64_t stamp_ns,
                                                      const Rgba& colour) {
  const std::optional<Eigen::Isometry3d> T = isometry_of(T_C_O);
  if (!T) return std::nullopt;
  std::array<Eigen::Vector2d, 8> px;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner_C = *T * corners_O[k];
    if (corner_C.z() < 0.01) return std::nullopt;
    px[k] = camera.project(corner_C);
  }
  foxglove::PointsAnnotation a;
  *a.mutable_timestamp() = timestamp_of(stamp_ns);
  a.set_type(foxglove::PointsAnnotation::LINE_LIST);
  for (int k = 0; k < 8; ++k)
    for (int bit : {1, 2, 4})
      if (!(k & bit)) {  // the edge from k to the corner across `bit`
        add_point(&a, px[k]);
        add_point(&a, px[k | bit]);
      }
  *a.mutable_outline_color() = colour_of(colour);
  a.set_thickness(2);
  return a;
}

foxglove::SceneEntity cube_entity(const std::string& id, const std::string& frame_id, const msg::Pose& pose,
                                  const Eigen::Vector3d& size_m, const Eigen::Vector3d& centre_X, const Rgba& colour,
                                  int64_t stamp_ns) {
  foxglove::SceneEntity e;
  *e.mutable_timestamp() = timestamp_of(stamp_ns);
  e.set_frame_id(frame_id);
  e.set_id(id);
  foxglove::CubePrimitive* cube = e.add_cubes();
  *cube->mutable_pose() = pose_of(pose);
  if (const std::optional<Eigen::Isometry3d> T = isometry_of(pose)) {
    const Eigen::Vector3d centre = *T * centre_X;
    cube->mutable_pose()->mutable_position()->set_x(centre.x());
    cube->mutable_pose()->mutable_position()->set_y(centre.y());
    cube->mutable_pose()->mutable_position()->set_z(centre.z());
  }
  cube->mutable_size()->set_x(size_m.x());
  cube->mutable_size()->set_y(size_m.y());
  cube->mutable_size()->set_z(size_m.z());
  *cube->mutable_color() = colour_of(colour);
  return e;
}

foxglove::SceneEntity path_entity(const std::string& id, const std::string& frame_id,
                                  const std::deque<Eigen::Vector3d>& points, const Rgba& colour, int64_t stamp_ns) {
  foxglove::SceneEntity e;
  *e.mutable_timestamp() = timestamp_of(stamp_ns);
  e.set_frame_id(frame_id);
  e.set_id(id);
  foxglove::LinePrimitive* line = e.add_lines();
  line->set_type(foxglove::LinePrimitive::LINE_STRIP);
  line->mutable_pose()->mutable_orientation()->set_w(1);
  line->set_thickness(2);
  line->set_scale_invariant(true);
  for (const Eigen::Vector3d& p : points) {
    foxglove::Point3* q = line->add_points();
    q->set_x(p.x());
    q->set_y(p.y());
    q->set_z(p.z());
  }
  *line->mutable_color() = colour_of(colour);
  return e;
}

foxglove::FrameTransform frame_transform(const std::string& parent, const std::string& child, const msg::Pose& pose,
                                         int64_t stamp_ns) {
  foxglove::FrameTransform t;
  *t.mutable_timestamp() = timestamp_of(stamp_ns);
  t.set_parent_frame_id(parent);
  t.set_child_frame_id(child);
  const foxglove::Pose p = pose_of(pose);
  *t.mutable_translation() = p.position();
  *t.mutable_rotation() = p.orientation();
  return t;
}

}  // namespace pushflow::foxglove_bridge
