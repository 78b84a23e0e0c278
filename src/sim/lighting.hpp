// Lighting presets of the procedural scenes (sunny, overcast, shade,
// dusk, backlit, and for stress tests dusk_dim and backlit_hard): the sun and
// fill lights, material ambient, sky and background tints, the kind of far
// background, and the colour sensor's exposure, white balance, contrast, haze
// and noise. Pure data, no VTK.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace pushview::sim {

struct LightingPreset {
  std::string name;
  // Sun: direction the light travels (towards the scene), camera frame.
  Eigen::Vector3d sun_dir{0.4, 0.7, 0.6};
  Eigen::Vector3d sun_rgb{1.0, 0.96, 0.88};
  double sun_intensity = 1.0;  // 0 = no sun
  bool shadows = true;         // vtkShadowMapPass for the sun
  // Fill from around the camera (sky light), never casting shadows.
  Eigen::Vector3d fill_rgb{0.75, 0.85, 1.0};
  double fill_intensity = 0.35;
  double ambient = 0.18;       // material ambient coefficient
  double leaf_translucency = 0.0;  // backlit leaves glow: extra ambient on leaves
  // Sky and far background.
  Eigen::Vector3d sky_top{0.45, 0.62, 0.9}, sky_horizon{0.75, 0.83, 0.92};
  double background_gain = 1.0;  // far foliage brightness
  std::string background = "foliage";  // far background: foliage | bark (trunks, dry wood) | sky
  // Colour sensor (applied to the 8-bit render in linear-ish space).
  double exposure = 1.0;
  Eigen::Vector3d white_balance{1.0, 1.0, 1.0};  // per-channel gains, R G B
  double contrast = 1.0;   // around mid grey
  double gamma = 1.0;      // >1 brightens shadows
  double haze = 0.0;       // veiling glare towards haze_rgb
  Eigen::Vector3d haze_rgb{1, 1, 1};
  double noise_sd = 1.2;   // DN, before quantisation
  double saturation = 1.0;
};

// Throws std::invalid_argument for an unknown name.
LightingPreset lighting_preset(const std::string& name);

// The scene as the depth sensor's own light sees it: an active sensor
// (a stereo camera's projector, a time-of-flight emitter) lights the scene
// from the camera in the near infrared, so what it gets back depends on the
// surfaces and their angle, not on the daylight. No sun, a white headlight,
// no glow of backlit leaves, the far background at its own brightness and
// hazed towards a neutral grey; the background kind stays the scene's.
// Only the depth model's dark holes read it (depth_noise.hpp, with
// --dark-holes sensor); glints stay the daylight's, whose infrared
// saturates the sensor.
LightingPreset active_sensor_light(const LightingPreset& scene);
const std::vector<std::string>& lighting_names();  // the five presets of the benchmark
const std::vector<std::string>& stress_lighting_names();  // dusk_dim, backlit_hard

}  // namespace pushview::sim
