// The wall time of each stage of one pipeline run, into the result's
// timings_ms (docs/format.md, run result): a lap charges the time since the
// last one to a stage.
#pragma once

#include <algorithm>
#include <chrono>

#include "pipeline/result.hpp"

namespace pushview {

class StageClock {
 public:
  explicit StageClock(PipelineResult& r) : r_(r), start_(now()), last_(start_) {}
  // A stage timed twice (the completion, or the target choice, around the
  // lines found during the choice) adds to its first entry.
  void lap(const char* stage) {
    const auto t = now();
    auto it = std::find_if(r_.timings_ms.begin(), r_.timings_ms.end(), [&](const auto& e) { return e.first == stage; });
    if (it == r_.timings_ms.end()) r_.timings_ms.emplace_back(stage, ms(last_, t));
    else it->second += ms(last_, t);
    last_ = t;
  }
  void finish() { r_.timings_ms.emplace_back("total", ms(start_, now())); }

 private:
  using Clock = std::chrono::steady_clock;
  static Clock::time_point now() { return Clock::now(); }
  static double ms(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  }
  PipelineResult& r_;
  Clock::time_point start_, last_;
};

}  // namespace pushview
