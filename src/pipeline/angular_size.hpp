// Angular size of an image box under the pinhole model (Sec. IV-A's
// mapping m, core/camera.hpp): what a fruit of known diameter spans, and
// the distance at which it spans a box (docs/method.md, stages 1 and 6).
#pragma once

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "core/camera.hpp"

namespace pushview {

// The centre of box in image pixels (pixel (0,0) is the centre of the
// top-left pixel).
inline Eigen::Vector2d box_centre_px(const cv::Rect& box) {
  return {box.x + 0.5 * (box.width - 1), box.y + 0.5 * (box.height - 1)};
}

// 2 tan of half the angle between the rays through the outer edges of box,
// across its middle row and down its middle column: a sphere's diameter
// over its distance. On the optical axis this is the box's size over fx and
// fy; off the axis a sphere's image is stretched (by 1/cos of the ray's
// angle, 1.4 at the corner of a 90-degree camera), and the angle is not.
Eigen::Vector2d angular_extent(const cv::Rect& box, const Intrinsics& K);

// The depth z (along the optical axis, as the depth image stores it) of a
// sphere of diameter_m whose image spans box on its larger angular side:
// its distance diameter_m / extent along the ray through the box's centre.
// On the axis this is diameter_m fx / side; at 40 degrees off it, that
// on-axis rule gives a depth whose sizes come out cos(40) = 0.77 too small.
// Precondition: box not empty.
double depth_for_angular_size(double diameter_m, const cv::Rect& box, const Intrinsics& K);

}  // namespace pushview
