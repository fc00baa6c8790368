#pragma once
// The conversions of pushflow's port values into Foxglove's message schemas (schemas/foxglove/), each a pure
// function. Frames keep pushflow's names: W world, R robot base, C camera (OpenCV optical axes), O object.

#include "camera/pinhole_camera.h"

#include <array>

#include <foxglove/CompressedImage.pb.h>
#include <foxglove/FrameTransform.pb.h>
#include <foxglove/PointsAnnotation.pb.h>
#include <foxglove/RawImage.pb.h>
#include <foxglove/SceneEntity.pb.h>

#include <pushflow/image.h>
#include <pushflow/messages.pb.h>
#include <pushflow/status.h>

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

namespace pushflow::foxglove_bridge {

struct Rgba {
  double r, g, b, a;
};

google::protobuf::Timestamp timestamp_of(int64_t stamp_ns);
foxglove::Pose pose_of(const msg::Pose& pose);

// A frame as a JPEG (the RGB pixels turned BGR for OpenCV's encoder; mono frames as they are). Errors: a pixel type
// other than CV_8UC3 and CV_8UC1, an encoder failure.
Status jpeg_image(const ImageFrame& frame, int quality, int64_t stamp_ns, foxglove::CompressedImage* image);
// A frame's pixels as they are: rgb8 (CV_8UC3) or mono8 (CV_8UC1); other pixel types are an error.
Status raw_image(const ImageFrame& frame, int64_t stamp_ns, foxglove::RawImage* image);

// The outline of a valid RoI in its frame (the square its size x size pixels cover), or nullopt for an invalid one.
std::optional<foxglove::PointsAnnotation> roi_outline(const msg::Roi& roi, const Rgba& colour);
// The 12 edges of a box, its 8 corners in O (ordered as TriangleMesh::bounding_box_corners_m: corner k takes the
// max in axis a where bit a of k is set), seen by `camera` at T_C_O, as a line list; nullopt when a corner lies
// behind the camera (z < 1 cm) or the pose is malformed.
std::optional<foxglove::PointsAnnotation> box_outline(const msg::Pose& T_C_O,
                                                      const std::array<Eigen::Vector3d, 8>& corners_O,
                                                      const camera::PinholeCamera& camera, int64_t stamp_ns,
                                                      const Rgba& colour);

// A cube of `size_m` at `pose` (T_frame_X) as entity `id` in `frame_id`, centred at `centre_X` in X (a robot
// frame on the floor: half its height up; a box model: its bounding box's centre).
foxglove::SceneEntity cube_entity(const std::string& id, const std::string& frame_id, const msg::Pose& pose,
                                  const Eigen::Vector3d& size_m, const Eigen::Vector3d& centre_X, const Rgba& colour,
                                  int64_t stamp_ns);
// A path in `frame_id` as a line strip.
foxglove::SceneEntity path_entity(const std::string& id, const std::string& frame_id,
                                  const std::deque<Eigen::Vector3d>& points, const Rgba& colour, int64_t stamp_ns);

// A pose T_parent_child as the transform of `child` in `parent`.
foxglove::FrameTransform frame_transform(const std::string& parent, const std::string& child, const msg::Pose& pose,
                                         int64_t stamp_ns);

}  // namespace pushflow::foxglove_bridge
