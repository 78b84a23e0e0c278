// A window of a scene around its target: the crop's camera projects every
// point where the frame's did, shifted by the window's corner; pixels and
// masks are the frame's; fruits outside are dropped and visible fractions
// recomputed; branch counts scale with the share of the axis inside; the
// window stays in the frame; bad sizes and scenes are refused.
#include <algorithm>

#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "core/input_error.hpp"
#include "dataset/scene_crop.hpp"

using namespace pushview;

namespace {

SceneFruit disc_fruit(int id, bool target, const Eigen::Vector3d& c, const Intrinsics& K, double hidden_share) {
  SceneFruit f;
  f.id = id;
  f.type = FruitType::Apple;
  f.target = target;
  f.center_m = c;
  f.radii_m = Eigen::Vector3d::Constant(0.04);
  f.mask_full_file = "fruit_" + std::to_string(id) + "_full.png";
  f.mask_visible_file = "fruit_" + std::to_string(id) + "_visible.png";
  const Eigen::Vector2d uv = project_px(K, c);
  const int r = static_cast<int>(0.04 * K.fx / c.z());
  f.mask_full = cv::Mat::zeros(K.height, K.width, CV_8UC1);
  cv::circle(f.mask_full, cv::Point(int(uv.x()), int(uv.y())), r, 255, cv::FILLED);
  f.mask_visible = f.mask_full.clone();
  const int hidden_rows = std::clamp(int(uv.y() - r + 2 * r * hidden_share), 0, K.height);
  f.mask_visible(cv::Rect(0, 0, K.width, hidden_rows)).setTo(0);
  f.visible_fraction = double(cv::countNonZero(f.mask_visible)) / cv::countNonZero(f.mask_full);
  return f;
}

// A 640 x 480 frame: the target at pixel (400, 200), a fruit far to the
// left, one beside the target; a branch across the target, one far away.
Scene frame() {
  Scene s;
  s.id = "tree_01";
  s.dir = "/data/tree_01";
  s.camera = Intrinsics{640, 480, 600.0, 600.0, 319.5, 239.5, 0.001};
  const Intrinsics& K = s.camera;
  s.bgr.create(K.height, K.width, CV_8UC3);
  cv::randu(s.bgr, cv::Scalar::all(0), cv::Scalar::all(255));
  s.depth_raw.create(K.height, K.width, CV_16UC1);
  cv::randu(s.depth_raw, cv::Scalar(300), cv::Scalar(2000));
  s.fruits.push_back(disc_fruit(1, true, backproject(K, 400, 200, 0.8), K, 0.3));
  s.fruits.push_back(disc_fruit(2, false, backproject(K, 60, 400, 0.9), K, 0.0));
  s.fruits.push_back(disc_fruit(3, false, backproject(K, 440, 200, 0.85), K, 0.0));
  SceneBranch across;
  across.id = 1;
  across.p0_m = backproject(K, 380, 200, 0.7);
  across.p1_m = backproject(K, 420, 200, 0.7);
  across.radius_m = 0.01;
  across.visible_px = 400;
  across.occludes_target = true;
  SceneBranch away = across;
  away.id = 2;
  away.p0_m = backproject(K, 20, 20, 1.0);
  away.p1_m = backproject(K, 100, 30, 1.0);
  away.occludes_target = false;
  SceneBranch half = across;  // from the target's centre to far right: half of it in a 120-px window
  half.id = 3;
  half.p0_m = backproject(K, 400, 210, 0.7);
  half.p1_m = backproject(K, 520, 210, 0.7);
  half.occludes_target = false;
  s.branches = {across, away, half};
  s.push_model = nlohmann::json{{"version", 1}};
  s.source = nlohmann::json{{"generator", "test"}};
  return s;
}

}  // namespace

TEST_CASE("crop: the window's camera projects every point where the frame's did, shifted", "[crop]") {
  const Scene s = frame();
  const Scene c = crop_around_target(s, 120, 100);
  CHECK(c.camera.width == 120);
  CHECK(c.camera.height == 100);
  CHECK(c.camera.fx == s.camera.fx);
  CHECK(c.camera.depth_scale_m == s.camera.depth_scale_m);
  const int x0 = int(std::lround(s.camera.cx - c.camera.cx)), y0 = int(std::lround(s.camera.cy - c.camera.cy));
  // The target's centre is the window's centre, within half a pixel.
  const Eigen::Vector2d t = project_px(c.camera, c.target()->center_m);
  CHECK(std::abs(t.x() - 59.5) <= 0.5);
  CHECK(std::abs(t.y() - 49.5) <= 0.5);
  cv::RNG rng(7);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p(rng.uniform(-0.5, 0.5), rng.uniform(-0.4, 0.4), rng.uniform(0.3, 2.0));
    const Eigen::Vector2d d = project_px(s.camera, p) - project_px(c.camera, p);
    CHECK(d.x() == Approx(x0).margin(1e-9));
    CHECK(d.y() == Approx(y0).margin(1e-9));
  }
  // Pixels are the frame's.
  CHECK(cv::countNonZero(c.depth_raw != s.depth_raw(cv::Rect(x0, y0, 120, 100))) == 0);
  CHECK(c.bgr.at<cv::Vec3b>(10, 20) == s.bgr.at<cv::Vec3b>(y0 + 10, x0 + 20));
}

TEST_CASE("crop: fruits outside go, fractions are the window's, branches scale by their share inside", "[crop]") {
  const Scene s = frame();
  const Scene c = crop_around_target(s, 120, 100);
  REQUIRE(c.fruits.size() == 2);  // the fruit at (60, 400) is not in the window
  CHECK(c.fruits[0].id == 1);
  CHECK(c.fruits[0].target);
  CHECK(c.fruits[1].id == 3);
  // Fruit 3 (radius 28 px at x = 440) is cut by the window's right side at x = 460.
  const double full3 = cv::countNonZero(c.fruits[1].mask_full);
  CHECK(full3 > 0);
  CHECK(full3 < cv::countNonZero(s.fruits[2].mask_full));
  CHECK(c.fruits[1].visible_fraction == Approx(1.0));
  CHECK(c.fruits[0].visible_fraction ==
        Approx(double(cv::countNonZero(c.fruits[0].mask_visible)) / cv::countNonZero(c.fruits[0].mask_full)));
  REQUIRE(c.branches.size() == 3);
  CHECK(c.branches[0].visible_px == 400);  // wholly inside
  CHECK(c.branches[0].occludes_target);
  CHECK(c.branches[1].visible_px == 0);    // wholly outside
  CHECK(c.branches[2].visible_px == Approx(200).margin(10));  // x 400..520 against a window to x = 460
  CHECK_FALSE(c.push_model);
  REQUIRE(c.source);
  CHECK((*c.source)["generator"] == "test");
  CHECK((*c.source)["crop"]["of"] == "tree_01");
}

TEST_CASE("crop: a target near the border gives a window inside the frame", "[crop]") {
  Scene s = frame();
  s.fruits[0] = disc_fruit(1, true, backproject(s.camera, 630, 5, 0.8), s.camera, 0.0);
  const Scene c = crop_around_target(s, 120, 100);
  CHECK(s.camera.cx - c.camera.cx == Approx(520));  // 640 - 120
  CHECK(s.camera.cy - c.camera.cy == Approx(0));
  CHECK(c.bgr.size() == cv::Size(120, 100));
  // The whole frame is a window too: nothing moves.
  const Scene f = frame();
  const Scene whole = crop_around_target(f, 640, 480);
  CHECK(whole.camera.cx == f.camera.cx);
  CHECK(cv::countNonZero(whole.depth_raw != f.depth_raw) == 0);
}

TEST_CASE("crop: a window larger than the frame, a tiny one, no target or no images are refused", "[crop]") {
  const Scene s = frame();
  auto message = [](const Scene& sc, int w, int h) {
    try {
      crop_around_target(sc, w, h);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message(s, 641, 100).find("does not fit the 640x480 frame") != std::string::npos);
  CHECK(message(s, 100, 481).find("does not fit") != std::string::npos);
  CHECK(message(s, 8, 8).find("does not fit") != std::string::npos);
  CHECK(message(s, 100, 100).find("/data/tree_01/scene.json") == std::string::npos);  // no error at all
  Scene no_target = s;
  no_target.fruits[0].target = false;
  CHECK(message(no_target, 100, 100).find("/data/tree_01/scene.json: no target fruit") != std::string::npos);
  Scene no_images = s;
  no_images.bgr.release();
  CHECK(message(no_images, 100, 100).find("not loaded") != std::string::npos);
  Scene no_mask = s;  // a neighbour's mask missing: refused, not an OpenCV assertion
  no_mask.fruits[2].mask_visible.release();
  CHECK(message(no_mask, 100, 100).find("not loaded") != std::string::npos);
}

TEST_CASE("crop around each fruit: that fruit is the target, occluding branches estimated for it", "[crop]") {
  Scene s = frame();
  // Fruit 4 at (300, 330), z 0.9, its upper half hidden; three branches at
  // z 0.7 or 1.2 across its upper (hidden) or lower (visible) half.
  s.fruits.push_back(disc_fruit(4, false, backproject(s.camera, 300, 330, 0.9), s.camera, 0.5));
  auto branch = [&](int id, double v, double z) {
    SceneBranch b;
    b.id = id;
    b.p0_m = backproject(s.camera, 250, v, z);
    b.p1_m = backproject(s.camera, 350, v, z);
    b.radius_m = 0.01;
    b.visible_px = 300;
    b.occludes_target = false;
    return b;
  };
  s.branches = {branch(1, 318, 0.7), branch(2, 318, 1.2), branch(3, 345, 0.7), frame().branches[0]};
  const Scene c = crop_around_fruit(s, 3, 120, 100);
  CHECK(c.id == "tree_01_f4");
  REQUIRE(c.target());
  CHECK(c.target()->id == 4);
  int targets = 0;
  for (const auto& f : c.fruits) targets += f.target ? 1 : 0;
  CHECK(targets == 1);
  const Eigen::Vector2d t = project_px(c.camera, c.target()->center_m);
  CHECK(std::abs(t.x() - 59.5) <= 0.5);
  REQUIRE(c.branches.size() == 4);
  CHECK(c.branches[0].occludes_target);        // in front, over the hidden half
  CHECK_FALSE(c.branches[1].occludes_target);  // behind the fruit
  CHECK_FALSE(c.branches[2].occludes_target);  // over the visible half
  CHECK_FALSE(c.branches[3].occludes_target);  // the scene target's occluder, far from fruit 4
  CHECK((*c.source)["crop"]["fruit"] == 4);
  CHECK((*c.source)["crop"]["occludes_target"] == "estimated");
  // Around the scene's own target the flags are the scene's, the id its own.
  const Scene own = crop_around_fruit(s, 0, 120, 100);
  CHECK(own.id == "tree_01_f1");
  CHECK(crop_around_target(s, 120, 100).id == "tree_01");
  CHECK_FALSE(own.source->at("crop").contains("occludes_target"));
  CHECK_THROWS_AS(crop_around_fruit(s, 9, 120, 100), InputError);
}

TEST_CASE("crop: the fruits worth a window of their own", "[crop]") {
  Scene s = frame();
  const int visible1 = cv::countNonZero(s.fruits[0].mask_visible);
  CHECK(fruits_to_crop(s, 1) == std::vector<size_t>{0, 1, 2});
  s.fruits[1].mask_visible.setTo(0);
  CHECK(fruits_to_crop(s, 1) == std::vector<size_t>{0, 2});
  CHECK(fruits_to_crop(s, visible1 + 1000000).empty());
}
