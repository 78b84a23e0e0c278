// `pushview crop --scenes IN --out OUT --size WxH [--around target|each]`:
// each scene of a dataset cut to a window around its target, or around each
// fruit (src/dataset/scene_crop.hpp), written as a dataset of its own. A
// scene that cannot be read or cut is reported on one line and skipped;
// exit 1 when any was, 2 for an unusable IN or OUT, or a bad --size,
// --around or --min-visible-px (from main).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/input_error.hpp"
#include "dataset/camera_json.hpp"
#include "dataset/scene_crop.hpp"
#include "dataset/scene_io.hpp"

namespace pushview::cli {

namespace {

// "240" (square) or "320x240" (width x height).
void parse_size(const std::string& text, int* width, int* height) {
  size_t used = 0;
  try {
    const size_t x = text.find('x');
    *width = std::stoi(text.substr(0, x), &used);
    if (used != (x == std::string::npos ? text.size() : x)) throw std::invalid_argument(text);
    if (x == std::string::npos) {
      *height = *width;
    } else {
      const std::string h = text.substr(x + 1);
      *height = std::stoi(h, &used);
      if (used != h.size()) throw std::invalid_argument(text);
    }
  } catch (const std::logic_error&) {
    throw InputError("--size", "'" + text + "' is not a size (N for N x N, or WxH, in pixels)");
  }
  if (*width < kMinImageSidePx || *height < kMinImageSidePx)
    throw InputError("--size", "'" + text + "': each side must be at least " + std::to_string(kMinImageSidePx) + " px");
}

}  // namespace

void register_crop(CLI::App& app) {
  struct Opts {
    std::string scenes, out, size = "240", around = "target";
    int min_visible_px = 200;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("crop", "Cut each scene of a dataset to a window around its target (or each fruit)");
  sub->add_option("--scenes", o->scenes, "Dataset (directory of scene directories)")->required();
  sub->add_option("--out", o->out, "Output dataset directory (not the input)")->required();
  sub->add_option("--size", o->size, "Window in pixels: N (N x N) or WxH")->capture_default_str();
  sub->add_option("--around", o->around,
                  "target: one window per scene, around its target; each: one per fruit with at least "
                  "--min-visible-px visible pixels, that fruit the window's target (id <scene>_f<fruit id>)")
      ->capture_default_str();
  sub->add_option("--min-visible-px", o->min_visible_px, "With --around each: the fruits worth a window")
      ->capture_default_str();
  sub->callback([o] {
    int width = 0, height = 0;
    parse_size(o->size, &width, &height);
    if (o->around != "target" && o->around != "each")
      throw InputError("--around", "'" + o->around + "' is neither target nor each");
    if (o->min_visible_px < 1) throw InputError("--min-visible-px", "must be at least 1");
    std::error_code ec;
    if (std::filesystem::exists(o->out, ec) && std::filesystem::equivalent(o->scenes, o->out, ec))
      throw InputError(o->out, "the output is the input dataset; crops would overwrite the scenes");
    const auto dirs = list_scene_dirs(o->scenes);
    const bool each = o->around == "each";
    int written = 0, failed = 0, scenes_cut = 0;
    for (const auto& dir : dirs) {
      try {
        const Scene scene = load_scene(dir, true);
        std::vector<Scene> crops;
        if (each) {
          for (size_t i : fruits_to_crop(scene, o->min_visible_px))
            crops.push_back(crop_around_fruit(scene, i, width, height));
        } else {
          crops.push_back(crop_around_target(scene, width, height));
        }
        for (const Scene& crop : crops) save_scene(crop, (std::filesystem::path(o->out) / crop.id).string());
        written += static_cast<int>(crops.size());
        ++scenes_cut;
      } catch (const InputError& e) {
        std::fprintf(stderr, "crop: skipped: %s\n", e.what());
        ++failed;
      }
    }
    std::printf("crop: %d of %zu scenes cut to %dx%d around %s: %d windows into %s\n", scenes_cut, dirs.size(), width,
                height, each ? "each fruit" : "their target", written, o->out.c_str());
    std::fflush(stdout);
    if (failed > 0) throw CLI::RuntimeError(1);
  });
}

}  // namespace pushview::cli
