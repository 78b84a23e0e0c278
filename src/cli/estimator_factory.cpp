#include "cli/estimator_factory.hpp"

#include "eval/input_error.hpp"
#include "pipeline/ellipse_completion.hpp"
#if PUSHVIEW_WITH_TORCH && __has_include("learn/unet_completion.hpp")
#include "learn/unet_completion.hpp"
#define PUSHVIEW_HAVE_UNET 1
#endif

namespace pushview::cli {

std::shared_ptr<const CompletionEstimator> make_estimator(const RunConfig& cfg) {
  if (cfg.completion == "unet") {
#ifdef PUSHVIEW_HAVE_UNET
    return learn::UNetCompletion::load(cfg.unet_model, 1);
#else
    throw InputError(cfg.unet_model, "this build has no LibTorch: the \"unet\" completion is unavailable");
#endif
  }
  return std::make_shared<EllipseCompletion>(cfg.pipeline.ellipse);
}

}  // namespace pushview::cli
