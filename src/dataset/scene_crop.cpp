// A window of a scene around its target (see scene_crop.hpp).
#include "dataset/scene_crop.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "dataset/camera_json.hpp"

namespace pushview {

namespace {

// Share of the branch's axis, sampled evenly in 3D, whose image lies in the
// window (samples behind the camera count as outside).
double share_inside(const SceneBranch& b, const Intrinsics& K, const cv::Rect& window) {
  constexpr int kSamples = 200;
  int inside = 0;
  for (int i = 0; i <= kSamples; ++i) {
    const Eigen::Vector3d p = b.p0_m + (b.p1_m - b.p0_m) * (double(i) / kSamples);
    if (p.z() <= 0) continue;
    const Eigen::Vector2d uv = project_px(K, p);
    inside += uv.x() >= window.x - 0.5 && uv.x() < window.x + window.width - 0.5 && uv.y() >= window.y - 0.5 &&
              uv.y() < window.y + window.height - 0.5;
  }
  return double(inside) / (kSamples + 1);
}

}  // namespace

Scene crop_around_target(const Scene& s, int width, int height) {
  const std::string origin = (std::filesystem::path(s.dir) / "scene.json").string();
  const SceneFruit* target = s.target();
  if (!target) throw InputError(origin, "no target fruit to crop around");
  if (s.bgr.empty() || s.depth_raw.empty() || target->mask_full.empty())
    throw InputError(origin, "the scene's images are not loaded");
  if (width < kMinImageSidePx || height < kMinImageSidePx || width > s.camera.width || height > s.camera.height)
    throw InputError(origin, "a " + std::to_string(width) + "x" + std::to_string(height) + " crop does not fit the " +
                                 std::to_string(s.camera.width) + "x" + std::to_string(s.camera.height) +
                                 " frame (each side " + std::to_string(kMinImageSidePx) + " px up to the frame's)");
  const Eigen::Vector2d c = project_px(s.camera, target->center_m);
  // lround of a far-off projection is bounded first: clamp works on doubles.
  const double x_lo = std::clamp(c.x() - 0.5 * (width - 1), 0.0, double(s.camera.width - width));
  const double y_lo = std::clamp(c.y() - 0.5 * (height - 1), 0.0, double(s.camera.height - height));
  const cv::Rect window(static_cast<int>(std::lround(x_lo)), static_cast<int>(std::lround(y_lo)), width, height);

  Scene o = s;
  o.camera.width = width;
  o.camera.height = height;
  o.camera.cx -= window.x;
  o.camera.cy -= window.y;
  // The window's rays are the frame's, so its camera is within bounds when
  // the frame's is, except for the focal length per side of a tiny window.
  try {
    (void)camera_from_json(camera_to_json(o.camera), origin);
  } catch (const InputError& e) {
    throw InputError(origin, "the crop's camera is out of bounds: " + e.problem());
  }
  o.bgr = s.bgr(window).clone();
  o.depth_raw = s.depth_raw(window).clone();
  o.fruits.clear();
  for (const auto& f : s.fruits) {
    SceneFruit g = f;
    g.mask_full = f.mask_full(window).clone();
    g.mask_visible = f.mask_visible(window).clone();
    const int full = cv::countNonZero(g.mask_full);
    if (full == 0 && !g.target) continue;  // not in the window at all
    g.visible_fraction = full > 0 ? double(cv::countNonZero(g.mask_visible)) / full : 0.0;
    o.fruits.push_back(g);
  }
  for (auto& b : o.branches)
    b.visible_px = static_cast<int>(std::lround(b.visible_px * share_inside(b, s.camera, window)));
  o.push_model.reset();
  nlohmann::json src = s.source ? *s.source : nlohmann::json::object();
  if (!src.is_object()) src = {{"original", src}};
  src["crop"] = {{"of", s.id}, {"x0", window.x}, {"y0", window.y}};
  o.source = src;
  return o;
}

}  // namespace pushview
