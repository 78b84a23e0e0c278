// SceneRenderer: draws a SceneModel through render::OffscreenWindow (OSMesa,
// no DISPLAY): the lit colour pass (sun with vtkShadowMapPass shadows where
// the preset has them, sky fill, textures) before sensor effects, and the ID
// pass (flat colours, no lighting, no noise) giving per-pixel category and
// object index plus the exact z along the optical axis. One renderer per
// thread: thread_renderer() keeps a thread_local instance per image size.
#pragma once

#include <memory>

#include <opencv2/core.hpp>

#include "sim/lighting.hpp"
#include "sim/scene_model.hpp"

namespace pushview::sim {

struct IdRender {
  cv::Mat cat;  // CV_8UC1 Category (mesh_builder.hpp), 0 = nothing drawn
  cv::Mat idx;  // CV_16UC1 object index within the category (branch id, fruit id)
  cv::Mat z_m;  // CV_32FC1 z in metres along the optical axis, 0 = nothing drawn
};

class SceneRenderer {
 public:
  SceneRenderer(int width, int height);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  cv::Mat color(const SceneModel& m);  // CV_8UC3 BGR, before sensor effects
  // The same under another light (e.g. active_sensor_light of the scene's).
  cv::Mat color(const SceneModel& m, const LightingPreset& L);
  // fruit_only >= 0: only fruit m.fruits[fruit_only] is drawn (its full mask).
  IdRender ids(const SceneModel& m, int fruit_only = -1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// This thread's renderer for the model's image size (created on first use).
SceneRenderer& thread_renderer(int width, int height);

}  // namespace pushview::sim
