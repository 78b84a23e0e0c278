// The contract's `camera` object <-> Intrinsics.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/camera.hpp"

namespace pushview {

// Bounds of a usable camera (docs/format.md, "Camera"). The smallest image
// side the pipeline's kernels and crops work on; the largest any sensor has.
inline constexpr int kMinImageSidePx = 16;
inline constexpr int kMaxImageSidePx = 65535;
// fx and fy relative to the longer image side: 0.1 is a ~160 degree field
// of view, 100 a ~0.6 degree one (a 16 px crop of a 1920 px camera is at
// 57); outside that the units are wrong.
inline constexpr double kMinFocalPerSide = 0.1;
inline constexpr double kMaxFocalPerSide = 100.0;
// Every pixel's ray within 80 degrees of the optical axis: |u - cx| <= this
// times fx for u = 0 and u = width - 1 (and so for v). A crop of a larger
// frame keeps that frame's principal point, which may lie far outside the
// crop (a 240 px crop at the edge of a 1920 px frame: 700 px away).
inline constexpr double kMaxRayTangent = 5.67;  // tan(80 degrees)
// Metres per depth unit: 1 um .. 1 m.
inline constexpr double kMinDepthScaleM = 1e-6;
inline constexpr double kMaxDepthScaleM = 1.0;

// Throws InputError(origin, ...) for a missing key, a wrong type, a size that
// is not a whole number of pixels or lies outside the bounds above or the
// image pixel cap (image_read.hpp), an implausible focal length, principal
// point or depth scale.
Intrinsics camera_from_json(const nlohmann::json& j, const std::string& origin);
nlohmann::json camera_to_json(const Intrinsics& K);

}  // namespace pushview
