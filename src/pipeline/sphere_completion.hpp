// The completed fruit widened to the silhouette of the depth sphere through
// its visible part (docs/method.md, "The depth sphere's silhouette"; not in
// Sec. IV-B, whose completion reads the mask alone). A fruit whose visible
// depth fits a sphere much better than a plane shows its own centre and
// radius; the camera sees such a sphere as the pixels whose rays meet it,
// whatever the estimator made of a mask that a shadow or an occluder cut
// short.
#pragma once

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/fruit_shape.hpp"

namespace pushview {

// Whether `fit` is a fruit's sphere a silhouette may trust: valid, of at
// least cfg.min_points readings, rms at most max_rms_vs_plane of the best
// plane's, and a radius within the profile's plausible radii
// (cfg.min_radius_share of the smallest, cfg.max_radius_share of the
// largest; the front cap's fit runs a little small).
bool sphere_fit_trusted(const SphereFit& fit, const FruitProfile& profile, const SphereCompletionConfig& cfg,
                        double max_rms_vs_plane);

// The pixels of `roi` (image pixels; may reach past the image) whose rays
// meet the sphere of fit's centre and radius_share x its radius, as a
// CV_8UC1 0/255 mask of roi's size.
cv::Mat sphere_silhouette(const SphereFit& fit, const Intrinsics& K, const cv::Rect& roi, double radius_share = 1.0);

// The completed mask full_roi (of `roi`, image pixels) and the sphere fitted
// to the depth of the blob's visible mask: first cut beyond the silhouette
// of cfg.trim_radius_share x that sphere (when > 0) if the fit is trusted at
// cfg.trim_max_rms_vs_plane (only at cfg.max_rms_vs_plane when the blob's
// type is a guess, FruitBlob::type_known false: a green lemon is an
// ellipsoid that the looser cut shortens), then widened to the sphere's own
// silhouette if trusted at cfg.max_rms_vs_plane. A lemon, no sphere, is left
// as it is unless cfg.lemons. In place.
void widen_to_sphere(cv::Mat& full_roi, const cv::Rect& roi, const FruitBlob& blob, const cv::Mat& depth_m,
                     const Intrinsics& K, const FruitProfile& profile, const SphereCompletionConfig& cfg);

}  // namespace pushview
