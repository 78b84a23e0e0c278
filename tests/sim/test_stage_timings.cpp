// The per-stage times of a pipeline result (PipelineResult::timings_ms, the
// report's "Time per stage"): each stage appears once, however often it ran
// (the target choice analyses the best-ranked fruit and finds its lines
// before the target is known), and the stages add up to no more than the
// total. Run on the first committed scenes, in auto mode, where frames with
// several candidate fruits take that path.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "dataset/run_io.hpp"
#include "dataset/scene_io.hpp"
#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"

using namespace pushview;

TEST_CASE("every stage is timed once and the stages add up to at most the total", "[pipeline][timings]") {
  std::vector<std::string> dirs = list_scene_dirs(PUSHVIEW_SCENES_DIR);
  std::sort(dirs.begin(), dirs.end());
  REQUIRE(dirs.size() >= 8);
  const PipelineConfig cfg;
  const EllipseCompletion ellipse;
  int with_lines = 0;
  for (size_t i = 0; i < 8; ++i) {
    const Frame f = load_scene_frame(dirs[i]);
    const PipelineResult r = run_pipeline(f, cfg, ellipse);
    CAPTURE(dirs[i]);
    std::set<std::string> names;
    double stages = 0, total = -1;
    for (const auto& [name, ms] : r.timings_ms) {
      CHECK(names.insert(name).second);  // no stage twice
      CHECK(ms >= 0);
      if (name == "total") total = ms;
      else stages += ms;
    }
    REQUIRE(total >= 0);
    CHECK(stages <= total + 1e-6);
    if (names.count("branch_segmentation")) {
      ++with_lines;
      CHECK(names.count("completion_view_gradient") == 1);
      CHECK(names.count("target_choice") == 1);
    }
  }
  CHECK(with_lines > 0);
}
