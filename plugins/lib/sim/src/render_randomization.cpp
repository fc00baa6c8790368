#include <sim/render_randomization.h>

#include <algorithm>
#include <cmath>

namespace pushflow::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Status check_range(const UniformRange& r, const char* name, double lo, double hi) {
  PF_CHECK(std::isfinite(r.min) && std::isfinite(r.max) && r.min >= lo && r.min <= r.max && r.max <= hi)
      << name << " must be a range [min, max] with " << lo << " <= min <= max <= " << hi << ", got [" << r.min << ", "
      << r.max << "]";
  return Status::Ok();
}

bool is(const UniformRange& r, double v) { return r.min == v && r.max == v; }

}  // namespace

Status RenderRandomizationConfig::validate() const {
  PF_RETURN_IF_ERROR(check_range(floor_tint_brightness, "floor_tint_brightness", 0.0, 1.0));
  PF_RETURN_IF_ERROR(check_range(floor_tint_saturation, "floor_tint_saturation", 0.0, 1.0));
  PF_RETURN_IF_ERROR(check_range(floor_texrepeat_scale, "floor_texrepeat_scale", 0.05, 20.0));
  PF_CHECK(std::isfinite(light_cone_deg) && light_cone_deg >= 0 && light_cone_deg <= 80)
      << "light_cone_deg must be in [0, 80] deg, got " << light_cone_deg;
  if (light_diffuse) PF_RETURN_IF_ERROR(check_range(*light_diffuse, "light_diffuse", 0.0, 1.0));
  if (ambient_light) PF_RETURN_IF_ERROR(check_range(*ambient_light, "ambient_light", 0.0, 1.0));
  return Status::Ok();
}

bool RenderRandomizationConfig::enabled() const {
  return !is(floor_tint_brightness, 1.0) || !is(floor_tint_saturation, 0.0) || !is(floor_texrepeat_scale, 1.0) ||
         light_cone_deg > 0 || light_diffuse.has_value() || ambient_light.has_value();
}

SceneAppearance RenderRandomizer::draw() {
  const RenderRandomizationConfig& c = config_;
  SceneAppearance a;
  if (!is(c.floor_tint_brightness, 1.0) || !is(c.floor_tint_saturation, 0.0)) {
    const double hue = random_.uniform01();
    const double saturation = random_.uniform(c.floor_tint_saturation.min, c.floor_tint_saturation.max);
    const double value = random_.uniform(c.floor_tint_brightness.min, c.floor_tint_brightness.max);
    a.floor_tint_rgb = hsv_to_rgb(hue, saturation, value);
  }
  if (!is(c.floor_texrepeat_scale, 1.0)) {
    const UniformRange& r = c.floor_texrepeat_scale;
    a.floor_texrepeat_scale = static_cast<float>(random_.uniform(r.min, r.max));
  }
  if (c.light_cone_deg > 0) {
    // Uniform over the spherical cap: cos(polar angle) is uniform in [cos(cone), 1].
    const double cos_polar = random_.uniform(std::cos(c.light_cone_deg * kPi / 180.0), 1.0);
    const double sin_polar = std::sqrt(std::max(0.0, 1.0 - cos_polar * cos_polar));
    const double azimuth = 2 * kPi * random_.uniform01();
    a.sun_direction_W = Eigen::Vector3d(sin_polar * std::cos(azimuth), sin_polar * std::sin(azimuth), -cos_polar)
                            .cast<float>();
  }
  if (c.light_diffuse) a.sun_diffuse = static_cast<float>(random_.uniform(c.light_diffuse->min, c.light_diffuse->max));
  if (c.ambient_light)
    a.headlight_ambient = static_cast<float>(random_.uniform(c.ambient_light->min, c.ambient_light->max));
  return a;
}

Eigen::Vector3f hsv_to_rgb(double hue_turns, double saturation, double value) {
  // The pure hue (saturation 1, value 1), a piecewise-linear walk around the colour circle.
  const double h = 6.0 * (hue_turns - std::floor(hue_turns));
  const auto channel = [h](double offset) {
    const double k = std::fmod(offset + h, 6.0);
    return 1.0 - std::clamp(std::min(k, 4.0 - k), 0.0, 1.0);
  };
  const Eigen::Vector3d pure(channel(5.0), channel(3.0), channel(1.0));
  const Eigen::Vector3d rgb = value * ((1.0 - saturation) * Eigen::Vector3d::Ones() + saturation * pure);
  return rgb.cast<float>();
}

}  // namespace pushflow::sim
