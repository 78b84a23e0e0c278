// Scene synthesis (see synth.hpp).
#include "sim/synth.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dataset/atomic_write.hpp"
#include "core/input_error.hpp"
#include "dataset/scene_io.hpp"
#include "sim/depth_noise.hpp"
#include "sim/ground_truth.hpp"
#include "sim/lighting.hpp"
#include "sim/rng.hpp"
#include "sim/scene_renderer.hpp"
#include "sim/sensor.hpp"

namespace pushview::sim {

SceneModel choose_model(const SynthParams& p, SynthInfo* info) {
  validate_params(p);
  const Band band = level_band(p.level);
  SceneRenderer& r = thread_renderer(p.camera.width, p.camera.height);
  Rng rng(Rng::mix(p.seed, 0xBA9D));
  const double want = rng.uniform(band.lo + 0.03, band.hi - 0.03);
  double cover = 1.0 - want;
  SceneModel best;
  double best_err = 1e9, best_vf = 0;
  int a = 0;
  for (; a < kMaxAttempts; ++a) {
    SceneModel m = model_from_json(model_to_json(build_model(p, a, cover)));  // as stored
    const double vf = target_visible_fraction(m, r);
    const double err = vf < band.lo ? band.lo - vf : vf > band.hi ? vf - band.hi : 0.0;
    if (err < best_err) best_err = err, best = std::move(m), best_vf = vf;
    if (err == 0.0) break;
    // Too visible: hide more next time; too hidden: less.
    cover = std::clamp(cover + 0.7 * (vf - want), 0.0, 0.9);
  }
  if (info) *info = {std::min(a + 1, kMaxAttempts), best_err == 0.0, best_vf};
  return best;
}

Scene render_scene(const SceneModel& m, const std::string& id) {
  SceneRenderer& r = thread_renderer(m.camera.width, m.camera.height);
  const LightingPreset L = lighting_preset(m.lighting);
  const IdRender all = r.ids(m);
  const GroundTruth gt = ground_truth(m, all, r);
  Scene s;
  s.id = id;
  s.camera = m.camera;
  s.lighting = m.lighting;
  const cv::Mat lit = r.color(m);
  s.bgr = apply_color_sensor(lit, L, m.exposure_jitter, m.sensor_seed, m.exposure_ev, m.cast);
  DepthModel dm = depth_model(m.sensor);
  dm.fatten_px = m.depth_fatten_px;
  dm.mixed_p = m.depth_mixed_share;
  // With dark_holes_own_light the dark holes follow the sensor's own light,
  // not the daylight: an active sensor reads a dim dusk frame or a backlit
  // front as well as a sunlit one (lighting.hpp, active_sensor_light).
  const cv::Mat own = m.dark_holes_own_light ? r.color(m, active_sensor_light(L)) : cv::Mat();
  s.depth_raw = simulate_depth(all.z_m, m.camera, m.sensor_seed, dm, lit, own);
  for (size_t i = 0; i < m.fruits.size(); ++i) {
    const Fruit& f = m.fruits[i];
    SceneFruit sf;
    sf.id = f.id;
    sf.type = parse_fruit_type(f.type).value_or(FruitType::Orange);  // checked by build_model
    sf.target = f.target;
    sf.center_m = f.center;
    sf.radii_m = f.radii;
    sf.rotation = f.rotation;
    sf.mask_full_file = "fruit_" + std::to_string(f.id) + "_full.png";
    sf.mask_visible_file = "fruit_" + std::to_string(f.id) + "_visible.png";
    sf.visible_fraction = gt.visible_fraction[i];
    sf.mask_full = gt.full[i];
    sf.mask_visible = gt.visible[i];
    s.fruits.push_back(sf);
  }
  for (size_t i = 0; i < m.branches.size(); ++i) {
    const BranchSeg& b = m.branches[i];
    SceneBranch sb;
    sb.id = b.id;
    sb.p0_m = b.p0;
    sb.p1_m = b.p1;
    sb.radius_m = b.radius;
    sb.visible_px = gt.branch_visible_px[i];
    sb.occludes_target = gt.occludes_target[i];
    s.branches.push_back(sb);
  }
  s.push_model = model_to_json_value(m);
  return s;
}

Scene synthesize(const SynthParams& p, const std::string& id, SynthInfo* info) {
  return render_scene(choose_model(p, info), id);
}

void write_synth_scene(const Scene& s, const SceneModel& m, const std::string& dir) {
  Scene out = s;  // image headers only: the pixels are shared
  out.source = nlohmann::json{{"generator", kGeneratorName}, {"seed", m.seed}, {"version", kGeneratorVersion},
                              {"fruit", m.fruit_type}, {"level", m.level}, {"attempt", m.attempt}};
  save_scene(out, dir, {cv::IMWRITE_PNG_COMPRESSION, 9});
}

}  // namespace pushview::sim
