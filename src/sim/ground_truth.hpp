// Ground truth of a rendered scene from its ID passes (contract
// `pushview-scene/1`): each fruit's mask_full (the fruit drawn alone) and
// mask_visible (front-most in the full ID pass), visible fractions, each
// branch's visible_px and occludes_target (>= 20 visible px inside the
// target's mask_full).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "sim/scene_model.hpp"
#include "sim/scene_renderer.hpp"

namespace pushview::sim {

struct GroundTruth {
  std::vector<cv::Mat> full, visible;  // per fruit (model order), CV_8UC1 0/255
  std::vector<double> visible_fraction;
  std::vector<int> branch_visible_px;   // per branch (model order)
  std::vector<bool> occludes_target;
};

inline constexpr int kOccludesMinPx = 20;

// Renders the solo fruit passes itself; `all` is the full ID pass of m.
GroundTruth ground_truth(const SceneModel& m, const IdRender& all, SceneRenderer& r);

// The target's visible fraction from the ID passes only (no colour render).
double target_visible_fraction(const SceneModel& m, SceneRenderer& r);

}  // namespace pushview::sim
