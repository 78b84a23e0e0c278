// A window of a scene around its target (see scene_crop.hpp).
#include "dataset/scene_crop.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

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

// The contract's rule for occludes_target (docs/format.md), on the pixels
// where the branch's cylinder projects over the fruit's hidden part, in
// front of the fruit's centre: the scene holds no mask of the branch's own.
constexpr int kOccludesMinPx = 20;

bool estimate_occludes(const SceneBranch& b, const SceneFruit& f, const Intrinsics& K) {
  if (b.p0_m.z() <= 0 || b.p1_m.z() <= 0 || f.mask_full.empty()) return false;
  const cv::Mat hidden = f.mask_full & ~f.mask_visible;
  cv::Mat under = cv::Mat::zeros(hidden.size(), CV_8UC1);
  constexpr int kPieces = 16;  // short pieces: each with its own depth and width
  for (int i = 0; i < kPieces; ++i) {
    const Eigen::Vector3d a = b.p0_m + (b.p1_m - b.p0_m) * (double(i) / kPieces);
    const Eigen::Vector3d c = b.p0_m + (b.p1_m - b.p0_m) * (double(i + 1) / kPieces);
    if (0.5 * (a.z() + c.z()) >= f.center_m.z()) continue;  // behind the fruit's centre
    const Eigen::Vector2d ua = project_px(K, a), uc = project_px(K, c);
    const double width_px = 2.0 * b.radius_m * K.fx / (0.5 * (a.z() + c.z()));
    const double far = 4.0 * (K.width + K.height);  // cv::line's int points
    if (ua.cwiseAbs().maxCoeff() > far || uc.cwiseAbs().maxCoeff() > far) continue;
    cv::line(under, cv::Point(int(std::lround(ua.x())), int(std::lround(ua.y()))),
             cv::Point(int(std::lround(uc.x())), int(std::lround(uc.y()))), cv::Scalar(255),
             std::max(1, static_cast<int>(std::lround(width_px))));
  }
  return cv::countNonZero(under & hidden) >= kOccludesMinPx;
}

}  // namespace

std::vector<size_t> fruits_to_crop(const Scene& s, int min_visible_px) {
  std::vector<size_t> out;
  for (size_t i = 0; i < s.fruits.size(); ++i)
    if (!s.fruits[i].mask_visible.empty() && cv::countNonZero(s.fruits[i].mask_visible) >= min_visible_px)
      out.push_back(i);
  return out;
}

Scene crop_around_target(const Scene& s, int width, int height) {
  const SceneFruit* target = s.target();
  if (!target)
    throw InputError((std::filesystem::path(s.dir) / "scene.json").string(), "no target fruit to crop around");
  Scene o = crop_around_fruit(s, static_cast<size_t>(target - s.fruits.data()), width, height);
  o.id = s.id;
  return o;
}

Scene crop_around_fruit(const Scene& s, size_t index, int width, int height) {
  const std::string origin = (std::filesystem::path(s.dir) / "scene.json").string();
  if (index >= s.fruits.size()) throw InputError(origin, "no fruit " + std::to_string(index) + " to crop around");
  const SceneFruit* target = &s.fruits[index];
  bool loaded = !s.bgr.empty() && !s.depth_raw.empty();
  for (const auto& f : s.fruits) loaded = loaded && !f.mask_full.empty() && !f.mask_visible.empty();
  if (!loaded) throw InputError(origin, "the scene's images are not loaded");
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
  o.id = s.id + "_f" + std::to_string(target->id);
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
    g.target = &f == target;
    g.mask_full = f.mask_full(window).clone();
    g.mask_visible = f.mask_visible(window).clone();
    const int full = cv::countNonZero(g.mask_full);
    if (full == 0 && !g.target) continue;  // not in the window at all
    g.visible_fraction = full > 0 ? double(cv::countNonZero(g.mask_visible)) / full : 0.0;
    o.fruits.push_back(g);
  }
  for (auto& b : o.branches) {
    if (!target->target) b.occludes_target = estimate_occludes(b, *target, s.camera);
    b.visible_px = static_cast<int>(std::lround(b.visible_px * share_inside(b, s.camera, window)));
  }
  o.push_model.reset();
  nlohmann::json src = s.source ? *s.source : nlohmann::json::object();
  if (!src.is_object()) src = {{"original", src}};
  src["crop"] = {{"of", s.id}, {"x0", window.x}, {"y0", window.y}, {"fruit", target->id}};
  if (!target->target) src["crop"]["occludes_target"] = "estimated";
  o.source = src;
  return o;
}

}  // namespace pushview
