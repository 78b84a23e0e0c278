// Procedural orchard tree around a target fruit: the target, alone or in a
// cluster of 2-5 touching fruits, scaffold limbs behind it, the bearing
// branch it hangs from, side twigs, leaf clusters, front branches and leaves
// placed to hide a requested share of the target, distractor fruits, decoys
// (fruit-coloured balls that are not fruit) and a far background. Pure
// geometry (SceneModel), no rendering.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.hpp"
#include "sim/scene_model.hpp"

namespace pushview::sim {

struct SynthParams {
  std::string fruit = "orange";   // apple | lemon | orange
  std::string lighting = "sunny"; // a lighting_names() preset
  std::string level = "mid";      // occlusion level: high | mid | low (visible fraction band)
  uint64_t seed = 1;
  Intrinsics camera;              // D435 colour stream, 640x480 by default
  std::string sensor = "d435";    // depth model: d435 | azure_kinect (depth_noise.hpp)
  double depth_fatten_px = 0;     // stereo foreground fattening, px at 615 px focal (DepthModel::fatten_px)
  double depth_mixed_share = 0;   // time-of-flight mixed pixels at silhouettes (DepthModel::mixed_p)
  // What the depth's dark holes follow: "daylight" (the lit render, as the
  // committed scenes were made) or "sensor" (the sensor's own light,
  // lighting.hpp active_sensor_light: a dusk frame reads as a sunlit one).
  std::string dark_holes = "daylight";
  // Colour variety: apple red | bicolour | green | yellow, citrus ripe |
  // unripe (green-yellow); "auto" draws one from the seed.
  std::string variety = "auto";
  int cluster = -1;               // fruits in the target's cluster, 1-5; -1 draws it from the seed
  int decoys = -1;                // fruit-coloured balls, 0-3; -1 draws it from the seed
  double min_z_m = 0.4, max_z_m = 1.5;  // target depth range
  double exposure_ev = 0.0;       // exposure offset in stops (sensor.hpp)
  Eigen::Vector3d cast{1.0, 1.0, 1.0};  // colour cast, per-channel gains R G B
};

// The varieties of a fruit type ("auto" excluded). Throws
// std::invalid_argument for an unknown fruit.
const std::vector<std::string>& fruit_varieties(const std::string& fruit);
// Checks every field of p (names, ranges); throws std::invalid_argument
// with a one-line message naming the field.
void validate_params(const SynthParams& p);

struct Band { double lo, hi; };
// Visible-fraction band of a level: high 0.70-0.95, mid 0.45-0.70, low 0.20-0.45.
// Throws std::invalid_argument for an unknown level.
Band level_band(const std::string& level);

// Builds attempt `attempt` of the scene: the target fruit and camera depend on
// the seed only; everything else also on the attempt. `cover` is the share of
// the target's area the front branches and leaves are placed to hide (0..0.85).
SceneModel build_model(const SynthParams& p, int attempt, double cover);

// Area share of a unit disc inside the band |y - offset| <= half_width.
double disc_band_cover(double offset, double half_width);

}  // namespace pushview::sim
