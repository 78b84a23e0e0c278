// Shape evidence for a fruit candidate of Sec. IV-A beyond its colour: a
// fruit is a compact convex blob whose depth stands out as a sphere of the
// fruit's size (least-squares sphere through the back-projected depth of
// the visible part). It tells green and yellow fruit from leaves of the same
// hue (flat or irregular) and rejects round fruit-coloured things whose depth
// is no fruit-sized sphere (a flat disc, a larger ball). See docs/method.md,
// "Fruit colours and shape evidence".
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"

namespace pushview {

struct SphereFit {
  bool valid = false;    // enough points for a fit
  double radius_m = 0;   // fitted sphere radius
  double rms_m = 0;      // RMS distance of the points to the sphere
  double plane_rms_m = 0;  // RMS distance of the same points to their best plane
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  int points = 0;
  int readings = 0;  // depth readings in the mask inside the box, before subsampling
};

// Sphere through the valid depth pixels (z > 0) of `mask` inside `box` of
// the image (mask and depth are full-image; only `box` is read).
SphereFit fit_depth_sphere(const cv::Mat& mask, const cv::Mat& depth_m, const cv::Rect& box, const Intrinsics& K);

// Area over convex hull area of the outline of `mask_box` (CV_8UC1, one
// candidate's box): 1 for a disc, low for a crescent or a clump.
double outline_solidity(const cv::Mat& mask_box);

// Whether the pixels of `mask_box` outline a fruit without any depth: convex
// (outline_solidity at least min_solidity) and round (the rotated box of
// the largest outline at most max_aspect times as long as it is wide).
bool round_outline(const cv::Mat& mask_box, double min_solidity, double max_aspect);

struct ShapeEvidence {
  bool judged = false;   // the visible part is large enough, with enough depth, to judge
  bool sphere = false;   // its depth is a fruit-sized sphere bulging towards the camera
  bool not_round = false;  // its depth is flat, concave or a sphere larger than any fruit
  bool flat = false;     // a plane fits its depth clearly better than a sphere (FruitShapeConfig::flat_sphere_vs_plane)
  double solidity = 0;   // area / convex hull area of the visible part
  SphereFit fit;
};

// Compactness and depth sphere of a candidate's visible part (`mask` and
// `depth_m` full-image, `bbox` its box), against the profile's plausible
// diameters. Not judged when the visible part covers less than
// cfg.min_support_disc of the expected disc or has too few depth readings.
ShapeEvidence fruit_shape_evidence(const cv::Mat& mask, const cv::Mat& depth_m, const cv::Rect& bbox,
                                   const Intrinsics& K, double depth_median_m, const FruitProfile& profile,
                                   const FruitShapeConfig& cfg);

// A fruit's front found in the depth (FruitShapeConfig, sphere_seeds): the
// pixel, its depth and the expected radius there, in the pixels of `mask`.
struct SphereSeed {
  cv::Point px;
  double z_m = 0;
  double radius_px = 0;
  double score = 0;  // share of the ring on the fruit's surface
};

// Fronts of fruit-sized spheres among the pixels of `mask` (CV_8UC1) with a
// depth reading, at focal length `fx` (of the mask's resolution); at most
// one per expected radius (the best), best first.
std::vector<SphereSeed> depth_sphere_seeds(const cv::Mat& mask, const cv::Mat& depth_m, double fx,
                                           double diameter_m, const FruitShapeConfig& cfg);

// Fronts of fruit-sized spheres voted by the surface normals of `mask`'s
// depth pixels (FruitShapeConfig::vote_seeds): a pixel's normal, from the
// depth vote_baseline_radii R to either side, points from the centre of a
// sphere of the expected radius R one radius behind it. A fruit's visible
// part votes for one centre however leaves or branches cut it, also when
// its front is hidden (where depth_sphere_seeds looks); a flat or thin
// surface spreads its votes. `K` is the camera of the mask's pixels. Seeds
// at the sphere's front (the centre's projection, the centre's depth less
// R), the most votes first.
std::vector<SphereSeed> voted_sphere_seeds(const cv::Mat& mask, const cv::Mat& depth_m, const Intrinsics& K,
                                           const FruitProfile& profile, const FruitShapeConfig& cfg);

}  // namespace pushview
