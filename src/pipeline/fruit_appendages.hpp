// Sec. IV-A, after the target choice: thin appendages cut off the visible
// fruit M. Light-brown bark passes the orange and lemon windows, and a branch
// lying across a fruit stands at the fruit's own depth, so its pixels join M
// as a tail that colour and depth both accept. A morphological opening with a
// disc of a share of the fruit's expected diameter at its depth removes what
// is thinner than that disc; it is kept only when the fruit's body survives it
// (docs/method.md, "Thin appendages of the visible fruit").
#pragma once

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/fruit_segmentation.hpp"

namespace pushview {

// The blob with its appendages removed (mask, bbox and area updated; the
// median depth kept), or as given when the opening would keep less than
// cfg.min_kept_share of it (a crescent or a sliver between occluders is all
// thin: then nothing is cut) or cfg.disc_diameters is 0.
FruitBlob prune_appendages(const FruitBlob& blob, const Intrinsics& K, const FruitSegmentationConfig& fruit,
                           const AppendageConfig& cfg);

}  // namespace pushview
