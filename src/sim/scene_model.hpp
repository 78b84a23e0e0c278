// SceneModel: the full object list of one procedural orchard scene (branch
// segments with the segment each hangs on, leaves, fruits, background,
// lighting, sensor seeds), in the camera frame of docs/format.md. It is
// what the generator builds, what the renderer draws, what `push_model`
// stores (as JSON) and what the push simulator moves. No VTK here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "core/camera.hpp"

namespace pushview::sim {

inline constexpr int kGeneratorVersion = 1;
inline constexpr const char* kGeneratorName = "pushview-sim";

struct BranchSeg {
  int id = 0;       // contract branch id (1-based)
  int parent = -1;  // index into SceneModel::branches it hangs on; -1 = tree outside the view
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();  // base end
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();  // free end
  double radius = 0.008;
  Eigen::Vector3d bark_rgb{0.33, 0.27, 0.21};  // linear 0..1 albedo
  double tex_v0 = 0.0;  // texture offset along the chain (continuous bark)
};

struct Leaf {
  int parent = -1;  // branch index it hangs on
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // petiole end
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX(); // unit, base -> tip
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, roughly perpendicular to axis
  double length = 0.07, width = 0.03;
  double fold = 0.2;   // radians, halves folded along the midrib
  double curl = 0.1;   // bend of the midrib along its length
  Eigen::Vector3d rgb{0.2, 0.38, 0.12};
};

struct Fruit {
  int id = 0;  // contract fruit id (1-based)
  std::string type = "orange";
  bool target = false;
  int parent = -1;  // branch index it hangs on
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d radii{0.038, 0.038, 0.036};
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns: the ellipsoid's axes
  Eigen::Vector3d stem_top = Eigen::Vector3d::Zero();      // where the stem meets the twig
  Eigen::Vector3d rgb{0.9, 0.45, 0.05};    // main colour
  Eigen::Vector3d rgb2{0.8, 0.35, 0.04};   // second colour (apple: ground colour / blush)
  uint32_t tex_seed = 1;
};

struct Blob {  // far foliage of the next trees: textured ellipsoids
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d radii{0.5, 0.5, 0.5};
  Eigen::Vector3d rgb{0.15, 0.25, 0.1};
};

// A round thing of fruit colour that is not fruit (a ball, a reference
// sphere): drawn and seen by the depth sensor, never annotated as a fruit.
struct Decoy {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.04;
  Eigen::Vector3d rgb{0.8, 0.1, 0.05};
  double shine = 0.6;  // specular share: a glossy plastic ball reads no depth in its highlight
};

struct Background {
  std::vector<Blob> blobs;
  double ground_y = 1.4;   // ground plane y (camera frame, y down)
  double sky_z = 30.0;     // sky plane distance (no depth reading)
  Eigen::Vector3d ground_rgb{0.32, 0.3, 0.2};
  uint32_t tex_seed = 1;
};

struct SceneModel {
  Intrinsics camera;
  std::string lighting = "sunny";
  std::string fruit_type = "orange";
  std::string level = "mid";
  uint64_t seed = 0;
  int attempt = 0;
  uint32_t sensor_seed = 1;  // colour and depth noise
  uint32_t bark_seed = 1;
  Eigen::Vector3d sun_dir = Eigen::Vector3d::Zero();  // per-scene sun direction; zero = preset's
  double exposure_jitter = 1.0;  // per-scene auto-exposure variation
  double exposure_ev = 0.0;      // requested exposure offset (stops), on top of the preset's
  Eigen::Vector3d cast{1.0, 1.0, 1.0};  // requested colour cast: per-channel gains, R G B
  std::string sensor = "d435";   // depth sensor model: d435 | azure_kinect (depth_noise.hpp)
  double depth_fatten_px = 0;    // stereo foreground fattening (DepthModel::fatten_px); 0: none
  double depth_mixed_share = 0;  // mixed pixels at silhouettes (DepthModel::mixed_p); 0: none
  bool dark_holes_own_light = false;  // dark holes under the sensor's own light, not the daylight
  std::string variety = "";      // fruit colour variety (tree_builder.hpp), informative
  int cluster = 1;               // fruits in the target's cluster (the target included)
  std::vector<BranchSeg> branches;
  std::vector<Leaf> leaves;
  std::vector<Fruit> fruits;
  std::vector<Decoy> decoys;
  Background background;

  int target_index() const;  // -1 when none
};

// The `push_model` object of scene.json (as a JSON value or its text) and
// back. from_json throws std::runtime_error naming the missing or bad key:
// also for an integer that does not fit its field, a camera outside the
// bounds of dataset/camera_json.hpp, or a parent index out of range.
nlohmann::json model_to_json_value(const SceneModel& m);
std::string model_to_json(const SceneModel& m);
SceneModel model_from_json(const nlohmann::json& j);
SceneModel model_from_json(const std::string& json_text);

// Indices of branch `root` and every branch that hangs on it, directly or not.
std::vector<int> branch_subtree(const SceneModel& m, int root);

// Turns branch `root` and all that hangs on it (child branches, leaves,
// fruits) rigidly by the rotation R about `pivot`.
void rotate_subtree(SceneModel& m, int root, const Eigen::Matrix3d& R, const Eigen::Vector3d& pivot);

}  // namespace pushview::sim
