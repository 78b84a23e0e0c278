// Colour-sensor effects of the RealSense D435 RGB stream applied to a
// rendered image: veiling haze, exposure, white balance, saturation,
// contrast and gamma of the preset, vignetting, optical blur, and read plus
// shot noise. Deterministic in `seed`.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "sim/lighting.hpp"

namespace pushview::sim {

cv::Mat apply_color_sensor(const cv::Mat& bgr, const LightingPreset& L, double exposure_jitter, uint32_t seed);

}  // namespace pushview::sim
