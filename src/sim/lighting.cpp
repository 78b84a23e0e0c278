// The five lighting presets. Values were set by eye against orchard photos
// taken with RealSense-class colour sensors: hard sun with deep shadows and
// saturated colour (sunny); flat, low-contrast, slightly blue (overcast);
// dim, cool and noisy (shade); low, warm, raking sun with a blue fill (dusk);
// the sun behind the tree with a blown-out sky and dark fronts (backlit).
// Stress presets: dusk_dim, the last light after sunset (no sun, dim blue
// fill, an underexposed noisy image) in front of bark-coloured trunks and dry
// wood; backlit_hard, the sun low behind the branches with the sky filling
// the view behind them (strong glare, silhouetted fronts).
#include "sim/lighting.hpp"

#include <stdexcept>

namespace pushview::sim {

const std::vector<std::string>& lighting_names() {
  static const std::vector<std::string> n{"sunny", "overcast", "shade", "dusk", "backlit"};
  return n;
}

const std::vector<std::string>& stress_lighting_names() {
  static const std::vector<std::string> n{"dusk_dim", "backlit_hard"};
  return n;
}

LightingPreset lighting_preset(const std::string& name) {
  LightingPreset p;
  p.name = name;
  if (name == "sunny") {
    p.sun_dir = {0.45, 0.75, 0.5};
    p.sun_rgb = {1.0, 0.96, 0.88};
    p.sun_intensity = 1.05;
    p.shadows = true;
    p.fill_rgb = {0.7, 0.8, 1.0};
    p.fill_intensity = 0.28;
    p.ambient = 0.16;
    p.sky_top = {0.42, 0.6, 0.92};
    p.sky_horizon = {0.72, 0.82, 0.95};
    p.background_gain = 1.1;
    p.exposure = 1.0;
    p.contrast = 1.08;
    p.noise_sd = 1.0;
    p.saturation = 1.1;
  } else if (name == "overcast") {
    p.sun_dir = {0.1, 0.9, 0.4};
    p.sun_rgb = {0.95, 0.97, 1.0};
    p.sun_intensity = 0.45;
    p.shadows = false;
    p.fill_rgb = {0.92, 0.95, 1.0};
    p.fill_intensity = 0.55;
    p.ambient = 0.4;
    p.sky_top = {0.78, 0.8, 0.84};
    p.sky_horizon = {0.88, 0.89, 0.9};
    p.background_gain = 0.9;
    p.exposure = 1.05;
    p.white_balance = {0.97, 1.0, 1.04};
    p.contrast = 0.85;
    p.noise_sd = 1.3;
    p.saturation = 0.85;
  } else if (name == "shade") {
    p.sun_dir = {0.0, 1.0, 0.2};
    p.sun_intensity = 0.0;
    p.shadows = false;
    p.fill_rgb = {0.7, 0.8, 1.0};
    p.fill_intensity = 0.5;
    p.ambient = 0.3;
    p.sky_top = {0.6, 0.7, 0.85};
    p.sky_horizon = {0.75, 0.8, 0.88};
    p.background_gain = 0.7;
    p.exposure = 0.9;
    p.white_balance = {0.88, 1.0, 1.12};
    p.contrast = 0.9;
    p.gamma = 1.1;
    p.noise_sd = 2.2;
    p.saturation = 0.85;
  } else if (name == "dusk") {
    p.sun_dir = {0.92, 0.18, 0.35};
    p.sun_rgb = {1.0, 0.62, 0.34};
    p.sun_intensity = 0.95;
    p.shadows = true;
    p.fill_rgb = {0.45, 0.52, 0.8};
    p.fill_intensity = 0.34;
    p.ambient = 0.12;
    p.sky_top = {0.38, 0.42, 0.65};
    p.sky_horizon = {0.95, 0.62, 0.4};
    p.background_gain = 0.6;
    p.exposure = 1.2;
    p.white_balance = {1.0, 0.97, 0.95};
    p.contrast = 1.05;
    p.gamma = 1.05;
    p.noise_sd = 1.8;
  } else if (name == "backlit") {
    p.sun_dir = {-0.15, 0.45, -0.88};
    p.sun_rgb = {1.0, 0.97, 0.9};
    p.sun_intensity = 1.1;
    p.shadows = true;
    p.fill_rgb = {0.75, 0.82, 1.0};
    p.fill_intensity = 0.22;
    p.ambient = 0.13;
    p.leaf_translucency = 0.35;
    p.sky_top = {0.85, 0.9, 0.98};
    p.sky_horizon = {1.0, 1.0, 1.0};
    p.background_gain = 1.35;
    p.exposure = 1.1;
    p.contrast = 0.95;
    p.haze = 0.08;
    p.haze_rgb = {1.0, 0.98, 0.92};
    p.noise_sd = 1.5;
    p.saturation = 0.9;
  } else if (name == "dusk_dim") {
    p.sun_dir = {0.95, 0.05, 0.3};
    p.sun_intensity = 0.0;
    p.shadows = false;
    p.fill_rgb = {0.55, 0.55, 0.8};
    p.fill_intensity = 0.42;
    p.ambient = 0.16;
    p.sky_top = {0.2, 0.22, 0.38};
    p.sky_horizon = {0.52, 0.4, 0.36};
    p.background_gain = 0.55;
    p.background = "bark";
    p.exposure = 0.62;
    p.white_balance = {1.05, 0.95, 0.9};
    p.contrast = 0.9;
    p.gamma = 1.05;
    p.noise_sd = 3.2;
    p.saturation = 0.8;
  } else if (name == "backlit_hard") {
    p.sun_dir = {-0.1, 0.3, -0.95};
    p.sun_rgb = {1.0, 0.95, 0.85};
    p.sun_intensity = 1.35;
    p.shadows = true;
    p.fill_rgb = {0.75, 0.82, 1.0};
    p.fill_intensity = 0.14;
    p.ambient = 0.09;
    p.leaf_translucency = 0.45;
    p.sky_top = {0.92, 0.95, 1.0};
    p.sky_horizon = {1.0, 1.0, 1.0};
    p.background_gain = 1.4;
    p.background = "sky";
    p.exposure = 1.25;
    p.contrast = 0.9;
    p.haze = 0.2;
    p.haze_rgb = {1.0, 0.97, 0.9};
    p.noise_sd = 1.6;
    p.saturation = 0.8;
  } else {
    throw std::invalid_argument("unknown lighting '" + name +
                                "' (expected sunny, overcast, shade, dusk, backlit, dusk_dim or backlit_hard)");
  }
  return p;
}

LightingPreset active_sensor_light(const LightingPreset& scene) {
  LightingPreset p = scene;
  p.sun_intensity = 0;
  p.shadows = false;
  p.fill_rgb = {1.0, 1.0, 1.0};
  p.fill_intensity = 1.0;
  p.ambient = 0.2;
  p.leaf_translucency = 0;
  p.background_gain = 1.0;
  p.sky_top = p.sky_horizon = {0.85, 0.85, 0.85};  // the far background's haze: no daylight tint
  return p;
}

}  // namespace pushview::sim
