// Bad input to `pushview run`: each case throws an
// InputError that names the offending file; good input round-trips.
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dataset/config_io.hpp"
#include "core/input_error.hpp"
#include "dataset/run_io.hpp"
#include "pipeline/ellipse_completion.hpp"
#include "support/raycast.hpp"

using namespace pushview;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("pushview_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

json camera_json() {
  return {{"width", 64}, {"height", 48}, {"fx", 60.0}, {"fy", 60.0}, {"cx", 31.5}, {"cy", 23.5}, {"depth_scale_m", 0.001}};
}

// A small valid scene: rgb 64x48, depth 16-bit with readings.
void make_scene(const fs::path& dir, json scene = json()) {
  fs::create_directories(dir);
  cv::imwrite((dir / "rgb.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 90, 60)));
  cv::imwrite((dir / "depth.png").string(), cv::Mat(48, 64, CV_16UC1, cv::Scalar(800)));
  if (scene.is_null()) scene = {{"format", "pushview-scene/1"}, {"camera", camera_json()}, {"rgb", "rgb.png"}, {"depth", "depth.png"}};
  write_text(dir / "scene.json", scene.dump());
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a valid scene loads as a frame in metres", "[run_io]") {
  TempDir t;
  make_scene(t.path / "s");
  const Frame f = load_scene_frame((t.path / "s").string());
  CHECK(f.bgr.size() == cv::Size(64, 48));
  CHECK(f.depth_m.at<float>(10, 10) == Approx(0.8f));
  CHECK(f.K.fx == 60.0);
}

TEST_CASE("bad scene inputs give an error naming the file", "[run_io]") {
  TempDir t;
  const fs::path s = t.path / "s";
  SECTION("missing PNG") {
    make_scene(s);
    fs::remove(s / "depth.png");
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("depth.png") && Catch::Contains("not found"));
  }
  SECTION("corrupt PNG") {
    make_scene(s);
    write_text(s / "rgb.png", "this is not a png");
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("rgb.png") && Catch::Contains("corrupt"));
  }
  SECTION("rgb and depth of different sizes") {
    make_scene(s);
    cv::imwrite((s / "depth.png").string(), cv::Mat(24, 32, CV_16UC1, cv::Scalar(800)));
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("depth.png") && Catch::Contains("32x24"));
  }
  SECTION("depth that is not 16-bit") {
    make_scene(s);
    cv::imwrite((s / "depth.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(80)));
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("depth.png") && Catch::Contains("16-bit"));
  }
  SECTION("camera with a missing key") {
    json cam = camera_json();
    cam.erase("cy");
    make_scene(s, {{"camera", cam}});
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("scene.json") && Catch::Contains("\"cy\""));
  }
  SECTION("camera with a non-positive focal length") {
    json cam = camera_json();
    cam["fx"] = 0.0;
    make_scene(s, {{"camera", cam}});
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("scene.json") && Catch::Contains("focal length"));
  }
  SECTION("depth that is all zero") {
    make_scene(s);
    cv::imwrite((s / "depth.png").string(), cv::Mat(48, 64, CV_16UC1, cv::Scalar(0)));
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("depth.png") && Catch::Contains("all zero"));
  }
  SECTION("scene.json that is not valid JSON") {
    make_scene(s);
    write_text(s / "scene.json", "{\"camera\": {");
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("scene.json") && Catch::Contains("not valid JSON"));
  }
  SECTION("an image path outside the scene directory") {
    make_scene(s, {{"camera", camera_json()}, {"rgb", "../rgb.png"}});
    cv::imwrite((t.path / "rgb.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("scene.json") && Catch::Contains("resolves outside the scene directory"));
  }
  SECTION("a mask path outside the scene directory") {
    make_scene(s, {{"camera", camera_json()},
                   {"fruits", json::array({{{"id", 1}, {"mask_full", "/etc/passwd"}}})}});
    const std::string e = error_of([&] { load_scene_frame(s.string()); });
    CHECK_THAT(e, Catch::Contains("mask_full") && Catch::Contains("resolves outside the scene directory"));
  }
}

TEST_CASE("raw frames: camera JSON and image checks", "[run_io]") {
  TempDir t;
  make_scene(t.path);
  write_text(t.path / "camera.json", camera_json().dump());
  const Frame f = load_raw_frame((t.path / "rgb.png").string(), (t.path / "depth.png").string(),
                                 (t.path / "camera.json").string());
  CHECK(f.depth_m.type() == CV_32FC1);
  write_text(t.path / "bad.json", "{\"width\": 64}");
  CHECK_THAT(error_of([&] {
               load_raw_frame((t.path / "rgb.png").string(), (t.path / "depth.png").string(), (t.path / "bad.json").string());
             }),
             Catch::Contains("bad.json"));
}

TEST_CASE("config JSON: overrides, unknown keys and wrong types", "[config]") {
  const RunConfig c = parse_run_config(R"({"fruit_type": "lemon", "completion": "ellipse",
                                          "hough2d": {"rho_th_px": 15}, "push": {"robot_base_m": [0, 0.5, 0]}})", "c.json");
  REQUIRE(c.pipeline.fruit_type.has_value());
  CHECK(*c.pipeline.fruit_type == FruitType::Lemon);
  CHECK(c.pipeline.hough2d.rho_th_px == 15);
  CHECK(c.pipeline.hough2d.theta_th_rad == Approx(M_PI / 6));  // untouched default
  CHECK(c.pipeline.push.robot_base_m.y() == 0.5);
  CHECK_THROWS_WITH(parse_run_config(R"({"hough2d": {"rho": 1}})", "c.json"), Catch::Contains("unknown key \"hough2d.rho\""));
  CHECK_THROWS_WITH(parse_run_config(R"({"roi": {"d_roi_px": "big"}})", "c.json"), Catch::Contains("must be an integer"));
  CHECK_THROWS_WITH(parse_run_config(R"({"fruit_type": "pear"})", "c.json"), Catch::Contains("fruit_type"));
  CHECK_THROWS_WITH(parse_run_config("{", "c.json"), Catch::Contains("c.json") && Catch::Contains("not valid JSON"));
  // The line estimator and its stage keys.
  CHECK(parse_run_config("{}", "c.json").lines == "hough3d");
  const RunConfig r = parse_run_config(R"({"lines": "ransac", "ransac": {"voxel_m": 0.01}})", "c.json");
  CHECK(r.lines == "ransac");
  CHECK(r.pipeline.ransac.voxel_m == 0.01);
  CHECK_THROWS_WITH(parse_run_config(R"({"lines": "lsd"})", "c.json"),
                    Catch::Contains("c.json") && Catch::Contains("\"lines\" must be"));
  CHECK_THROWS_WITH(parse_run_config(R"({"colour_constancy": {"enabled": 1}})", "c.json"),
                    Catch::Contains("true or false"));
  // Every field written comes back unchanged.
  const RunConfig back = parse_run_config(run_config_to_json(c), "round-trip");
  CHECK(run_config_to_json(back) == run_config_to_json(c));
}

TEST_CASE("a result directory round-trips through result.json", "[run_io]") {
  test::RayScene s;
  s.background_z = 1.5;
  s.ellipsoids.push_back({{0.02, -0.01, 0.62}, {0.038, 0.038, 0.036}, {20, 130, 240}});
  s.cylinders.push_back({{-0.25, 0.0, 0.55}, {0.25, 0.0, 0.55}, 0.012, {62, 78, 96}});
  const auto r = test::render(s);
  PipelineConfig cfg;
  const PipelineResult res = run_pipeline(r.frame, cfg, EllipseCompletion());
  REQUIRE(res.status == Status::Ok);
  TempDir t;
  write_result_dir(res, "analytic", t.path.string());
  std::string id;
  const PipelineResult back = read_result_dir(t.path.string(), &id);
  CHECK(id == "analytic");
  CHECK(back.status == Status::Ok);
  REQUIRE(back.fruit.has_value());
  CHECK(cv::countNonZero(back.fruit->mask_full != res.fruit->mask_full) == 0);
  CHECK((back.fruit->center_m - res.fruit->center_m).norm() < 1e-5);
  REQUIRE(back.lines.size() == res.lines.size());
  REQUIRE(back.push.has_value());
  CHECK((back.push->point_m - res.push->point_m).norm() < 1e-5);
  // The contract's keys are all there.
  std::ifstream in(t.path / "result.json");
  const json j = json::parse(in);
  for (const char* k : {"format", "scene", "status", "fruit", "lines", "push", "timings_ms"}) CHECK(j.contains(k));
  for (const char* k : {"type", "center_px", "center_m", "size_m", "mask_visible", "mask_full", "occlusion_ratio",
                        "occluded", "view_gradient"})
    CHECK(j["fruit"].contains(k));
  for (const char* k : {"line_index", "point_m", "direction_m", "distance_m", "tool_axis_m"}) CHECK(j["push"].contains(k));
  CHECK(j["timings_ms"].contains("total"));
  CHECK(fs::exists(t.path / "est_full.png"));
}

TEST_CASE("no_branch_reason is written with status no_branch only, read back, and an unknown one is refused",
          "[run_io]") {
  PipelineResult r;
  r.status = Status::NoBranch;
  r.no_branch_reason = NoBranchReason::OccluderWithoutDepth;
  TempDir t;
  write_result_dir(r, "nb", t.path.string());
  json j = json::parse(std::ifstream(t.path / "result.json"));
  CHECK(j["no_branch_reason"] == "occluder_without_depth");
  CHECK(read_result_dir(t.path.string(), nullptr).no_branch_reason == NoBranchReason::OccluderWithoutDepth);
  for (NoBranchReason nr : {NoBranchReason::NoLines, NoBranchReason::NoneInFront, NoBranchReason::FruitWithoutDepth}) {
    r.no_branch_reason = nr;
    write_result_dir(r, "nb", t.path.string());
    CHECK(read_result_dir(t.path.string(), nullptr).no_branch_reason == nr);
  }
  r.status = Status::NotOccluded;
  write_result_dir(r, "nb", t.path.string());
  CHECK_FALSE(json::parse(std::ifstream(t.path / "result.json")).contains("no_branch_reason"));
  j["no_branch_reason"] = "sky";
  write_text(t.path / "result.json", j.dump());
  const std::string e = error_of([&] { read_result_dir(t.path.string(), nullptr); });
  CHECK(e.find("result.json") != std::string::npos);
  CHECK(e.find("no_branch_reason") != std::string::npos);
}
