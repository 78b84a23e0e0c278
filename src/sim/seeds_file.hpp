// Seeds files of `pushview synth --seeds` (benchmarks/scenes/seeds.txt):
// one scene a line, "id fruit lighting level seed [key=value ...]", '#'
// starts a comment. The optional keys: variety, cluster, decoys, ev (stops),
// cast (R,G,B gains), camera (a camera_preset name), fatten (px), mixed
// (a share) and holes (daylight | sensor), as --depth-fattening,
// --depth-mixed and --dark-holes. Also the camera
// presets and the cast syntax shared with the command-line options.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.hpp"
#include "sim/tree_builder.hpp"

namespace pushview::sim {

struct SeedJob {
  std::string id;
  SynthParams p;
};

// Every line of `file` on top of `base`. Throws pushview::InputError naming
// the file and the line for a missing file, a short line or a bad key.
std::vector<SeedJob> read_seeds_file(const std::string& file, const SynthParams& base = {});

// Camera presets: "d435" (RealSense D435 colour, 640x480, fx = fy = 615) and
// "azure_kinect" (1920x1080, fx = fy = 917, ToF depth registered to colour).
// Sets *K and the depth-sensor name; false for an unknown name.
bool camera_preset(const std::string& name, Intrinsics* K, std::string* sensor);

// "R,G,B" colour-cast gains; false unless exactly three numbers.
bool parse_cast(const std::string& text, Eigen::Vector3d* cast);

}  // namespace pushview::sim
