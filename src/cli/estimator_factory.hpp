// Chooses the completion estimator named by RunConfig::completion:
// "ellipse" (geometric, src/pipeline) or "unet" (Sec. IV-B, src/learn).
#pragma once

#include <memory>

#include "eval/config_io.hpp"
#include "pipeline/completion.hpp"

namespace pushview::cli {

// Throws InputError for "unet" when the weights cannot be loaded or the
// build has no LibTorch.
std::shared_ptr<const CompletionEstimator> make_estimator(const RunConfig& cfg);

}  // namespace pushview::cli
