// Sec. IV-A, after the target choice: the visible fruit M grown over the
// rest of the fruit's own surface in the depth. The colour windows miss a
// bicolour apple's yellow streaks, the shaded rim at dusk and the pixels
// beside a highlight; the depth does not change with the colour. A sphere of
// a plausible fruit radius is fitted to M's depth readings (least squares on
// its centre), and the readings that lie on that sphere's visible surface
// inside its silhouette join M (SurfaceGrowConfig; docs/method.md, "The
// visible fruit grown on its surface").
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/fruit_segmentation.hpp"

namespace pushview {

// The blob with its mask grown (bbox and area updated; the median depth is
// M's, the colour windows' own), or as
// given when no plausible sphere fits. depth_m: CV_32FC1, metres, 0 = no
// reading. Pixels of `others` (other fruit candidates) never join.
FruitBlob grow_on_surface(const FruitBlob& blob, const cv::Mat& depth_m, const Intrinsics& K,
                          const FruitSegmentationConfig& fruit, const std::vector<FruitBlob>& others,
                          const SurfaceGrowConfig& cfg);

}  // namespace pushview
