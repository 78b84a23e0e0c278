// Bootstrap confidence intervals for the summary metrics of docs/format.md:
// how far a benchmark's figure, or the difference between two runs on the
// same scenes, would move on another draw of scenes of the same kind.
// The scenes are resampled with replacement and the summary is recomputed on
// each resample exactly as `summarize` computes it (line recall and
// precision pooled, the rest means over the scenes they apply to); the
// interval is the percentile interval of those summaries (Efron and
// Tibshirani, "An Introduction to the Bootstrap", 1993, ch. 13). A
// difference is paired: A and B are resampled with the same scene draws, so
// the scene-to-scene spread that both runs share cancels.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "metrics/scores.hpp"

namespace pushview {

struct BootstrapConfig {
  int resamples = 2000;  // percentile ends are stable to about 0.005 at 2000
  double level = 0.95;   // two-sided: the (1 - level) / 2 and (1 + level) / 2 quantiles
  uint64_t seed = 1;     // fixed, so that a report is the same every time it is written
};

struct Interval {
  double lo = 0.0, hi = 0.0;
  bool contains(double x) const { return lo <= x && x <= hi; }
};

// Per summary metric (summary_metric_names), the interval of the summary over
// resamples of the scored scenes; a metric is absent when no scene applies
// or fewer than two scenes are scored. Preconditions: resamples >= 1 and
// 0 < level < 1 (std::invalid_argument otherwise).
std::map<std::string, Interval> summary_intervals(const std::vector<SceneScore>& scenes,
                                                  const BootstrapConfig& cfg = {});

// The paired difference B - A of each summary metric over the scenes scored
// in both runs (matched by id): `delta` on all those scenes, `interval` over
// resamples of them. A metric is absent when either side has no value on the
// pairs or fewer than two pairs exist.
struct PairedDelta {
  int pairs = 0;
  double delta = 0.0;
  Interval interval;
  // The interval excludes zero: the runs differ beyond the spread of the scenes.
  bool differs() const { return !interval.contains(0.0); }
};
std::map<std::string, PairedDelta> paired_deltas(const std::vector<SceneScore>& a, const std::vector<SceneScore>& b,
                                                 const BootstrapConfig& cfg = {});

}  // namespace pushview
