// A window of an annotated scene around its target fruit, itself a scene of
// the contract (docs/format.md, "Crops of a scene"): the setting of a
// harvesting planner whose detector hands the pipeline a small window around
// each fruit of a large frame (an RGB-D camera at 1920 x 1080, a 240 x 240
// window).
#pragma once

#include <vector>

#include "dataset/scene.hpp"

namespace pushview {

// The width x height window centred on the target's projected centre,
// shifted inside the frame where the target lies near its border. The
// camera keeps fx, fy and the depth scale, its principal point moves by the
// window's corner (it may then lie outside the window); the colour, depth
// and fruit masks are cut out; fruits whose whole-fruit mask misses the
// window are dropped and each kept fruit's visible_fraction is recomputed on
// the window. Branches keep their 3D axis; their visible_px is estimated as
// the share of the projected axis inside the window times the frame's count
// (the contract holds no per-branch mask). push_model is dropped (it
// re-renders the whole frame); `source` gains "crop": {"of", "x0", "y0",
// "fruit"}.
// Preconditions: the scene was loaded with its images and has a target
// (InputError naming its scene.json otherwise); 16 <= width, height <= the
// frame's (InputError otherwise).
Scene crop_around_target(const Scene& scene, int width, int height);

// The same window around fruit `index` of scene.fruits, which becomes the
// crop's target (every other fruit not), the id `<scene id>_f<fruit id>`.
// When it is not the scene's target, each branch's occludes_target is
// estimated for it: at least 20 pixels of its hidden part (mask_full
// without mask_visible) under the branch's projected cylinder, the branch
// nearer the camera than the fruit's centre there. Preconditions as above,
// and 0 <= index < fruits.size() (InputError otherwise).
Scene crop_around_fruit(const Scene& scene, size_t index, int width, int height);

// The indices of the fruits worth a crop of their own: at least
// min_visible_px visible pixels (the frame's).
std::vector<size_t> fruits_to_crop(const Scene& scene, int min_visible_px);

}  // namespace pushview
