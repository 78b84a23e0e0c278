// Depth of an RGB-D camera from the exact z of the ID pass, registered to the
// colour image, for two sensor models:
//  - RealSense D435 (active stereo): Intel's RMS error model
//    sigma(z) = z^2 * s / (f * B) (s = 0.08 px subpixel, B = 50 mm,
//    f = 383 px for the depth imager at 640 px), the invalid band left of
//    near objects (the right imager cannot see there), no reading nearer
//    than 0.28 m (minimum range);
//  - Azure Kinect (time of flight, NFOV unbinned, registered to the
//    1920x1080 colour camera): sigma(z) = 1.5 mm + 1.5 mm/m^2 * z^2, the
//    registration shadow beside near objects (32 mm between the cameras), no
//    reading outside the depth camera's 75 x 65 degree hexagonal field of view
//    (the left and right strips and the corners of the colour image), no
//    reading nearer than 0.5 m.
// Both: dropouts at depth discontinuities (a band about one pixel per 615 px
// of focal length wide), clumped holes on very dark surfaces (little IR
// return; dark in the daylight render, or with sensor_bgr under the
// sensor's own light) and on glints (specular highlights saturate the
// sensor), no reading on the sky, and 16-bit quantisation in units of
// depth_scale_m.
// Optional (fatten_px > 0, off in both presets so that committed scenes
// stay as they were made): stereo foreground fattening. A block matcher's
// window that straddles a silhouette matches the nearer, textured surface,
// so the background beside a near object reads the object's depth: a thin
// branch is wider in the depth than in the colour image.
// Optional (mixed_p > 0, off in both presets): mixed pixels. A time-of-
// flight pixel that sees both sides of a silhouette returns a depth between
// them (a "flying pixel"); that share of the discontinuity pixels not
// dropped reads a uniform blend of its own depth and the other side's.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "core/camera.hpp"

namespace pushview::sim {

struct DepthModel {
  double subpixel = 0.08;    // s, px (stereo term)
  double baseline_m = 0.05;  // B: stereo baseline, or colour-to-depth offset (shadow band)
  double focal_px = 383.0;   // f of the depth imager (stereo term)
  double tof_sigma0_m = 0.0;     // time-of-flight term: sigma0 + k z^2
  double tof_sigma_k = 0.0;      // 1/m
  double min_z_m = 0.28;
  double max_z_m = 8.0;
  double fov_tan_x = 0.0, fov_tan_y = 0.0;  // > 0: depth field of view (half-angle tangents); outside reads 0
  double fov_corner = 1.0;   // hexagonal cut: |x|/tan_x + |y|/tan_y <= 1 + fov_corner
  double edge_rel_jump = 0.04;  // a neighbour this much (relatively) nearer or farther: a discontinuity
  double edge_drop_p = 0.55;    // share of discontinuity pixels that read nothing
  double dark_level = 0.05;     // lit luminance (0..1) below which a surface returns too little light
  double dark_drop_p = 0.6;
  double glint_level = 0.96;    // lit luminance above which a highlight saturates
  double glint_drop_p = 0.85;
  double fatten_px = 0;         // > 0: foreground fattening this far (px at 615 px focal; scaled with fx)
  double mixed_p = 0;           // share of the discontinuity pixels kept that read between the two surfaces
};

DepthModel d435_depth_model();
DepthModel azure_kinect_depth_model();
// "d435" | "azure_kinect"; throws std::invalid_argument otherwise.
DepthModel depth_model(const std::string& sensor);

double depth_sigma_m(double z, const DepthModel& dm = {});

// z_m: CV_32FC1 exact z in metres, 0 = no surface. lit_bgr (optional,
// CV_8UC3 of the same size): the lit colour render before sensor effects,
// for the glint holes, and for the dark holes unless sensor_bgr is given:
// the render under the sensor's own light (active_sensor_light), since an
// active sensor's return does not fade with the daylight. Returns CV_16UC1.
cv::Mat simulate_depth(const cv::Mat& z_m, const Intrinsics& K, uint32_t seed, const DepthModel& dm = {},
                       const cv::Mat& lit_bgr = cv::Mat(), const cv::Mat& sensor_bgr = cv::Mat());

}  // namespace pushview::sim
