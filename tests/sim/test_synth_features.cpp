// The generator's orchard features: clusters of touching fruit, decoys that
// are drawn but never annotated, fruit depth range, colour varieties, the
// Azure-Kinect-like depth (field of view, ToF noise), sensor holes on dark
// surfaces (under the sensor's own light) and glints, exposure and colour
// cast, and the seeds-file keys.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>

#include "core/input_error.hpp"
#include "sim/depth_noise.hpp"
#include "sim/lighting.hpp"
#include "sim/mesh_builder.hpp"
#include "sim/scene_renderer.hpp"
#include "sim/seeds_file.hpp"
#include "sim/sensor.hpp"
#include "sim/synth.hpp"
#include "sim/tree_builder.hpp"

using namespace pushview;
using namespace pushview::sim;

TEST_CASE("a cluster of n fruits: every neighbour touches another cluster fruit") {
  for (int n = 2; n <= 5; ++n) {
    SynthParams p;
    p.fruit = "apple";
    p.cluster = n;
    p.decoys = 0;
    p.seed = 40 + uint64_t(n);
    const SceneModel m = build_model(p, 0, 0.3);
    REQUIRE(m.cluster == n);
    for (int i = 1; i < n; ++i) {
      double nearest = 1e9;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const double gap = (m.fruits[i].center - m.fruits[j].center).norm() -
                           m.fruits[i].radii.mean() - m.fruits[j].radii.mean();
        nearest = std::min(nearest, gap);
      }
      CHECK(nearest < 0.003);    // touching: at most 3 mm apart ...
      CHECK(nearest > -0.008);   // ... and not inside one another
    }
  }
}

TEST_CASE("decoys are drawn and seen by the depth sensor but are not fruits") {
  SynthParams p;
  p.fruit = "orange";
  p.cluster = 1;
  p.decoys = 2;
  p.seed = 77;
  const SceneModel m = build_model(p, 0, 0.3);
  REQUIRE(m.decoys.size() == 2);
  SceneRenderer& r = thread_renderer(m.camera.width, m.camera.height);
  const IdRender id = r.ids(m);
  CHECK(cv::countNonZero(id.cat == kDecoy) > 50);
  const Scene s = render_scene(m, "decoy_test");
  CHECK(s.fruits.size() == m.fruits.size());  // the decoys are not annotated
  const cv::Mat on_decoy = (id.cat == kDecoy) & (s.depth_raw > 0);
  CHECK(cv::countNonZero(on_decoy) > 0);
}

TEST_CASE("the target lies in the requested depth range, 0.4-1.5 m by default") {
  double zmin = 9, zmax = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    SynthParams p;
    p.seed = seed;
    p.cluster = 1;
    p.decoys = 0;
    const SceneModel m = build_model(p, 0, 0.3);
    zmin = std::min(zmin, m.fruits[0].center.z());
    zmax = std::max(zmax, m.fruits[0].center.z());
  }
  CHECK(zmin >= 0.4);
  CHECK(zmax <= 1.5);
  CHECK(zmax - zmin > 0.6);  // the range is used, not a corner of it
}

TEST_CASE("apple varieties: green and yellow cultivars, not only red") {
  auto rgb_of = [](const std::string& variety) {
    SynthParams p;
    p.fruit = "apple";
    p.variety = variety;
    p.cluster = 1;
    p.decoys = 0;
    return build_model(p, 0, 0.3).fruits[0].rgb;
  };
  const Eigen::Vector3d red = rgb_of("red"), green = rgb_of("green"), yellow = rgb_of("yellow");
  CHECK(red.x() > 3 * red.y());
  CHECK(green.y() > green.x());
  CHECK(yellow.x() > 0.6);
  CHECK(yellow.y() > 0.6);
  SynthParams bad;
  bad.fruit = "apple";
  bad.variety = "purple";
  CHECK_THROWS_AS(validate_params(bad), std::invalid_argument);
  bad.variety = "unripe";  // a citrus variety
  CHECK_THROWS_AS(validate_params(bad), std::invalid_argument);
  bad.fruit = "lemon";
  CHECK_NOTHROW(validate_params(bad));
  bad.cluster = 6;
  CHECK_THROWS_AS(validate_params(bad), std::invalid_argument);
}

TEST_CASE("Azure Kinect depth: no reading outside its field of view, ToF noise growing with depth") {
  Intrinsics K;
  std::string sensor;
  REQUIRE(camera_preset("azure_kinect", &K, &sensor));
  CHECK(K.width == 1920);
  CHECK(K.height == 1080);
  CHECK(K.fx == Approx(917));
  const DepthModel dm = depth_model(sensor);
  CHECK(depth_sigma_m(1.5, dm) > 1.5 * depth_sigma_m(0.6, dm));
  cv::Mat z(K.height, K.width, CV_32F, cv::Scalar(1.2f));
  const cv::Mat d = simulate_depth(z, K, 5, dm);
  CHECK(d.at<uint16_t>(540, 10) == 0);     // left strip: outside the 75 degree width
  CHECK(d.at<uint16_t>(5, 250) == 0);      // corner: the hexagonal cut
  CHECK(d.at<uint16_t>(540, 960) == Approx(1200).margin(15));
  const double valid = double(cv::countNonZero(d)) / double(d.total());
  CHECK(valid > 0.6);
  CHECK(valid < 0.9);
  CHECK_THROWS_AS(depth_model("kinect2"), std::invalid_argument);
}

TEST_CASE("depth holes on very dark surfaces and on glints, clumped, none on mid-grey") {
  Intrinsics K;
  cv::Mat z(480, 640, CV_32F, cv::Scalar(0.8f));
  cv::Mat lit(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  lit(cv::Rect(0, 0, 200, 480)).setTo(cv::Scalar(4, 4, 4));        // black surface
  lit(cv::Rect(440, 0, 200, 480)).setTo(cv::Scalar(255, 255, 255));  // a glint
  const cv::Mat d = simulate_depth(z, K, 9, DepthModel{}, lit);
  const double dark = 1.0 - cv::countNonZero(d(cv::Rect(20, 20, 160, 440))) / (160.0 * 440.0);
  const double grey = 1.0 - cv::countNonZero(d(cv::Rect(240, 20, 160, 440))) / (160.0 * 440.0);
  const double glint = 1.0 - cv::countNonZero(d(cv::Rect(460, 20, 160, 440))) / (160.0 * 440.0);
  CHECK(dark > 0.3);
  CHECK(glint > 0.5);
  CHECK(grey < 0.01);
}

TEST_CASE("dark holes follow the sensor's own light: a dim frame of a mid-grey surface reads, glints still drop") {
  Intrinsics K;
  cv::Mat z(480, 640, CV_32F, cv::Scalar(0.8f));
  cv::Mat dim(480, 640, CV_8UC3, cv::Scalar(6, 6, 6));               // dusk: everything dark in daylight
  dim(cv::Rect(440, 0, 200, 480)).setTo(cv::Scalar(255, 255, 255));   // but a glint
  cv::Mat own(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));          // mid-grey under the projector
  own(cv::Rect(0, 0, 200, 480)).setTo(cv::Scalar(4, 4, 4));           // a black surface stays black
  const cv::Mat d = simulate_depth(z, K, 9, DepthModel{}, dim, own);
  auto holes = [&](const cv::Mat& depth, cv::Rect r) { return 1.0 - cv::countNonZero(depth(r)) / double(r.area()); };
  CHECK(holes(d, cv::Rect(20, 20, 160, 440)) > 0.3);    // black under the sensor's light
  CHECK(holes(d, cv::Rect(240, 20, 160, 440)) < 0.01);  // grey: dim daylight drops nothing
  CHECK(holes(d, cv::Rect(460, 20, 160, 440)) > 0.5);   // the daylight's glint
  // Without the sensor's render the daylight decides, as before.
  CHECK(holes(simulate_depth(z, K, 9, DepthModel{}, dim), cv::Rect(240, 20, 160, 440)) > 0.3);
}

TEST_CASE("dark holes under the sensor's own light: the same tree at dusk has as many holes as in sunlight") {
  SynthParams p;
  p.fruit = "apple";
  p.lighting = "sunny";
  p.seed = 1187;
  p.dark_holes = "sensor";
  SceneModel m = build_model(p, 0, 0.3);
  REQUIRE(m.dark_holes_own_light);
  REQUIRE(model_from_json(model_to_json(m)).dark_holes_own_light);  // the push simulator re-renders it so
  auto holes = [](const Scene& s) { return 1.0 - cv::countNonZero(s.depth_raw) / double(s.depth_raw.total()); };
  const Scene sunny = render_scene(m, "sunny");
  m.lighting = "dusk_dim";  // the same geometry in the last light after sunset
  const Scene dusk = render_scene(m, "dusk");
  CHECK(cv::mean(dusk.bgr)[1] < 0.8 * cv::mean(sunny.bgr)[1]);
  CHECK(holes(dusk) == Approx(holes(sunny)).margin(0.01));
  // With the daylight's (the default, as the committed scenes were made),
  // the dusk frame's dark surfaces drop readings.
  m.dark_holes_own_light = false;
  CHECK(holes(render_scene(m, "dusk")) > holes(sunny) + 0.02);
  SynthParams bad = p;
  bad.dark_holes = "moonlight";
  CHECK_THROWS_AS(validate_params(bad), std::invalid_argument);
}

TEST_CASE("exposure in stops and a colour cast change the colour image as asked") {
  const LightingPreset L = lighting_preset("overcast");
  const cv::Mat grey(120, 160, CV_8UC3, cv::Scalar(60, 60, 60));
  const cv::Scalar m0 = cv::mean(apply_color_sensor(grey, L, 1.0, 3));
  const cv::Scalar up = cv::mean(apply_color_sensor(grey, L, 1.0, 3, 1.0));
  const cv::Scalar down = cv::mean(apply_color_sensor(grey, L, 1.0, 3, -1.5));
  CHECK(up[1] > 1.4 * m0[1]);
  CHECK(down[1] < 0.6 * m0[1]);
  const cv::Scalar cast = cv::mean(apply_color_sensor(grey, L, 1.0, 3, 0.0, Eigen::Vector3d(1.2, 1.0, 0.8)));
  CHECK(cast[2] / cast[0] > 1.2 * m0[2] / m0[0]);  // BGR: red over blue up
}

TEST_CASE("seeds file: optional keys, and one-line errors naming the file and the line") {
  const std::string dir = (std::filesystem::temp_directory_path() / "pv_seeds_test").string();
  std::filesystem::create_directories(dir);
  const std::string good = dir + "/good.txt", bad = dir + "/bad.txt", badval = dir + "/badval.txt";
  std::ofstream(good) << "# comment\na apple dusk_dim mid 5 variety=green cluster=3 decoys=1 ev=-0.5 cast=1.1,1,0.9\n"
                         "b lemon sunny low 6 camera=azure_kinect holes=sensor\n";
  std::ofstream(bad) << "a apple sunny mid 5 colour=green\n";
  std::ofstream(badval) << "a apple sunny mid 5 cast=1,2\n";
  const std::string badholes = dir + "/badholes.txt";
  std::ofstream(badholes) << "a apple sunny mid 5 holes=moonlight\n";
  const auto jobs = read_seeds_file(good);
  REQUIRE(jobs.size() == 2);
  CHECK(jobs[0].p.variety == "green");
  CHECK(jobs[0].p.cluster == 3);
  CHECK(jobs[0].p.decoys == 1);
  CHECK(jobs[0].p.exposure_ev == Approx(-0.5));
  CHECK(jobs[0].p.cast.x() == Approx(1.1));
  CHECK(jobs[1].p.camera.width == 1920);
  CHECK(jobs[1].p.sensor == "azure_kinect");
  CHECK(jobs[0].p.dark_holes == "daylight");
  CHECK(jobs[1].p.dark_holes == "sensor");
  try {
    read_seeds_file(bad);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("bad.txt") != std::string::npos);
    CHECK(std::string(e.what()).find("line 1") != std::string::npos);
    CHECK(std::string(e.what()).find("colour") != std::string::npos);
  }
  CHECK_THROWS_AS(read_seeds_file(badval), InputError);
  CHECK_THROWS_AS(read_seeds_file(badholes), InputError);
  CHECK_THROWS_AS(read_seeds_file(dir + "/missing.txt"), InputError);
  std::filesystem::remove_all(dir);
}
