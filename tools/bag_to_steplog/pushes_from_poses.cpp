#include "pushes_from_poses.h"

#include <pushflow/planar_pose.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace pushflow::bag_to_steplog {
namespace {

constexpr double kNsPerS = 1e9;

// A run of poses with no gap and no jump: samples [begin, end) of its stream.
struct Segment {
  size_t begin = 0, end = 0;
};

std::vector<Segment> segments_of(const std::vector<PlanarStamped>& poses, const PushesOptions& o) {
  std::vector<Segment> segments;
  Segment current{0, 0};
  for (size_t i = 0; i < poses.size(); ++i) {
    if (i > current.begin) {
      const PlanarStamped &a = poses[i - 1], &b = poses[i];
      const bool gap = static_cast<double>(b.t_ns - a.t_ns) / kNsPerS > o.max_gap_s;
      const bool jump = std::hypot(b.x - a.x, b.y - a.y) > o.jump_m || std::abs(wrap_angle(b.yaw - a.yaw)) > o.jump_rad;
      if (gap || jump) {
        segments.push_back(current);
        current.begin = i;
      }
    }
    current.end = i + 1;
  }
  if (current.end > current.begin) segments.push_back(current);
  return segments;
}

// The segment whose first and last stamps enclose t_ns; -1 when none does.
int segment_at(const std::vector<PlanarStamped>& poses, const std::vector<Segment>& segments, int64_t t_ns) {
  const auto after = std::upper_bound(segments.begin(), segments.end(), t_ns,
                                      [&](int64_t t, const Segment& s) { return t < poses[s.begin].t_ns; });
  if (after == segments.begin()) return -1;
  const Segment& s = *(after - 1);
  return t_ns <= poses[s.end - 1].t_ns ? static_cast<int>(after - 1 - segments.begin()) : -1;
}

// The pose at t_ns inside segment s (its stamps enclose t_ns): position linear, yaw along the shorter arc.
PlanarStamped interpolate(const std::vector<PlanarStamped>& poses, const Segment& s, int64_t t_ns) {
  const auto first = poses.begin() + static_cast<std::ptrdiff_t>(s.begin);
  const auto last = poses.begin() + static_cast<std::ptrdiff_t>(s.end);
  auto hi = std::lower_bound(first, last, t_ns, [](const PlanarStamped& p, int64_t t) { return p.t_ns < t; });
  if (hi == last) hi = last - 1;
  if (hi->t_ns == t_ns || hi == first) return {t_ns, hi->x, hi->y, hi->yaw};
  const PlanarStamped& a = *(hi - 1);
  const PlanarStamped& b = *hi;
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return {t_ns, a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), wrap_angle(a.yaw + f * wrap_angle(b.yaw - a.yaw))};
}

// Pose and velocity (vx, vy in W, omega) at t_ns; false when the segment spans no time around it.
bool state_at(const std::vector<PlanarStamped>& poses, const Segment& s, int64_t t_ns, double window_s,
              PlanarStamped* pose, Eigen::Vector3d* velocity) {
  const int64_t window_ns = static_cast<int64_t>(std::llround(window_s * kNsPerS));
  const int64_t t0 = std::max(t_ns - window_ns, poses[s.begin].t_ns);
  const int64_t t1 = std::min(t_ns + window_ns, poses[s.end - 1].t_ns);
  if (t1 <= t0) return false;
  const PlanarStamped p0 = interpolate(poses, s, t0), p1 = interpolate(poses, s, t1);
  const double dt = static_cast<double>(t1 - t0) / kNsPerS;
  *pose = interpolate(poses, s, t_ns);
  *velocity = Eigen::Vector3d(p1.x - p0.x, p1.y - p0.y, wrap_angle(p1.yaw - p0.yaw)) / dt;
  return true;
}

Status check_stream(const std::vector<PlanarStamped>& poses, const char* name) {
  PF_CHECK(!poses.empty()) << "no " << name << " poses";
  for (size_t i = 1; i < poses.size(); ++i)
    PF_CHECK(poses[i].t_ns >= poses[i - 1].t_ns)
        << name << " poses go back in time at pose " << i << " (" << poses[i].t_ns << " ns after "
        << poses[i - 1].t_ns << " ns)";
  return Status::Ok();
}

}  // namespace

Status pushes_from_poses(const std::vector<PlanarStamped>& robot, const std::vector<PlanarStamped>& object,
                         const std::vector<CommandStamped>& commands, const PushesOptions& options,
                         std::vector<StepRow>* rows, PushesSummary* summary) {
  PF_RETURN_IF_ERROR(check_stream(robot, "robot"));
  PF_RETURN_IF_ERROR(check_stream(object, "object"));
  PF_CHECK(!commands.empty()) << "no commands";
  for (size_t i = 1; i < commands.size(); ++i)
    PF_CHECK(commands[i].t_ns >= commands[i - 1].t_ns) << "commands go back in time at command " << i;

  const std::vector<Segment> robot_segments = segments_of(robot, options);
  const std::vector<Segment> object_segments = segments_of(object, options);
  std::map<std::pair<int, int>, int> episode_of;  // (robot segment, object segment) -> episode number
  rows->clear();
  *summary = PushesSummary{};
  for (const CommandStamped& c : commands) {
    const int rs = segment_at(robot, robot_segments, c.t_ns);
    const int os = segment_at(object, object_segments, c.t_ns);
    PlanarStamped r, o;
    Eigen::Vector3d rv, ov;
    if (rs < 0 || os < 0 || !state_at(robot, robot_segments[rs], c.t_ns, options.velocity_window_s, &r, &rv) ||
        !state_at(object, object_segments[os], c.t_ns, options.velocity_window_s, &o, &ov)) {
      ++summary->commands_outside;
      continue;
    }
    const auto [it, added] = episode_of.emplace(std::make_pair(rs, os), static_cast<int>(episode_of.size()));
    StepRow row;
    row.episode = it->second;
    row.t_s = static_cast<double>(c.t_ns) / kNsPerS;
    const double forward = rv.x() * std::cos(r.yaw) + rv.y() * std::sin(r.yaw);
    row.state << static_cast<float>(r.x), static_cast<float>(r.y), static_cast<float>(r.yaw),
        static_cast<float>(forward), static_cast<float>(rv.z()), static_cast<float>(o.x), static_cast<float>(o.y),
        static_cast<float>(o.yaw), static_cast<float>(ov.x()), static_cast<float>(ov.y()), static_cast<float>(ov.z());
    row.u_v = static_cast<float>(c.v);
    row.u_w = static_cast<float>(c.w);
    rows->push_back(row);
    ++summary->commands_used;
  }
  summary->episodes = static_cast<int>(episode_of.size());
  return Status::Ok();
}

}  // namespace pushflow::bag_to_steplog
