// Sec. IV-B to VI-A for one segmented fruit: the ROI (Eq. crop) and what
// stands in front of the fruit in it, the completion (Sec. IV-B, with the
// size guard, the depth sphere's silhouette and free space of
// docs/method.md), the occlusion ratio and view gradient (Sec. V-A), the
// centre and size in 3D (docs/method.md, stage 6) and the view frustum
// (Sec. VI-A).
#pragma once

#include "pipeline/completion.hpp"
#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/pipeline.hpp"

namespace pushview {

// The estimate of `blob`'s whole fruit, completed by `completion`.
FruitEstimate analyse_fruit(const FruitBlob& blob, const Frame& f, const PipelineConfig& cfg,
                            const CompletionEstimator& completion);

}  // namespace pushview
