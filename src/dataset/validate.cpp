// Contract checks behind `pushview validate` (docs/format.md, scene
// directory): see validate.hpp for the list.
#include "dataset/validate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "core/input_error.hpp"
#include "dataset/scene_io.hpp"
#include "core/camera.hpp"

namespace fs = std::filesystem;

namespace pushview {
namespace {

constexpr double kFractionTolerance = 0.01;
constexpr int kOccludeMinPx = 20;  // contract: occludes_target needs >= 20 pixels in the target's mask_full

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

struct Checker {
  const Scene& s;
  std::vector<ValidationProblem>& out;
  std::string json_path;

  void add(const std::string& file, const std::string& problem) { out.push_back({file, problem}); }

  // Reads an image, recording (not throwing) its problem; empty Mat on failure.
  cv::Mat image(const std::string& name, int type) {
    try {
      return read_scene_image(resolve_in_scene(s.dir, name, json_path), type, s.camera);
    } catch (const InputError& e) {
      add(e.file(), e.problem());
      return {};
    }
  }

  bool binary(const cv::Mat& m, const std::string& name) {
    const int nonbinary = cv::countNonZero((m != 0) & (m != 255));
    if (nonbinary)
      add(path(name), std::to_string(nonbinary) + " pixels are neither 0 nor 255 (masks must be binary)");
    return nonbinary == 0;
  }
  std::string path(const std::string& name) const { return (fs::path(s.dir) / name).string(); }

  void fruit(const SceneFruit& f) {
    const std::string who = "fruit " + std::to_string(f.id);
    cv::Mat full = image(f.mask_full_file, CV_8UC1), vis = image(f.mask_visible_file, CV_8UC1);
    if (full.empty() || vis.empty()) return;
    const bool full_binary = binary(full, f.mask_full_file);  // both checked: both reported
    const bool visible_binary = binary(vis, f.mask_visible_file);
    const bool bin = full_binary && visible_binary;
    const int outside = cv::countNonZero(vis & ~full);
    if (outside)
      add(path(f.mask_visible_file), std::to_string(outside) + " pixels of mask_visible lie outside mask_full (" +
                                         f.mask_full_file + ")");
    const int a_full = cv::countNonZero(full), a_vis = cv::countNonZero(vis);
    if (a_full == 0) {
      if (f.target) add(path(f.mask_full_file), "the target's mask_full is empty");
      return;
    }
    const double ratio = double(a_vis) / a_full;
    if (bin && std::abs(ratio - f.visible_fraction) > kFractionTolerance)
      add(json_path, who + " visible_fraction is " + fmt(f.visible_fraction) + ", the masks give " + fmt(ratio) +
                         " (" + std::to_string(a_vis) + "/" + std::to_string(a_full) + " px)");
  }

  // What the annotation alone can say about occludes_target = true: enough
  // visible pixels, some part nearer than the target's back, and a projected
  // band (axis +- radius, plus 2 px) that reaches the target's mask_full.
  void occludes(const SceneBranch& b, const SceneFruit& target, const cv::Mat& target_full) {
    if (!b.occludes_target) return;
    const std::string who = "branch " + std::to_string(b.id) + " has occludes_target true but ";
    if (b.visible_px < kOccludeMinPx) {
      add(json_path, who + "visible_px " + std::to_string(b.visible_px) + " < " + std::to_string(kOccludeMinPx));
      return;
    }
    const double target_back = target.center_m.z() + target.radii_m.maxCoeff();
    if (std::min(b.p0_m.z(), b.p1_m.z()) - b.radius_m >= target_back) {
      add(json_path, who + "lies entirely behind the target");
      return;
    }
    if (target_full.empty()) return;
    // Clip the axis to z >= 1 cm, then draw it thick enough for its radius.
    Eigen::Vector3d p = b.p0_m, q = b.p1_m;
    const double zmin = 0.01;
    if (p.z() < zmin && q.z() < zmin) return;  // behind the camera: cannot check
    if (p.z() < zmin) p = p + (q - p) * ((zmin - p.z()) / (q.z() - p.z()));
    if (q.z() < zmin) q = q + (p - q) * ((zmin - q.z()) / (p.z() - q.z()));
    cv::Mat band = cv::Mat::zeros(target_full.size(), CV_8UC1);
    const int steps = 64;
    // A radius beyond the image's extent covers all of it (and an absurd
    // radius_m in the file must not overflow the pixel count).
    const double extent_px = double(band.cols) + band.rows;
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector3d c = p + (q - p) * (double(i) / steps);
      const Eigen::Vector2d uv = project_px(s.camera, c);
      const double r_px = s.camera.fx * b.radius_m / c.z() + 2.0;
      if (!std::isfinite(r_px) || std::abs(uv.x()) > 1e5 || std::abs(uv.y()) > 1e5) continue;
      cv::circle(band, cv::Point(int(std::lround(uv.x())), int(std::lround(uv.y()))),
                 int(std::ceil(std::clamp(r_px, 1.0, extent_px))), 255, cv::FILLED);
    }
    if (cv::countNonZero(band & target_full) == 0)
      add(json_path, who + "its projection does not reach the target's mask_full");
  }

  void run() {
    image(s.rgb_file, CV_8UC3);
    image(s.depth_file, CV_16UC1);
    std::set<int> ids;
    for (const auto& f : s.fruits)
      if (!ids.insert(f.id).second) add(json_path, "fruit id " + std::to_string(f.id) + " is used twice");
    ids.clear();
    for (const auto& b : s.branches)
      if (!ids.insert(b.id).second) add(json_path, "branch id " + std::to_string(b.id) + " is used twice");
    for (const auto& f : s.fruits) fruit(f);
    const SceneFruit* t = s.target();
    cv::Mat target_full;
    try {
      target_full = read_scene_image(resolve_in_scene(s.dir, t->mask_full_file, json_path), CV_8UC1, s.camera);
    } catch (const InputError&) {  // already reported by fruit()
    }
    const int max_px = s.camera.width * s.camera.height;
    for (const auto& b : s.branches) {
      if (b.visible_px > max_px)
        add(json_path, "branch " + std::to_string(b.id) + " visible_px " + std::to_string(b.visible_px) +
                           " exceeds the image's " + std::to_string(max_px) + " pixels");
      occludes(b, *t, target_full);
    }
  }
};

}  // namespace

std::vector<ValidationProblem> validate_scene(const std::string& dir) {
  std::vector<ValidationProblem> out;
  Scene s;
  try {
    s = load_scene(dir, false);  // structure first: without it nothing else can be checked
  } catch (const InputError& e) {
    out.push_back({e.file(), e.problem()});
    return out;
  }
  Checker c{s, out, (fs::path(dir) / "scene.json").string()};
  c.run();
  return out;
}

ValidationReport validate_path(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) throw InputError(path, "not a directory");
  std::vector<std::string> dirs;
  if (fs::exists(fs::path(path) / "scene.json", ec))
    dirs.push_back(path);
  else
    dirs = list_scene_dirs(path);
  ValidationReport r;
  if (dirs.empty()) r.problems.push_back({path, "no scene directories (no scene.json here or in a sub-directory)"});
  for (const auto& d : dirs) {
    auto p = validate_scene(d);
    ++r.scenes;
    if (!p.empty()) ++r.bad_scenes;
    r.problems.insert(r.problems.end(), p.begin(), p.end());
  }
  return r;
}

}  // namespace pushview
