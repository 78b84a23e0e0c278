// SceneModel JSON (the `push_model` object) and the rigid subtree rotation
// used by the push simulator.
#include "sim/scene_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "dataset/camera_json.hpp"

namespace pushview::sim {
namespace {
using nlohmann::json;

// Values are stored rounded to 1e-6 (a micrometre): compact, and a model read
// back from JSON is the model that was rendered (synth renders the round trip).
double r6(double v) { return std::round(v * 1e6) / 1e6; }
json v3(const Eigen::Vector3d& v) { return json::array({r6(v.x()), r6(v.y()), r6(v.z())}); }
Eigen::Vector3d to_v3(const json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3)
    throw std::runtime_error(std::string("push_model: missing or bad 3-vector '") + key + "'");
  return {j[key][0].get<double>(), j[key][1].get<double>(), j[key][2].get<double>()};
}
template <class T>
T get(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(std::string("push_model: missing key '") + key + "'");
  const json& v = j[key];
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    // nlohmann converts a float with static_cast: undefined beyond the
    // type's range (a seed of 1e30), so the range is checked first.
    using L = std::numeric_limits<T>;
    const bool fits = v.is_number_unsigned() ? v.get<uint64_t>() <= uint64_t(L::max())
                    : v.is_number_integer()  ? v.get<int64_t>() >= int64_t(L::min()) &&
                                                   (v.get<int64_t>() < 0 || uint64_t(v.get<int64_t>()) <= uint64_t(L::max()))
                    : v.is_number_float()    ? std::floor(v.get<double>()) == v.get<double>() &&
                                                   v.get<double>() >= double(L::min()) && v.get<double>() < double(L::max()) + 1.0
                                             : false;
    if (!fits) throw std::runtime_error(std::string("push_model: '") + key + "' must be an integer in range");
  }
  return v.get<T>();
}
}  // namespace

int SceneModel::target_index() const {
  for (size_t i = 0; i < fruits.size(); ++i)
    if (fruits[i].target) return int(i);
  return -1;
}

std::string model_to_json(const SceneModel& m) { return model_to_json_value(m).dump(); }

json model_to_json_value(const SceneModel& m) {
  json j;
  j["generator"] = kGeneratorName;
  j["version"] = kGeneratorVersion;
  j["seed"] = m.seed;
  j["params"] = {{"fruit", m.fruit_type}, {"lighting", m.lighting}, {"level", m.level},
                 {"attempt", m.attempt}};
  j["camera"] = {{"width", m.camera.width}, {"height", m.camera.height}, {"fx", m.camera.fx},
                 {"fy", m.camera.fy}, {"cx", m.camera.cx}, {"cy", m.camera.cy},
                 {"depth_scale_m", m.camera.depth_scale_m}};
  j["sensor_seed"] = m.sensor_seed;
  j["bark_seed"] = m.bark_seed;
  j["sun_dir"] = v3(m.sun_dir);
  j["exposure_jitter"] = r6(m.exposure_jitter);
  // Keys added after version 1 was first written: optional on reading.
  j["exposure_ev"] = r6(m.exposure_ev);
  j["cast"] = v3(m.cast);
  j["sensor"] = m.sensor;
  // Written only when set, so that scenes made without it keep their files.
  if (m.depth_fatten_px > 0) j["depth_fatten_px"] = r6(m.depth_fatten_px);
  if (m.depth_mixed_share > 0) j["depth_mixed_share"] = r6(m.depth_mixed_share);
  if (m.dark_holes_own_light) j["dark_holes"] = "sensor";
  j["variety"] = m.variety;
  j["cluster"] = m.cluster;
  json dc = json::array();
  for (const auto& d : m.decoys)
    dc.push_back({{"center", v3(d.center)}, {"radius", r6(d.radius)}, {"rgb", v3(d.rgb)}, {"shine", r6(d.shine)}});
  j["decoys"] = dc;
  json br = json::array();
  for (const auto& b : m.branches)
    br.push_back({{"id", b.id}, {"parent", b.parent}, {"p0", v3(b.p0)}, {"p1", v3(b.p1)},
                  {"radius", r6(b.radius)}, {"rgb", v3(b.bark_rgb)}, {"tex_v0", r6(b.tex_v0)}});
  j["branches"] = br;
  json lv = json::array();
  for (const auto& l : m.leaves)
    lv.push_back({{"parent", l.parent}, {"base", v3(l.base)}, {"axis", v3(l.axis)},
                  {"normal", v3(l.normal)}, {"length", r6(l.length)}, {"width", r6(l.width)},
                  {"fold", r6(l.fold)}, {"curl", r6(l.curl)}, {"rgb", v3(l.rgb)}});
  j["leaves"] = lv;
  json fr = json::array();
  for (const auto& f : m.fruits) {
    json rot = json::array();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) rot.push_back(r6(f.rotation(r, c)));
    fr.push_back({{"id", f.id}, {"type", f.type}, {"target", f.target}, {"parent", f.parent},
                  {"center", v3(f.center)}, {"radii", v3(f.radii)}, {"rotation", rot},
                  {"stem_top", v3(f.stem_top)}, {"rgb", v3(f.rgb)}, {"rgb2", v3(f.rgb2)},
                  {"tex_seed", f.tex_seed}});
  }
  j["fruits"] = fr;
  json bl = json::array();
  for (const auto& b : m.background.blobs)
    bl.push_back({{"center", v3(b.center)}, {"radii", v3(b.radii)}, {"rgb", v3(b.rgb)}});
  j["background"] = {{"blobs", bl}, {"ground_y", r6(m.background.ground_y)},
                     {"sky_z", m.background.sky_z}, {"ground_rgb", v3(m.background.ground_rgb)},
                     {"tex_seed", m.background.tex_seed}};
  return j;
}

SceneModel model_from_json(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("push_model: not JSON: ") + e.what());
  }
  return model_from_json(j);
}

namespace {

SceneModel read_model(const json& j) {
  if (!j.is_object() || get<std::string>(j, "generator") != kGeneratorName)
    throw std::runtime_error("push_model: not written by pushview-sim");
  if (get<int>(j, "version") != kGeneratorVersion)
    throw std::runtime_error("push_model: unsupported version " + std::to_string(get<int>(j, "version")));
  SceneModel m;
  m.seed = get<uint64_t>(j, "seed");
  const json& p = j.at("params");
  m.fruit_type = get<std::string>(p, "fruit");
  m.lighting = get<std::string>(p, "lighting");
  m.level = get<std::string>(p, "level");
  m.attempt = get<int>(p, "attempt");
  try {  // the scene camera's rules: the renderer opens a window of this size
    m.camera = camera_from_json(j.at("camera"), "push_model");
  } catch (const InputError& e) {
    throw std::runtime_error("push_model: " + e.problem());
  }
  m.sensor_seed = get<uint32_t>(j, "sensor_seed");
  m.bark_seed = get<uint32_t>(j, "bark_seed");
  m.sun_dir = to_v3(j, "sun_dir");
  m.exposure_jitter = get<double>(j, "exposure_jitter");
  m.exposure_ev = j.value("exposure_ev", 0.0);
  if (j.contains("cast")) m.cast = to_v3(j, "cast");
  m.sensor = j.value("sensor", std::string("d435"));
  m.depth_fatten_px = j.value("depth_fatten_px", 0.0);
  m.depth_mixed_share = j.value("depth_mixed_share", 0.0);
  m.dark_holes_own_light = j.value("dark_holes", std::string("daylight")) == "sensor";
  m.variety = j.value("variety", std::string());
  m.cluster = j.value("cluster", 1);
  if (j.contains("decoys"))
    for (const auto& d : j.at("decoys"))
      m.decoys.push_back({to_v3(d, "center"), get<double>(d, "radius"), to_v3(d, "rgb"), get<double>(d, "shine")});
  for (const auto& b : j.at("branches")) {
    BranchSeg s;
    s.id = get<int>(b, "id");
    s.parent = get<int>(b, "parent");
    s.p0 = to_v3(b, "p0");
    s.p1 = to_v3(b, "p1");
    s.radius = get<double>(b, "radius");
    s.bark_rgb = to_v3(b, "rgb");
    s.tex_v0 = get<double>(b, "tex_v0");
    m.branches.push_back(s);
  }
  for (const auto& l : j.at("leaves")) {
    Leaf f;
    f.parent = get<int>(l, "parent");
    f.base = to_v3(l, "base");
    f.axis = to_v3(l, "axis");
    f.normal = to_v3(l, "normal");
    f.length = get<double>(l, "length");
    f.width = get<double>(l, "width");
    f.fold = get<double>(l, "fold");
    f.curl = get<double>(l, "curl");
    f.rgb = to_v3(l, "rgb");
    m.leaves.push_back(f);
  }
  for (const auto& f : j.at("fruits")) {
    Fruit o;
    o.id = get<int>(f, "id");
    o.type = get<std::string>(f, "type");
    o.target = get<bool>(f, "target");
    o.parent = get<int>(f, "parent");
    o.center = to_v3(f, "center");
    o.radii = to_v3(f, "radii");
    const json& r = f.at("rotation");
    if (!r.is_array() || r.size() != 9) throw std::runtime_error("push_model: bad fruit rotation");
    for (int i = 0; i < 9; ++i) o.rotation(i / 3, i % 3) = r[i].get<double>();
    o.stem_top = to_v3(f, "stem_top");
    o.rgb = to_v3(f, "rgb");
    o.rgb2 = to_v3(f, "rgb2");
    o.tex_seed = get<uint32_t>(f, "tex_seed");
    m.fruits.push_back(o);
  }
  const json& bg = j.at("background");
  for (const auto& b : bg.at("blobs")) m.background.blobs.push_back({to_v3(b, "center"), to_v3(b, "radii"), to_v3(b, "rgb")});
  m.background.ground_y = get<double>(bg, "ground_y");
  m.background.sky_z = get<double>(bg, "sky_z");
  m.background.ground_rgb = to_v3(bg, "ground_rgb");
  m.background.tex_seed = get<uint32_t>(bg, "tex_seed");
  const int nb = int(m.branches.size());
  for (const auto& b : m.branches)
    if (b.parent < -1 || b.parent >= nb) throw std::runtime_error("push_model: branch parent out of range");
  for (const auto& l : m.leaves)
    if (l.parent < -1 || l.parent >= nb) throw std::runtime_error("push_model: leaf parent out of range");
  for (const auto& f : m.fruits)
    if (f.parent < -1 || f.parent >= nb) throw std::runtime_error("push_model: fruit parent out of range");
  return m;
}

}  // namespace

// Every malformed model, a missing key or a value of the wrong type included,
// comes out as one std::runtime_error naming what is wrong (callers turn it
// into an InputError on the scene file).
SceneModel model_from_json(const json& j) {
  try {
    return read_model(j);
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("push_model: ") + e.what());
  }
}

std::vector<int> branch_subtree(const SceneModel& m, int root) {
  std::vector<int> out;
  if (root < 0 || root >= int(m.branches.size())) return out;
  std::vector<char> in(m.branches.size(), 0);
  in[root] = 1;
  // Parents may come after children in the list: iterate to a fixed point.
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = 0; i < m.branches.size(); ++i) {
      const int p = m.branches[i].parent;
      if (!in[i] && p >= 0 && in[p]) in[i] = 1, changed = true;
    }
  }
  for (size_t i = 0; i < in.size(); ++i)
    if (in[i]) out.push_back(int(i));
  return out;
}

void rotate_subtree(SceneModel& m, int root, const Eigen::Matrix3d& R, const Eigen::Vector3d& pivot) {
  const auto sub = branch_subtree(m, root);
  std::vector<char> in(m.branches.size(), 0);
  for (int i : sub) in[i] = 1;
  auto turn = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return pivot + R * (p - pivot); };
  for (int i : sub) {
    m.branches[i].p0 = turn(m.branches[i].p0);
    m.branches[i].p1 = turn(m.branches[i].p1);
  }
  for (auto& l : m.leaves)
    if (l.parent >= 0 && in[l.parent]) {
      l.base = turn(l.base);
      l.axis = R * l.axis;
      l.normal = R * l.normal;
    }
  for (auto& f : m.fruits)
    if (f.parent >= 0 && in[f.parent]) {
      f.center = turn(f.center);
      f.stem_top = turn(f.stem_top);
      f.rotation = R * f.rotation;
    }
}

}  // namespace pushview::sim
