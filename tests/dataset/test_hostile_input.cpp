// Hostile input files (docs/format.md, "Bad input"): every reader of
// dataset refuses them with one InputError naming the file, prints nothing
// itself, and never converts an out-of-range number with undefined
// behaviour. The CLI side is tests/dataset/cli_hostile_files.sh.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>

#include <opencv2/imgcodecs.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include "core/input_error.hpp"
#include "dataset/camera_json.hpp"
#include "dataset/config_io.hpp"
#include "dataset/image_read.hpp"
#include "dataset/input_file.hpp"
#include "dataset/json_file.hpp"
#include "dataset/run_io.hpp"
#include "dataset/scene_io.hpp"
#include "support/io_fixture.hpp"

using namespace iotest;
using pushview::InputError;
using nlohmann::json;

namespace {

InputError error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError");
  return InputError("", "");
}

json good_camera() {
  return {{"width", 64}, {"height", 48}, {"fx", 60.0}, {"fy", 60.0}, {"cx", 31.5}, {"cy", 23.5}, {"depth_scale_m", 0.001}};
}

std::string camera_problem(const std::string& key, const json& value) {
  json c = good_camera();
  c[key] = value;
  return error_of([&] { pushview::camera_from_json(c, "cam.json"); }).problem();
}

std::string png_bytes(const cv::Mat& m) {
  std::vector<uchar> buf;
  cv::imencode(".png", m, buf);
  return std::string(buf.begin(), buf.end());
}

// A PNG signature and IHDR announcing w x h, with no pixel data behind it.
std::string png_header(uint32_t w, uint32_t h) {
  std::string b = png_bytes(cv::Mat(2, 2, CV_8UC3, cv::Scalar::all(9)));
  for (int i = 0; i < 4; ++i) {
    b[16 + i] = char((w >> (24 - 8 * i)) & 0xFF);
    b[20 + i] = char((h >> (24 - 8 * i)) & 0xFF);
  }
  return b;
}

// stderr of `f`, captured through a temporary file.
std::string stderr_of(const std::function<void()>& f) {
  std::fflush(stderr);
  const int saved = ::dup(2);
  std::FILE* tmp = std::tmpfile();
  ::dup2(::fileno(tmp), 2);
  try {
    f();
  } catch (...) {
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::rewind(tmp);
  std::string out;
  for (int c; (c = std::fgetc(tmp)) != EOF;) out += char(c);
  std::fclose(tmp);
  return out;
}

}  // namespace

TEST_CASE("JSON text: overflowing numbers, invalid UTF-8 and deep nesting are one clear error") {
  using pushview::parse_json_text;
  CHECK_THAT(error_of([] { parse_json_text("{\"fx\": 1e400}", "a.json"); }).what(),
             Catch::StartsWith("a.json: ") && Catch::Contains("number overflow") && Catch::Contains("double"));
  const InputError utf8 = error_of([] { parse_json_text("{\"lighting\": \"sun\xff\xfe\"}", "b.json"); });
  CHECK_THAT(utf8.problem(), Catch::Contains("UTF-8"));
  for (const char c : std::string(utf8.what())) CHECK((c >= 0x20 && c < 0x7f));  // one printable line
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  CHECK_THAT(error_of([&] { parse_json_text(deep, "c.json"); }).problem(), Catch::Contains("nested deeper"));
  const std::string ok_depth = std::string(pushview::kMaxJsonDepth, '[') + std::string(pushview::kMaxJsonDepth, ']');
  CHECK_NOTHROW(parse_json_text(ok_depth, "d.json"));
  // Brackets inside strings do not count.
  CHECK_NOTHROW(parse_json_text("{\"s\": \"" + std::string(1000, '[') + "\"}", "e.json"));
}

TEST_CASE("input files: only regular files, loops and long names reported, NUL refused") {
  TempDir d;
  const std::string fifo = (d.path / "pipe.json").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(error_of([&] { pushview::read_json_file(fifo); }).problem(), Catch::Contains("FIFO"));
  fs::create_symlink("loop.json", d.path / "loop.json");
  CHECK_THAT(error_of([&] { pushview::read_json_file((d.path / "loop.json").string()); }).problem(),
             Catch::Contains("symlink loop"));
  const std::string long_name = (d.path / (std::string(300, 'a') + ".json")).string();
  CHECK_THAT(error_of([&] { pushview::read_json_file(long_name); }).problem(), Catch::Contains("too long"));
  CHECK_THAT(error_of([&] { pushview::read_json_file(d.str()); }).problem(), Catch::Contains("directory"));
  CHECK_THAT(error_of([&] { pushview::read_json_file(std::string("a.json\0b", 8)); }).problem(),
             Catch::Contains("NUL"));
  CHECK_THAT(error_of([&] { pushview::read_json_file((d.path / "none.json").string()); }).problem(),
             Catch::Equals("file not found"));
}

TEST_CASE("camera: whole-pixel sizes within bounds, plausible focal lengths and principal point") {
  CHECK_NOTHROW(pushview::camera_from_json(good_camera(), "cam.json"));
  CHECK_THAT(camera_problem("width", 640.7), Catch::Contains("not a whole number"));
  CHECK_THAT(camera_problem("width", 1e10), Catch::Contains("outside 16..65535"));
  CHECK_THAT(camera_problem("height", 1), Catch::Contains("outside 16..65535"));
  CHECK_THAT(camera_problem("height", -1e300), Catch::Contains("outside"));
  CHECK_THAT(camera_problem("fx", 1e308), Catch::Contains("implausible"));
  CHECK_THAT(camera_problem("fx", 1e5), Catch::Contains("implausible"));
  CHECK_THAT(camera_problem("fy", 1e-3), Catch::Contains("implausible"));
  CHECK_THAT(camera_problem("cx", 1e9), Catch::Contains("principal point"));
  CHECK_THAT(camera_problem("cy", -5000), Catch::Contains("principal point"));
  // A 240x240 crop at the edge of a 1920x1080 frame (fx 917) keeps that
  // frame's principal point, 700 px outside the crop; a 16x16 crop of it
  // has a focal length 57 times its side.
  json crop = good_camera();
  crop["width"] = crop["height"] = 240, crop["fx"] = crop["fy"] = 917.0, crop["cx"] = -700.5, crop["cy"] = 400.5;
  CHECK_NOTHROW(pushview::camera_from_json(crop, "cam.json"));
  crop["width"] = crop["height"] = 16, crop["cx"] = 959.5 - 1900, crop["cy"] = 539.5 - 1060;
  CHECK_NOTHROW(pushview::camera_from_json(crop, "cam.json"));
  CHECK_THAT(camera_problem("depth_scale_m", 1e6), Catch::Contains("depth_scale_m"));
  json big = good_camera();
  big["width"] = 60000, big["height"] = 60000, big["fx"] = big["fy"] = 50000.0, big["cx"] = big["cy"] = 30000.0;
  CHECK_THAT(error_of([&] { pushview::camera_from_json(big, "cam.json"); }).problem(),
             Catch::Contains("PUSHVIEW_MAX_IMAGE_PIXELS"));
}

TEST_CASE("images: the pixel cap is checked from the header, libpng prints nothing") {
  using pushview::decode_image;
  CHECK_THAT(error_of([] { decode_image(png_header(65535, 65535), "h.png", 1 << 26); }).problem(),
             Catch::Contains("65535x65535") && Catch::Contains("PUSHVIEW_MAX_IMAGE_PIXELS"));
  CHECK_THAT(error_of([] { decode_image(png_header(30000, 30000), "h.png", 1 << 26); }).problem(),
             Catch::Contains("30000x30000"));
  CHECK_THAT(error_of([] { decode_image(png_header(0, 5), "h.png", 1 << 26); }).problem(), Catch::Contains("0x5"));
  CHECK_THAT(error_of([] { decode_image("GIF89a....", "g.gif", 1 << 26); }).problem(), Catch::Contains("not a PNG"));

  // A flipped byte in the IDAT checksum: libpng's "IDAT: CRC error", as one
  // InputError and no stderr line; a flipped data byte likewise.
  const std::string good16 = png_bytes(cv::Mat(16, 16, CV_16UC1, cv::Scalar(800)));
  const size_t idat = good16.find("IDAT");
  const size_t idat_len = (uint8_t(good16[idat - 4]) << 24) | (uint8_t(good16[idat - 3]) << 16) |
                          (uint8_t(good16[idat - 2]) << 8) | uint8_t(good16[idat - 1]);
  for (const size_t at : {idat + 4 + idat_len, idat + 6}) {
    std::string bad = good16;
    bad[at] ^= 0x5A;
    std::string problem;
    const std::string printed = stderr_of([&] {
      problem = error_of([&] { decode_image(bad, "d.png", 1 << 26); }).problem();
    });
    CHECK_THAT(problem, Catch::Contains("corrupt"));
    if (at != idat + 6) CHECK_THAT(problem, Catch::Contains("CRC"));
    CHECK(printed.empty());
  }
  // A truncated file likewise.
  const std::string good = png_bytes(cv::Mat(16, 16, CV_8UC3, cv::Scalar(1, 2, 3)));
  CHECK(stderr_of([&] { decode_image(good.substr(0, good.size() - 30), "t.png", 1 << 26); }).empty());

  // A chunk declaring more bytes than the file holds (the fuzz target's
  // 77-byte file with a PLTE of 1.9 GB, which libpng allocated before
  // finding the file short) is refused before decoding, naming the length.
  std::string huge = good;
  const size_t idat8 = huge.find("IDAT");
  for (int k = 0; k < 4; ++k) huge[idat8 - 4 + k] = char(0x73);  // 0x73737373 = 1936946035 bytes
  CHECK_THAT(error_of([&] { decode_image(huge, "c.png", 1 << 26); }).problem(),
             Catch::Contains("corrupt PNG") && Catch::Contains("1936946035 bytes"));
  // The file ending inside a chunk is the same error; the chunk lengths of a
  // whole file, with bytes after IEND, pass.
  CHECK_THAT(error_of([&] { decode_image(good.substr(0, good.size() - 30), "t.png", 1 << 26); }).problem(),
             Catch::Contains("corrupt PNG"));
  CHECK(decode_image(good + "trailing", "g.png", 1 << 26).size() == cv::Size(16, 16));

  SECTION("the cap comes from PUSHVIEW_MAX_IMAGE_PIXELS") {
    TempDir d;
    const std::string path = (d.path / "rgb.png").string();
    cv::imwrite(path, cv::Mat(20, 20, CV_8UC3, cv::Scalar::all(5)));
    ::setenv("PUSHVIEW_MAX_IMAGE_PIXELS", "100", 1);
    CHECK_THAT(error_of([&] { pushview::read_image_file(path); }).problem(), Catch::Contains("limit of 100 pixels"));
    ::setenv("PUSHVIEW_MAX_IMAGE_PIXELS", "lots", 1);
    CHECK(error_of([&] { pushview::read_image_file(path); }).file() == "PUSHVIEW_MAX_IMAGE_PIXELS");
    ::unsetenv("PUSHVIEW_MAX_IMAGE_PIXELS");
    CHECK(pushview::read_image_file(path).size() == cv::Size(20, 20));
  }
}

TEST_CASE("decoding matches OpenCV's IMREAD_UNCHANGED for every PNG type the formats use") {
  cv::Mat rgb(9, 7, CV_8UC3), rgba(9, 7, CV_8UC4), depth(9, 7, CV_16UC1), rgb16(9, 7, CV_16UC3), grey(9, 7, CV_8UC1);
  for (cv::Mat* m : {&rgb, &rgba, &depth, &rgb16, &grey}) cv::randu(*m, 0, m->depth() == CV_16U ? 65535 : 255);
  for (const cv::Mat* m : {&rgb, &rgba, &depth, &rgb16, &grey}) {
    const std::string bytes = png_bytes(*m);
    const cv::Mat ours = pushview::decode_image(bytes, "x.png", 1 << 20);
    const cv::Mat theirs = cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_UNCHANGED);
    REQUIRE(ours.type() == theirs.type());
    CHECK(cv::norm(ours, theirs, cv::NORM_INF) == 0);
  }
}

TEST_CASE("JPEG: decoded like OpenCV, corrupt data is one error or silently decoded, never a stderr line") {
  cv::Mat rgb(40, 56, CV_8UC3), grey(40, 56, CV_8UC1);
  cv::randu(rgb, 0, 255);
  cv::randu(grey, 0, 255);
  for (const cv::Mat* m : {&rgb, &grey}) {
    std::vector<uchar> buf;
    cv::imencode(".jpg", *m, buf);
    const std::string bytes(buf.begin(), buf.end());
    const cv::Mat ours = pushview::decode_image(bytes, "x.jpg", 1 << 20);
    const cv::Mat theirs = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
    REQUIRE(ours.type() == theirs.type());
    CHECK(cv::norm(ours, theirs, cv::NORM_INF) <= 1);  // libjpeg's IDCT may round differently

    // Extra bytes before a marker make libjpeg warn "Corrupt JPEG data:
    // N extraneous bytes"; a cut file makes it fail or pad. Neither prints.
    std::string junk = bytes;
    const size_t eoi = junk.rfind("\xFF\xD9");
    REQUIRE(eoi != std::string::npos);
    junk.insert(eoi, "\x01\x02\x03");
    cv::Size decoded;
    std::string printed = stderr_of([&] { decoded = pushview::decode_image(junk, "j.jpg", 1 << 20).size(); });
    CHECK(decoded == m->size());
    CHECK(printed.empty());
    for (const size_t cut : {bytes.size() / 2, size_t(200)}) {
      printed = stderr_of([&] {
        try {
          pushview::decode_image(bytes.substr(0, cut), "t.jpg", 1 << 20);
        } catch (const pushview::InputError& e) {
          CHECK(e.file() == "t.jpg");
        }
      });
      CHECK(printed.empty());
    }
  }
}

TEST_CASE("error messages are one line: control characters in a file name are escaped") {
  CHECK(pushview::one_line("a\nb\tc\rd\x01" "e") == "a\\nb\\tc\\rd\\x01e");
  const pushview::InputError e("/tmp/bad\nname.png", "is missing");
  CHECK(std::string(e.what()) == "/tmp/bad\\nname.png: is missing");
  CHECK(e.file() == "/tmp/bad\nname.png");  // the real name stays available
}

TEST_CASE("colour images: RGBA and 16-bit are converted, grey is refused with what to export") {
  const cv::Mat rgba(4, 4, CV_8UC4, cv::Scalar(10, 20, 30, 128));
  const cv::Mat from_rgba = pushview::colour_to_bgr8(rgba, "c.png");
  REQUIRE(from_rgba.type() == CV_8UC3);
  CHECK(from_rgba.at<cv::Vec3b>(0, 0) == cv::Vec3b(10, 20, 30));
  const cv::Mat rgb16(4, 4, CV_16UC3, cv::Scalar(257 * 10, 257 * 20, 65535));
  const cv::Mat from_16 = pushview::colour_to_bgr8(rgb16, "c.png");
  REQUIRE(from_16.type() == CV_8UC3);
  CHECK(from_16.at<cv::Vec3b>(0, 0) == cv::Vec3b(10, 20, 255));
  CHECK_THAT(error_of([] { pushview::colour_to_bgr8(cv::Mat(4, 4, CV_8UC1), "c.png"); }).problem(),
             Catch::Contains("RGB or RGBA") && Catch::Contains("export"));
}

TEST_CASE("scene.json: ids and pixel counts that overflow an int, NUL names and escaping symlinks") {
  TempDir d;
  pushview::save_scene(make_scene(), d.str());
  const fs::path json_path = d.path / "scene.json";
  const json base = read_json(json_path);
  auto problem_with = [&](const std::function<void(json&)>& change) {
    json j = base;
    change(j);
    write_json(json_path, j);
    return error_of([&] { pushview::load_scene(d.str(), true); }).problem();
  };
  CHECK_THAT(problem_with([](json& j) { j["fruits"][0]["id"] = 1e10; }), Catch::Contains("\"id\" must be an integer"));
  CHECK_THAT(problem_with([](json& j) { j["branches"][0]["visible_px"] = 1e10; }),
             Catch::Contains("visible_px") && Catch::Contains("integer"));
  CHECK_THAT(problem_with([](json& j) { j["branches"][0]["id"] = -3e9; }), Catch::Contains("integer"));
  CHECK_THAT(problem_with([](json& j) { j["rgb"] = std::string("rgb.png\0x", 9); }), Catch::Contains("NUL"));
  CHECK_THAT(problem_with([](json& j) { j["camera"]["width"] = 40.5; }), Catch::Contains("whole number"));

  TempDir outside;
  cv::imwrite((outside.path / "mask.png").string(), cv::Mat::zeros(30, 40, CV_8UC1));
  fs::create_symlink(outside.path / "mask.png", d.path / "link.png");
  CHECK_THAT(problem_with([](json& j) { j["fruits"][0]["mask_full"] = "link.png"; }),
             Catch::Contains("resolves outside the scene directory"));
  // A symlink inside the directory is fine.
  fs::create_symlink("fruit_1_full.png", d.path / "inner.png");
  json j = base;
  j["fruits"][0]["mask_full"] = "inner.png";
  write_json(json_path, j);
  CHECK_NOTHROW(pushview::load_scene(d.str(), true));
}

TEST_CASE("scene.json: source, leaves and push_model are kept and written back, push_model on one line") {
  TempDir d;
  pushview::Scene s = make_scene();
  s.source = json{{"generator", "test"}, {"seed", 3}};
  s.leaves = json{{"count", 12}};
  pushview::save_scene(s, d.str());
  const pushview::Scene t = pushview::load_scene(d.str(), false);
  REQUIRE(t.source);
  CHECK(*t.source == *s.source);
  REQUIRE(t.leaves);
  CHECK((*t.leaves)["count"] == 12);
  REQUIRE(t.push_model);
  CHECK(*t.push_model == *s.push_model);
  std::ifstream in(d.path / "scene.json");
  std::string line;
  bool one_line = false;
  while (std::getline(in, line))
    if (line.rfind("  \"push_model\": {", 0) == 0) one_line = line.back() == '}' || line.substr(line.size() - 2) == "},";
  CHECK(one_line);
  // The text is what nlohmann would parse to the same value as the annotation.
  CHECK(read_json(d.path / "scene.json")["source"]["seed"] == 3);
}

TEST_CASE("result.json: out-of-range integers and escaping mask names are refused") {
  TempDir d;
  json r = {{"format", "pushview-result/1"}, {"scene", "s"}, {"status", "no_branch"}, {"fruit", nullptr},
            {"lines", json::array()}, {"push", {{"line_index", 1e30}, {"point_m", {0, 0, 1}}, {"direction_m", {0, 1, 0}},
                                                {"distance_m", 0.05}, {"tool_axis_m", {0, 0, 1}}}}};
  write_json(d.path / "result.json", r);
  CHECK_THAT(error_of([&] { pushview::read_result_dir(d.str()); }).problem(), Catch::Contains("line_index"));
  r["push"] = nullptr;
  r["fruit"] = {{"type", "apple"}, {"center_px", {1, 2}}, {"center_m", {0, 0, 1}}, {"size_m", {0.08, 0.08}},
                {"view_gradient", {0, 1}}, {"mask_full", "../../etc/passwd"}};
  write_json(d.path / "result.json", r);
  CHECK_THAT(error_of([&] { pushview::read_result_dir(d.str()); }).problem(), Catch::Contains("outside"));
}

TEST_CASE("config JSON: integers beyond int and numbers beyond double are refused") {
  CHECK_THAT(error_of([] { pushview::parse_run_config(R"({"hough3d": {"threshold": 99999999999}})", "c.json"); }).problem(),
             Catch::Contains("out of range"));
  CHECK_THAT(error_of([] { pushview::parse_run_config(R"({"hough3d": {"threshold": 18446744073709551615}})", "c.json"); })
                 .problem(),
             Catch::Contains("out of range"));
  CHECK_THAT(error_of([] { pushview::parse_run_config(R"({"roi": {"adaptive_scale": -1e400}})", "c.json"); }).problem(),
             Catch::Contains("number overflow"));
}
