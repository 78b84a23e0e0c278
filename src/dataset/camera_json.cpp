// The contract's `camera` object (docs/format.md, "Camera"), read with
// bounds: a size that is a whole number of pixels within the image pixel
// cap, focal lengths that give a plausible field of view for that size, a
// principal point near the image and a depth scale of a real sensor. Wider
// values are refused rather than passed on: they overflow integer image
// sizes or make the pipeline allocate rasters far beyond the frame.
#include "dataset/camera_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "dataset/image_read.hpp"

namespace pushview {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

Intrinsics camera_from_json(const nlohmann::json& j, const std::string& origin) {
  if (!j.is_object()) throw InputError(origin, "\"camera\" must be an object");
  Intrinsics K;
  auto num = [&](const char* key) {
    auto it = j.find(key);
    if (it == j.end()) throw InputError(origin, std::string("camera is missing \"") + key + "\"");
    if (!it->is_number()) throw InputError(origin, std::string("camera \"") + key + "\" must be a number");
    const double v = it->get<double>();
    if (!std::isfinite(v)) throw InputError(origin, std::string("camera \"") + key + "\" must be finite");
    return v;
  };
  auto pixels = [&](const char* key) {
    const double v = num(key);
    if (v != std::floor(v))
      throw InputError(origin, std::string("camera \"") + key + "\" is " + fmt(v) + ", not a whole number of pixels");
    if (v < kMinImageSidePx || v > kMaxImageSidePx)
      throw InputError(origin, std::string("camera \"") + key + "\" is " + fmt(v) + ", outside " +
                                   std::to_string(kMinImageSidePx) + ".." + std::to_string(kMaxImageSidePx) + " pixels");
    return static_cast<int>(v);
  };
  K.width = pixels("width");
  K.height = pixels("height");
  K.fx = num("fx");
  K.fy = num("fy");
  K.cx = num("cx");
  K.cy = num("cy");
  K.depth_scale_m = num("depth_scale_m");
  const double pixels_total = double(K.width) * double(K.height);
  if (pixels_total > double(max_image_pixels()))
    throw InputError(origin, "camera size " + std::to_string(K.width) + "x" + std::to_string(K.height) +
                                 " is more than the limit of " + std::to_string(max_image_pixels()) +
                                 " pixels (raise it with PUSHVIEW_MAX_IMAGE_PIXELS if it is right)");
  if (K.fx <= 0 || K.fy <= 0) throw InputError(origin, "camera focal length (fx, fy) must be positive");
  const double side = std::max(K.width, K.height);
  for (const auto& [name, f] : {std::pair{"fx", K.fx}, std::pair{"fy", K.fy}})
    if (f < kMinFocalPerSide * side || f > kMaxFocalPerSide * side)
      throw InputError(origin, std::string("camera focal length ") + name + " = " + fmt(f) +
                                   " px is implausible for a " + std::to_string(K.width) + "x" +
                                   std::to_string(K.height) + " image (expected " + fmt(kMinFocalPerSide * side) +
                                   ".." + fmt(kMaxFocalPerSide * side) + " px): check the units");
  auto beyond_view = [](double c, int size, double f) {
    return std::max(std::abs(c), std::abs(size - 1 - c)) > kMaxRayTangent * f;
  };
  if (beyond_view(K.cx, K.width, K.fx) || beyond_view(K.cy, K.height, K.fy))
    throw InputError(origin, "camera principal point (" + fmt(K.cx) + ", " + fmt(K.cy) +
                                 ") lies far outside the " + std::to_string(K.width) + "x" +
                                 std::to_string(K.height) + " image (some pixel's ray beyond 80 degrees of the axis)");
  if (K.depth_scale_m <= 0) throw InputError(origin, "camera depth_scale_m must be positive");
  if (K.depth_scale_m < kMinDepthScaleM || K.depth_scale_m > kMaxDepthScaleM)
    throw InputError(origin, "camera depth_scale_m = " + fmt(K.depth_scale_m) + " is outside " +
                                 fmt(kMinDepthScaleM) + ".." + fmt(kMaxDepthScaleM) + " m per depth unit");
  return K;
}

nlohmann::json camera_to_json(const Intrinsics& K) {
  return {{"width", K.width}, {"height", K.height}, {"fx", K.fx}, {"fy", K.fy},
          {"cx", K.cx},       {"cy", K.cy},         {"depth_scale_m", K.depth_scale_m}};
}

}  // namespace pushview
