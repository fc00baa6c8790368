#pragma once
// The one header a plugin includes: the node SDK, the message types of proto/pushflow/messages.proto and their
// conversions to and from Eigen (pushflow/pose_conversions.h) and the frame names (pushflow/frames.h).
// Images (cv::Mat based) are in pushflow/image.h, so plugins without images need no OpenCV.

#include <pushflow/frames.h>
#include <pushflow/messages.pb.h>
#include <pushflow/node.h>
#include <pushflow/pose_conversions.h>

#include <spdlog/spdlog.h>  // ctx.log() is a spdlog::logger
