// trajectory_plot: a sink that draws the push seen from above (robot and box paths, box outlines, the goal) into a
// PNG at close, and saves every n-th camera frame, so a run leaves pictures a person can look at.
#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <vector>

namespace pushflow {
namespace {

PlanarPose planar(const msg::Pose& p) {
  return {p.position().x(), p.position().y(), yaw_of(quaternion_from_msg(p.orientation()).toRotationMatrix())};
}

}  // namespace

class TrajectoryPlot : public Node {
 public:
  TrajectoryPlot() {
    robot_ = declare_input<msg::Pose>("robot_pose", "T_W_R; drives the node");
    object_ = declare_input<msg::Pose>("object_pose", "T_W_O (wire LATEST_BEFORE)");
    image_ = declare_input<ImageFrame>("image", "camera frames to save (wire LATEST_BEFORE)", false);
    out_dir_ = declare_param<std::string>("out_dir", "pushflow_output", "folder for trajectory.png and frames/");
    goal_ = declare_param<std::vector<double>>("goal", {5.0, 0.0}, "goal of the box in W: x, y (m)");
    success_radius_ = declare_param<double>("success_radius_m", 1.0, "drawn around the goal, m", {0, 100});
    box_size_ = declare_param<std::vector<double>>("box_size_m", {0.49, 0.33}, "box footprint drawn, x and y (m)",
                                                   {0.01, 10});
    every_n_ = declare_param<int64_t>("save_every_n_images", 5, "save one camera frame in n; 0 = none", {0, 1000});
    sample_s_ = declare_param<double>("sample_period_s", 0.1, "path sample spacing, s", {0.001, 10});
  }

  Status open(Context& ctx) override {
    dir_ = ctx.param(out_dir_);
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(dir_) / "frames", ec);
    PF_CHECK(!ec) << "parameter 'out_dir': cannot create " << dir_ << "/frames: " << ec.message();
    return Status::Ok();
  }

  Status process(ProcessContext& ctx) override {
    const int64_t period_ns = static_cast<int64_t>(ctx.param(sample_s_) * 1e9);
    if (robot_path_.empty() || ctx.stamp_ns() - last_sample_ns_ >= period_ns) {
      robot_path_.push_back(planar(*ctx.input(robot_)));
      object_path_.push_back(planar(*ctx.input(object_)));
      last_sample_ns_ = ctx.stamp_ns();
    }
    const ImageFrame* frame = ctx.input(image_);
    const auto image_stamp = ctx.input_stamp_ns(image_);
    if (frame && image_stamp && *image_stamp != last_image_ns_) {
      last_image_ns_ = *image_stamp;
      const int64_t n = ctx.param(every_n_);
      if (n > 0 && images_seen_++ % n == 0 && !frame->pixels.empty()) {
        cv::Mat bgr;
        cv::cvtColor(frame->pixels, bgr, cv::COLOR_RGB2BGR);
        char name[64];
        std::snprintf(name, sizeof(name), "frames/frame_%04d.png", frames_written_++);
        PF_CHECK(cv::imwrite((std::filesystem::path(dir_) / name).string(), bgr)) << "cannot write " << dir_ << "/" << name;
      }
    }
    return Status::Ok();
  }

  Status close(Context& ctx) override {
    if (robot_path_.empty()) return Status::Ok();
    const std::vector<double> goal = ctx.param(goal_);
    // World bounds of everything drawn, with a margin.
    double x0 = goal[0], x1 = goal[0], y0 = goal[1], y1 = goal[1];
    for (const auto* path : {&robot_path_, &object_path_})
      for (const PlanarPose& p : *path) {
        x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      }
    const double margin = 1.0 + ctx.param(success_radius_), px_per_m = 120.0;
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
    cv::circle(img, to_px(goal[0], goal[1]), static_cast<int>(ctx.param(success_radius_) * px_per_m),
               cv::Scalar(60, 160, 60), 2, cv::LINE_AA);
    cv::drawMarker(img, to_px(goal[0], goal[1]), cv::Scalar(60, 160, 60), cv::MARKER_CROSS, 20, 2);
    const std::vector<double> size = ctx.param(box_size_);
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
    const std::string path = (std::filesystem::path(dir_) / "trajectory.png").string();
    PF_CHECK(cv::imwrite(path, img)) << "cannot write " << path;
    ctx.log().info("wrote {} (top-down trajectory) and {} camera frames in {}/frames", path, frames_written_, dir_);
    return Status::Ok();
  }

 private:
  InputPort<msg::Pose> robot_, object_;
  InputPort<ImageFrame> image_;
  Param<std::string> out_dir_;
  Param<std::vector<double>> goal_, box_size_;
  Param<double> success_radius_, sample_s_;
  Param<int64_t> every_n_;
  std::string dir_;
  std::vector<PlanarPose> robot_path_, object_path_;
  int64_t last_sample_ns_ = 0, last_image_ns_ = -1;
  int64_t images_seen_ = 0;
  int frames_written_ = 0;
};

}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::TrajectoryPlot, "Top-down trajectory PNG and saved camera frames of a push")
