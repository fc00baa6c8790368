#include "trajectory_plot_node.h"

#include <object_model/triangle_mesh.h>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace pushflow::trajectory_plot {
namespace {

PlanarPose planar(const msg::Pose& p) {
  return {p.position().x(), p.position().y(), yaw_of(quaternion_from_msg(p.orientation()).toRotationMatrix())};
}

}  // namespace

TrajectoryPlotNode::TrajectoryPlotNode() {
  robot_ = declare_input<msg::Pose>("robot_pose", "T_W_R; drives the node");
  object_ = declare_input<msg::Pose>("object_pose", "T_W_O", InputWiring::latest_before());
  image_ = declare_input<ImageFrame>("image", "camera frames to save", InputWiring::latest_before().optional());
  bind_param("out_dir", &options_.out_dir, "folder for trajectory.png and frames/");
  bind_param("goal", &options_.goal, "goal of the box in W: x, y (m)");
  bind_param("success_radius_m", &options_.success_radius_m, "drawn around the goal, m", {0, 100});
  bind_param("model", &options_.model,
             "object model PLY whose footprint is drawn: a path or a shared asset name (pushflow/assets.h)");
  bind_param("model_metres_per_unit", &options_.model_metres_per_unit, "metres per model unit", {1e-6, 1e3});
  bind_param("save_every_n_images", &options_.save_every_n_images, "save one camera frame in n; 0 = none", {0, 1000});
  bind_param("sample_period_s", &options_.sample_period_s, "path sample spacing, s", {0.001, 10});
  bind_param("csv", &options_.csv,
             "also write the sampled paths to OUT_DIR/trajectory.csv: t_s, robot x, y, theta, box x, y, theta (m, rad)");
}

Status TrajectoryPlotNode::open(Context&) {
  object_model::TriangleMesh mesh;
  PF_RETURN_IF_ERROR(object_model::read_object_model(options_.model, options_.model_metres_per_unit, "model", &mesh));
  box_size_m_ = (mesh.max_corner_m() - mesh.min_corner_m()).head<2>();
  const std::string& dir = options_.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(dir) / "frames", ec);
  PF_CHECK(!ec) << "parameter 'out_dir': cannot create " << dir << "/frames: " << ec.message();
  return Status::Ok();
}

Status TrajectoryPlotNode::process(ProcessContext& ctx) {
  const int64_t period_ns = static_cast<int64_t>(options_.sample_period_s * 1e9);
  if (robot_path_.empty() || ctx.stamp_ns() - last_sample_ns_ >= period_ns) {
    robot_path_.push_back(planar(*ctx.input(robot_)));
    object_path_.push_back(planar(*ctx.input(object_)));
    sample_ns_.push_back(ctx.stamp_ns());
    last_sample_ns_ = ctx.stamp_ns();
  }
  if (ctx.is_new(image_)) {  // a frame is held for every pose until the next: count each once
    const ImageFrame* frame = ctx.input(image_);
    const int64_t n = options_.save_every_n_images;
    if (n > 0 && images_seen_++ % n == 0 && !frame->pixels.empty()) {
      cv::Mat bgr;
      cv::cvtColor(frame->pixels, bgr, cv::COLOR_RGB2BGR);
      char name[64];
      std::snprintf(name, sizeof(name), "frames/frame_%04d.png", frames_written_++);
      PF_CHECK(cv::imwrite((std::filesystem::path(options_.out_dir) / name).string(), bgr))
          << "cannot write " << options_.out_dir << "/" << name;
    }
  }
  return Status::Ok();
}

Status TrajectoryPlotNode::close(Context& ctx) {
  if (robot_path_.empty()) return Status::Ok();
  const Eigen::Vector2d& goal = options_.goal;
  // World bounds of everything drawn, with a margin.
  double x0 = goal[0], x1 = goal[0], y0 = goal[1], y1 = goal[1];
  for (const auto* path : {&robot_path_, &object_path_})
    for (const PlanarPose& p : *path) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  const double margin = 1.0 + options_.success_radius_m, px_per_m = 120.0;
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  cv::Mat img(static_cast<int>((y1 - y0) * px_per_m), static_cast<int>((x1 - x0) * px_per_m), CV_8UC3,
              cv::Scalar(255, 255, 255));
  auto to_px = [&](double x, double y) {
    return cv::Point(static_cast<int>((x - x0) * px_per_m), static_cast<int>((y1 - y) * px_per_m));
  };
  for (double gx = std::ceil(x0); gx <= x1; gx += 1.0)
    cv::line(img, to_px(gx, y0), to_px(gx, y1), cv::Scalar(225, 225, 225), 1);
  for (double gy = std::ceil(y0); gy <= y1; gy += 1.0)
    cv::line(img, to_px(x0, gy), to_px(x1, gy), cv::Scalar(225, 225, 225), 1);
  cv::circle(img, to_px(goal[0], goal[1]), static_cast<int>(options_.success_radius_m * px_per_m),
             cv::Scalar(60, 160, 60), 2, cv::LINE_AA);
  cv::drawMarker(img, to_px(goal[0], goal[1]), cv::Scalar(60, 160, 60), cv::MARKER_CROSS, 20, 2);
  const Eigen::Vector2d& size = box_size_m_;
  for (size_t i = 0; i < object_path_.size(); i += 10) {  // box outline every second (at the 0.1 s default)
    const PlanarPose& p = object_path_[i];
    const cv::RotatedRect r(to_px(p.x, p.y), cv::Size2f(size[0] * px_per_m, size[1] * px_per_m),
                            static_cast<float>(-p.theta * 180.0 / M_PI));
    cv::Point2f corners[4];
    r.points(corners);
    for (int k = 0; k < 4; ++k) cv::line(img, corners[k], corners[(k + 1) % 4], cv::Scalar(120, 120, 220), 1, cv::LINE_AA);
  }
  auto polyline = [&](const std::vector<PlanarPose>& path, const cv::Scalar& colour) {
    for (size_t i = 1; i < path.size(); ++i)
      cv::line(img, to_px(path[i - 1].x, path[i - 1].y), to_px(path[i].x, path[i].y), colour, 2, cv::LINE_AA);
  };
  polyline(robot_path_, cv::Scalar(200, 120, 30));
  polyline(object_path_, cv::Scalar(30, 30, 200));
  cv::putText(img, "robot", cv::Point(10, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(200, 120, 30), 2);
  cv::putText(img, "box", cv::Point(10, 44), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(30, 30, 200), 2);
  cv::putText(img, "goal", cv::Point(10, 66), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(60, 160, 60), 2);
  const std::string path = (std::filesystem::path(options_.out_dir) / "trajectory.png").string();
  PF_CHECK(cv::imwrite(path, img)) << "cannot write " << path;
  if (options_.csv) {
    const std::string csv_path = (std::filesystem::path(options_.out_dir) / "trajectory.csv").string();
    std::FILE* f = std::fopen(csv_path.c_str(), "w");
    PF_CHECK(f != nullptr) << "cannot write " << csv_path;
    std::fprintf(f, "t_s,robot_x_m,robot_y_m,robot_theta_rad,box_x_m,box_y_m,box_theta_rad\n");
    for (size_t i = 0; i < robot_path_.size(); ++i) {
      const PlanarPose &r = robot_path_[i], &b = object_path_[i];
      std::fprintf(f, "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", sample_ns_[i] * 1e-9, r.x, r.y, r.theta, b.x, b.y, b.theta);
    }
    const bool written = std::fclose(f) == 0;
    PF_CHECK(written) << "error writing " << csv_path;
  }
  ctx.log().info("wrote {} (top-down trajectory) and {} camera frames in {}/frames", path, frames_written_, options_.out_dir);
  return Status::Ok();
}

}  // namespace pushflow::trajectory_plot
