// `pushview synth`: writes procedural annotated scenes (src/sim/synth.hpp).
// Without --seeds, scene i uses seed S+i and cycles through the fruits, the
// lightings and the levels that were not fixed; ids are <fruit>_<lighting>_NN.
// With --seeds FILE, each line "id fruit lighting level seed [key=value ...]"
// makes one scene (benchmarks/scenes/seeds.txt; '#' starts a comment); the
// optional keys are variety, cluster, decoys, ev, cast (R,G,B), camera
// (d435 | azure_kinect), fatten, mixed and holes, as the options of the same
// names (--depth-fattening, --depth-mixed, --dark-holes).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/fruit_type.hpp"
#include "core/input_error.hpp"
#include "sim/contact_sheet.hpp"
#include "sim/lighting.hpp"
#include "sim/seeds_file.hpp"
#include "sim/synth.hpp"

namespace pushview::cli {

void register_synth(CLI::App& app) {
  auto* sub = app.add_subcommand("synth", "Render procedural annotated orchard scenes (pushview-scene/1)");
  struct Opts {
    std::string out, fruit, lighting, level, seeds, sheet, camera = "d435", cast;
    int count = 1;
    uint64_t seed = 1;
    Intrinsics K;
    sim::SynthParams base;  // variety, cluster, decoys, exposure, depth range
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("--out", o->out, "dataset directory to write scenes into")->required();
  sub->add_option("--count", o->count, "number of scenes")->check(CLI::PositiveNumber);
  sub->add_option("--seed", o->seed, "seed of the first scene (scene i uses seed+i)");
  sub->add_option("--fruit", o->fruit, "apple | lemon | orange (default: cycle)");
  sub->add_option("--lighting", o->lighting,
                  "sunny | overcast | shade | dusk | backlit, or the stress presets dusk_dim | backlit_hard "
                  "(default: cycle the first five)");
  sub->add_option("--level", o->level, "occlusion level high | mid | low (default: cycle)");
  sub->add_option("--seeds", o->seeds, "file of 'id fruit lighting level seed' lines (overrides the above)");
  sub->add_option("--sheet", o->sheet, "also write a contact sheet (one row per lighting) of the scenes made");
  sub->add_option("--variety", o->base.variety,
                  "fruit colour: apple red | bicolour | green | yellow, citrus ripe | unripe; auto draws one");
  sub->add_option("--cluster", o->base.cluster, "fruits in the target's touching cluster, 1-5 (default: drawn)");
  sub->add_option("--decoys", o->base.decoys, "fruit-coloured balls that are not fruit, 0-3 (default: drawn)");
  sub->add_option("--exposure", o->base.exposure_ev, "exposure offset in stops (EV), e.g. -1.5 .. 1.5");
  sub->add_option("--cast", o->cast, "colour cast: per-channel gains R,G,B, e.g. 1.2,1,0.85");
  sub->add_option("--depth-fattening", o->base.depth_fatten_px,
                  "stereo foreground fattening of the depth, px at 615 px focal (0: none, the default)");
  sub->add_option("--depth-mixed", o->base.depth_mixed_share,
                  "share of the silhouette pixels kept that read between both sides, 0-1 (time-of-flight "
                  "flying pixels; 0: none, the default)");
  sub->add_option("--dark-holes", o->base.dark_holes,
                  "what the depth's holes on dark surfaces follow: daylight (the lit scene, the default and the "
                  "committed scenes) | sensor (the depth sensor's own light: a dusk frame reads as a sunlit one)");
  sub->add_option("--min-z", o->base.min_z_m, "nearest target depth in m (0.4)");
  sub->add_option("--max-z", o->base.max_z_m, "farthest target depth in m (1.5)");
  auto* cam = sub->add_option("--camera", o->camera,
                              "camera preset: d435 (640x480, fx 615) | azure_kinect (1920x1080, fx 917, ToF depth)");
  auto* w = sub->add_option("--width", o->K.width, "image width (D435 colour: 640)");
  auto* h = sub->add_option("--height", o->K.height, "image height (480)");
  auto* fx = sub->add_option("--fx", o->K.fx, "focal length in px (615)");
  auto* fy = sub->add_option("--fy", o->K.fy, "focal length in px (615)");
  auto* cx = sub->add_option("--cx", o->K.cx, "principal point (319.5)");
  auto* cy = sub->add_option("--cy", o->K.cy, "principal point (239.5)");
  for (auto* opt : {w, h, fx, fy, cx, cy}) opt->excludes(cam);
  sub->callback([o] {
    if (!sim::camera_preset(o->camera, &o->base.camera, &o->base.sensor))
      throw InputError("--camera", "unknown camera '" + o->camera + "' (expected d435 or azure_kinect)");
    if (o->camera == "d435") o->base.camera = o->K;  // the D435 preset with any explicit size or intrinsics
    if (!o->base.camera.valid())
      throw InputError("--width/--height/--fx/--fy", "camera must have positive size and focal lengths");
    if (!o->cast.empty() && !sim::parse_cast(o->cast, &o->base.cast))
      throw InputError("--cast", "expected three gains R,G,B, got '" + o->cast + "'");
    std::vector<sim::SeedJob> jobs;
    if (!o->seeds.empty()) {
      jobs = sim::read_seeds_file(o->seeds, o->base);
    } else {
      static const char* fruits[] = {"apple", "lemon", "orange"};
      static const char* levels[] = {"high", "mid", "low"};
      const auto& lights = sim::lighting_names();
      std::map<std::string, int> counter;
      for (int i = 0; i < o->count; ++i) {
        sim::SeedJob j;
        j.p = o->base;
        j.p.seed = o->seed + uint64_t(i);
        j.p.fruit = o->fruit.empty() ? fruits[i % 3] : o->fruit;
        j.p.lighting = o->lighting.empty() ? lights[(i / 3) % 5] : o->lighting;
        j.p.level = o->level.empty() ? levels[(i / 15) % 3] : o->level;
        char buf[16];
        std::snprintf(buf, sizeof buf, "%02d", ++counter[j.p.fruit + "_" + j.p.lighting]);
        j.id = j.p.fruit + "_" + j.p.lighting + "_" + buf;
        jobs.push_back(j);
      }
    }
    for (const auto& j : jobs) {  // validate every name before rendering anything
      try {
        if (!parse_fruit_type(j.p.fruit))
          throw std::invalid_argument("unknown fruit '" + j.p.fruit + "'");
        sim::validate_params(j.p);
      } catch (const std::invalid_argument& e) {
        throw InputError(o->seeds.empty() ? "synth options" : o->seeds, (o->seeds.empty() ? "" : j.id + ": ") + std::string(e.what()));
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    int outside = 0;
    for (size_t i = 0; i < jobs.size(); ++i) {
      sim::SynthInfo info;
      const sim::SceneModel m = sim::choose_model(jobs[i].p, &info);
      const Scene s = sim::render_scene(m, jobs[i].id);
      sim::write_synth_scene(s, m, o->out + "/" + jobs[i].id);
      if (!info.in_band) ++outside;
      std::fprintf(stderr, "synth: %zu/%zu %s visible %.2f (%s, %d attempt%s; %s, cluster %d, %zu decoy%s)%s\n",
                   i + 1, jobs.size(), jobs[i].id.c_str(), info.visible_fraction, jobs[i].p.level.c_str(),
                   info.attempts, info.attempts == 1 ? "" : "s", m.variety.c_str(), m.cluster, m.decoys.size(),
                   m.decoys.size() == 1 ? "" : "s", info.in_band ? "" : " OUTSIDE BAND");
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "synth: %zu scenes in %.1f s (%.2f scenes/s), %d outside their band\n", jobs.size(),
                 secs, jobs.size() / secs, outside);
    if (!o->sheet.empty()) {
      std::vector<std::string> dirs;
      for (const auto& j : jobs) dirs.push_back(o->out + "/" + j.id);
      sim::write_contact_sheet(dirs, o->sheet);
      std::fprintf(stderr, "synth: contact sheet %s\n", o->sheet.c_str());
    }
  });
}

}  // namespace pushview::cli
