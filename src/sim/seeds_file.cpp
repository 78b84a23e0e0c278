// Seeds files of `pushview synth --seeds` (see seeds_file.hpp).
#include "sim/seeds_file.hpp"

#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>

#include "core/input_error.hpp"

namespace pushview::sim {

// Camera presets: the colour stream of a RealSense D435 (640x480) and of an
// Azure Kinect (1920x1080, depth registered to colour).
bool camera_preset(const std::string& name, Intrinsics* K, std::string* sensor) {
  if (name == "d435") {
    *K = Intrinsics{};  // 640x480, fx = fy = 615
    *sensor = "d435";
    return true;
  }
  if (name == "azure_kinect") {
    K->width = 1920;
    K->height = 1080;
    K->fx = K->fy = 917.0;
    K->cx = 955.5;
    K->cy = 548.5;
    *sensor = "azure_kinect";
    return true;
  }
  return false;
}

// "R,G,B" gains.
bool parse_cast(const std::string& text, Eigen::Vector3d* cast) {
  double v[3];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) != 3) return false;
  *cast = Eigen::Vector3d(v[0], v[1], v[2]);
  return true;
}

namespace {

// One "key=value" of a seeds line into p; false when the key or value is bad.
bool apply_seed_key(const std::string& kv, SynthParams* p, std::string* why) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) return *why = "expected key=value, got '" + kv + "'", false;
  const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
  try {
    size_t used = 0;
    if (key == "variety") p->variety = val, used = val.size();
    else if (key == "cluster") p->cluster = std::stoi(val, &used);
    else if (key == "decoys") p->decoys = std::stoi(val, &used);
    else if (key == "ev") p->exposure_ev = std::stod(val, &used);
    else if (key == "fatten") p->depth_fatten_px = std::stod(val, &used);
    else if (key == "mixed") p->depth_mixed_share = std::stod(val, &used);
    else if (key == "holes") {
      if (val != "daylight" && val != "sensor") return *why = "bad value '" + val + "' for holes", false;
      p->dark_holes = val, used = val.size();
    } else if (key == "cast") {
      if (!parse_cast(val, &p->cast)) return *why = "cast must be R,G,B, got '" + val + "'", false;
      used = val.size();
    } else if (key == "camera") {
      if (!camera_preset(val, &p->camera, &p->sensor)) return *why = "unknown camera '" + val + "'", false;
      used = val.size();
    } else {
      return *why = "unknown key '" + key + "'", false;
    }
    if (used != val.size()) return *why = "bad value '" + val + "' for " + key, false;
  } catch (const std::exception&) {
    return *why = "bad value '" + val + "' for " + key, false;
  }
  return true;
}

}  // namespace

std::vector<SeedJob> read_seeds_file(const std::string& file, const SynthParams& base) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot open the seeds file");
  std::vector<SeedJob> jobs;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ls(line);
    SeedJob j;
    j.p = base;
    if (!(ls >> j.id)) continue;
    if (!(ls >> j.p.fruit >> j.p.lighting >> j.p.level >> j.p.seed))
      throw InputError(file, "line " + std::to_string(n) + ": expected 'id fruit lighting level seed [key=value ...]'");
    for (std::string kv, why; ls >> kv;)
      if (!apply_seed_key(kv, &j.p, &why)) throw InputError(file, "line " + std::to_string(n) + ": " + why);
    jobs.push_back(j);
  }
  if (jobs.empty()) throw InputError(file, "no scenes listed");
  return jobs;
}

}  // namespace pushview::sim
