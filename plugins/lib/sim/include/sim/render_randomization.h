#pragma once
// Seeded per-image domain randomisation of the rendered scene's appearance: the floor's colour and checker scale,
// the sun's direction and strength, and the ambient light. A pose network trained on such images does not learn one
// floor and one light. Only the RGB pass changes: geometry, masks and depth stay exact.
//
//   RenderRandomizer randomizer(config, seed);            // config.validate() first
//   SceneAppearance look = randomizer.draw();             // one draw per image
//   RenderRequest request;
//   request.appearance = &look;
//   renderer->render(*world, request, &frame);
//
// Every part is off by default (neutral settings give the model's own look, bit for bit).

#include <sim/seeded_random.h>
#include <pushflow/status.h>

#include <Eigen/Core>

#include <cstdint>
#include <optional>

namespace pushflow::sim {

// A closed interval [min, max] a value is drawn from, uniformly.
struct UniformRange {
  double min = 0.0;
  double max = 0.0;
};

struct RenderRandomizationConfig {
  // Floor tint, which multiplies the floor's checker texture: a colour of uniform hue, with saturation and
  // brightness (HSV value) drawn in these ranges, all in [0, 1]. Brightness 1 and saturation 0 (white) = the
  // model's floor. Low saturation gives greys, orange hues at lower brightness browns.
  UniformRange floor_tint_brightness{1.0, 1.0};
  UniformRange floor_tint_saturation{0.0, 0.0};
  // Multiplies the floor material's texture repeat: 2 = checker squares half as large. 1 = the model's.
  UniformRange floor_texrepeat_scale{1.0, 1.0};
  // The sun (the model's directional light) shines from a direction drawn uniformly over the cone of this half-angle
  // around straight down, in degrees. 0 = the model's fixed direction.
  double light_cone_deg = 0.0;
  // The sun's diffuse intensity (grey, in [0, 1]); unset = the model's.
  std::optional<UniformRange> light_diffuse;
  // The headlight's ambient intensity (grey, in [0, 1]), which lights every surface evenly; unset = the model's.
  std::optional<UniformRange> ambient_light;

  // Names the offending field (fields are named like the sim_world parameters that set them).
  Status validate() const;
  bool enabled() const;
};

// One image's appearance; an unset part keeps the model's.
struct SceneAppearance {
  std::optional<Eigen::Vector3f> floor_tint_rgb;  // multiplies the floor material's colour
  std::optional<float> floor_texrepeat_scale;     // multiplies the floor material's texture repeat
  std::optional<Eigen::Vector3f> sun_direction_W;  // unit vector, the direction the light travels (z < 0: down)
  std::optional<float> sun_diffuse;
  std::optional<float> headlight_ambient;
};

class RenderRandomizer {
 public:
  RenderRandomizer(const RenderRandomizationConfig& config, uint64_t seed) : config_(config), random_(seed) {}
  // Draws the next image's appearance; only the enabled parts are set.
  SceneAppearance draw();

 private:
  RenderRandomizationConfig config_;
  SeededRandom random_;
};

// RGB in [0, 1] of a colour given as hue (turns, [0, 1)), saturation and value (both in [0, 1]).
Eigen::Vector3f hsv_to_rgb(double hue_turns, double saturation, double value);

}  // namespace pushflow::sim
