// File adapters around the pure pipeline (see run_io.hpp): frames in,
// `pushview-result/1` directories out and back.
#include "dataset/run_io.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/atomic_write.hpp"
#include "dataset/camera_json.hpp"
#include "dataset/image_read.hpp"
#include "dataset/input_file.hpp"
#include "dataset/json_file.hpp"
#include "core/input_error.hpp"
#include "dataset/scene_io.hpp"
#include "pipeline/view_frustum.hpp"

namespace pushview {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// An integer key with a default; a float outside int (e.g. 1e30) is an
// error, not a conversion with undefined behaviour.
int get_int(const json& j, const char* key, int fallback, const std::string& origin) {
  auto it = j.find(key);
  if (it == j.end()) return fallback;
  const double d = it->is_number() ? it->get<double>() : NAN;
  if (!(std::floor(d) == d && d >= std::numeric_limits<int>::min() && d <= std::numeric_limits<int>::max()))
    throw InputError(origin, std::string("\"") + key + "\" must be an integer");
  return static_cast<int>(d);
}


// Rounds to a fixed number of decimals so result files stay readable.
double r6(double x) { return std::round(x * 1e6) / 1e6; }
json vec6(const Eigen::Vector3d& v) { return {r6(v.x()), r6(v.y()), r6(v.z())}; }
json vec6(const Eigen::Vector2d& v) { return {r6(v.x()), r6(v.y())}; }

Eigen::Vector3d get3(const json& j, const char* key, const std::string& origin) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_array() || it->size() != 3)
    throw InputError(origin, std::string("\"") + key + "\" must be an array of 3 numbers");
  return {(*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>()};
}
Eigen::Vector2d get2(const json& j, const char* key, const std::string& origin) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_array() || it->size() != 2)
    throw InputError(origin, std::string("\"") + key + "\" must be an array of 2 numbers");
  return {(*it)[0].get<double>(), (*it)[1].get<double>()};
}

}  // namespace

Frame frame_from_scene(const Scene& scene) {
  Frame f;
  f.K = scene.camera;
  f.bgr = scene.bgr;
  scene.depth_raw.convertTo(f.depth_m, CV_32F, scene.camera.depth_scale_m);
  return f;
}

void check_frame(const Frame& frame, const std::string& rgb_origin, const std::string& depth_origin) {
  if (frame.bgr.type() != CV_8UC3) throw InputError(rgb_origin, "RGB image must be 8-bit with 3 channels");
  if (frame.bgr.size() != frame.depth_m.size())
    throw InputError(depth_origin, "depth is " + std::to_string(frame.depth_m.cols) + "x" +
                                       std::to_string(frame.depth_m.rows) + " but RGB is " +
                                       std::to_string(frame.bgr.cols) + "x" + std::to_string(frame.bgr.rows));
  if (frame.bgr.cols != frame.K.width || frame.bgr.rows != frame.K.height)
    throw InputError(rgb_origin, "image is " + std::to_string(frame.bgr.cols) + "x" +
                                     std::to_string(frame.bgr.rows) + " but the camera says " +
                                     std::to_string(frame.K.width) + "x" + std::to_string(frame.K.height));
  if (cv::countNonZero(frame.depth_m > 0) == 0) throw InputError(depth_origin, "depth is all zero (no readings)");
}

// rgb (8-bit, 3 channels; an alpha channel is dropped) and 16-bit depth in
// camera.depth_scale_m units, converted to metres and checked together.
static Frame read_frame_images(const std::string& rgb_path, const std::string& depth_path, const Intrinsics& K) {
  Frame f;
  f.K = K;
  f.bgr = colour_to_bgr8(read_image_file(rgb_path), rgb_path);
  const cv::Mat raw = read_image_file(depth_path);
  if (raw.type() != CV_16UC1) throw InputError(depth_path, "depth must be a 16-bit, 1-channel PNG");
  raw.convertTo(f.depth_m, CV_32F, K.depth_scale_m);
  check_frame(f, rgb_path, depth_path);
  return f;
}

Frame load_raw_frame(const std::string& rgb_path, const std::string& depth_path, const std::string& camera_path) {
  json cam = read_json_file(camera_path);
  if (cam.is_object() && cam.contains("camera")) cam = cam["camera"];
  return read_frame_images(rgb_path, depth_path, camera_from_json(cam, camera_path));
}

Frame load_scene_frame(const std::string& scene_dir) {
  const fs::path dir(scene_dir);
  const std::string json_path = (dir / "scene.json").string();
  if (!fs::is_directory(dir)) throw InputError(scene_dir, "not a directory");
  const json j = read_json_file(json_path);
  if (!j.is_object()) throw InputError(json_path, "scene.json must be a JSON object");
  if (!j.contains("camera")) throw InputError(json_path, "missing \"camera\"");
  // Default names are resolved too: a symlink rgb.png pointing outside the
  // directory is refused like a "../" name.
  auto name_of = [&](const json& obj, const char* key, const std::string& fallback) {
    if (obj.contains(key) && !obj[key].is_string())
      throw InputError(json_path, std::string("\"") + key + "\" must be a file name");
    const std::string rel = obj.contains(key) ? obj[key].get<std::string>() : fallback;
    require_no_nul(rel, json_path);
    try {
      resolve_in_scene(scene_dir, rel, json_path);
    } catch (const InputError& e) {
      if (e.file() != json_path) throw;  // the file itself (a loop, an over-long name) is named
      throw InputError(json_path, std::string("\"") + key + "\": " + e.problem());
    }
    return rel;
  };
  const std::string rgb = name_of(j, "rgb", "rgb.png"), depth = name_of(j, "depth", "depth.png");
  for (const char* list : {"fruits"})
    if (j.contains(list) && j[list].is_array())
      for (const auto& fr : j[list])
        if (fr.is_object())
          for (const char* key : {"mask_full", "mask_visible"})
            if (fr.contains(key)) name_of(fr, key, "");
  const Intrinsics K = camera_from_json(j["camera"], json_path);
  return read_frame_images((dir / rgb).string(), (dir / depth).string(), K);
}

std::string result_to_json(const PipelineResult& r, const std::string& scene_id) {
  json j;
  j["format"] = "pushview-result/1";
  j["scene"] = scene_id;
  j["status"] = to_string(r.status);
  j["target_source"] = to_string(r.target_source);  // extra key: who chose the target
  if (r.status == Status::NoBranch) j["no_branch_reason"] = to_string(r.no_branch_reason);  // extra key: why no push
  if (r.fruit) {
    const FruitEstimate& f = *r.fruit;
    j["fruit"] = {{"type", to_string(f.type)},
                  {"center_px", vec6(f.center_px)},
                  {"center_m", vec6(f.center_m)},
                  {"size_m", vec6(f.size_m)},
                  {"mask_visible", "est_visible.png"},
                  {"mask_full", "est_full.png"},
                  {"occlusion_ratio", r6(f.occlusion_ratio)},
                  {"occluded", f.occluded},
                  {"view_gradient", vec6(f.view_gradient)}};
  } else {
    j["fruit"] = nullptr;
  }
  json lines = json::array();
  for (const auto& l : r.lines) lines.push_back({{"p0_m", vec6(l.p0_m)}, {"p1_m", vec6(l.p1_m)}, {"near_view", l.near_view}});
  j["lines"] = lines;
  json lines2d = json::array();
  for (const auto& l : r.lines_2d) lines2d.push_back({{"p0_px", vec6(l.p0_px)}, {"p1_px", vec6(l.p1_px)}});
  j["lines_2d"] = lines2d;  // extra key (allowed by the contract): the 2D Hough segments
  if (r.push) {
    const PushAction& p = *r.push;
    j["push"] = {{"line_index", p.line_index},
                 {"point_m", vec6(p.point_m)},
                 {"direction_m", vec6(p.direction)},
                 {"distance_m", r6(p.distance_m)},
                 {"tool_axis_m", vec6(p.tool_axis)},
                 {"crosses_frustum", p.crosses_frustum}};
  } else {
    j["push"] = nullptr;
  }
  json t = json::object();
  for (const auto& [k, v] : r.timings_ms) t[k] = std::round(v * 1000.0) / 1000.0;
  j["timings_ms"] = t;
  return j.dump(2);
}

void write_result_dir(const PipelineResult& r, const std::string& scene_id, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir, "cannot create the output directory: " + ec.message());
  if (r.fruit) {
    write_image_atomic((fs::path(out_dir) / "est_visible.png").string(), r.fruit->mask_visible);
    write_image_atomic((fs::path(out_dir) / "est_full.png").string(), r.fruit->mask_full);
  }
  // result.json last: its presence means the directory is complete.
  write_file_atomic((fs::path(out_dir) / "result.json").string(), result_to_json(r, scene_id) + "\n");
}

PipelineResult read_result_dir(const std::string& dir, std::string* scene_id) {
  const std::string path = (fs::path(dir) / "result.json").string();
  json j = read_json_file(path);
  // Type checked before comparing: a non-string "format" is bad input, not a json::type_error.
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() ||
      j["format"].get<std::string>() != "pushview-result/1")
    throw InputError(path, "not a pushview-result/1 file (\"format\" missing or different)");
  PipelineResult r;
  try {
    if (scene_id) *scene_id = j.value("scene", "");
    const std::string st = j.at("status").get<std::string>();
    if (st == "ok") r.status = Status::Ok;
    else if (st == "no_fruit") r.status = Status::NoFruit;
    else if (st == "not_occluded") r.status = Status::NotOccluded;
    else if (st == "no_branch") r.status = Status::NoBranch;
    else throw InputError(path, "unknown status \"" + st + "\"");
    if (j.contains("no_branch_reason")) {
      const json& jr = j["no_branch_reason"];
      bool known = false;
      for (NoBranchReason nr : {NoBranchReason::None, NoBranchReason::NoLines, NoBranchReason::NoneInFront,
                                NoBranchReason::OccluderWithoutDepth, NoBranchReason::FruitWithoutDepth})
        if (jr.is_string() && jr.get<std::string>() == to_string(nr)) r.no_branch_reason = nr, known = true;
      if (!known) throw InputError(path, "unknown no_branch_reason " + jr.dump());
    }
    if (j.contains("fruit") && !j["fruit"].is_null()) {
      const json& jf = j["fruit"];
      FruitEstimate f;
      const auto type = parse_fruit_type(jf.value("type", ""));
      if (!type) throw InputError(path, "fruit.type must be \"apple\", \"lemon\" or \"orange\"");
      f.type = *type;
      f.center_px = get2(jf, "center_px", path);
      f.center_m = get3(jf, "center_m", path);
      f.size_m = get2(jf, "size_m", path);
      f.occlusion_ratio = jf.value("occlusion_ratio", 0.0);
      f.occluded = jf.value("occluded", false);
      f.view_gradient = get2(jf, "view_gradient", path);
      for (auto [key, mat] : {std::pair{"mask_visible", &f.mask_visible}, std::pair{"mask_full", &f.mask_full}}) {
        if (!jf.contains(key) || !jf[key].is_string()) continue;
        *mat = read_image_file(resolve_in_scene(dir, jf[key].get<std::string>(), path));
        if (mat->channels() != 1) cv::extractChannel(*mat, *mat, 0);
        if (mat->depth() != CV_8U) mat->convertTo(*mat, CV_8U);
      }
      f.frustum = make_view_frustum(f.center_m, f.size_m, 1.0);
      r.fruit = f;
    }
    for (const auto& jl : j.value("lines", json::array())) {
      Segment3D s;
      s.p0_m = get3(jl, "p0_m", path);
      s.p1_m = get3(jl, "p1_m", path);
      s.near_view = jl.value("near_view", false);
      r.lines.push_back(s);
    }
    for (const auto& jl : j.value("lines_2d", json::array())) {
      Segment2D s;
      s.p0_px = get2(jl, "p0_px", path);
      s.p1_px = get2(jl, "p1_px", path);
      r.lines_2d.push_back(s);
    }
    if (j.contains("push") && !j["push"].is_null()) {
      const json& jp = j["push"];
      PushAction p;
      p.line_index = get_int(jp, "line_index", -1, path);
      p.point_m = get3(jp, "point_m", path);
      p.direction = get3(jp, "direction_m", path);
      p.distance_m = jp.value("distance_m", 0.0);
      p.tool_axis = get3(jp, "tool_axis_m", path);
      p.crosses_frustum = jp.value("crosses_frustum", false);
      r.push = p;
    }
    if (j.contains("timings_ms") && j["timings_ms"].is_object())
      for (auto it = j["timings_ms"].begin(); it != j["timings_ms"].end(); ++it)
        if (it->is_number()) r.timings_ms.emplace_back(it.key(), it->get<double>());
  } catch (const json::exception& e) {
    throw InputError(path, std::string("malformed result: ") + e.what());
  }
  return r;
}

}  // namespace pushview
