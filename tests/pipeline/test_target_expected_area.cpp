// Target choice, step 4 (docs/method.md, "Target choice"): a candidate's
// size in the score is at least the expected fruit's disc at its depth
// (target.min_expected_area), since the quick ellipse completes a fruit
// segmented only in part (a shaded side, dark skin without depth) to that
// part (docs/method.md, "The expected area in the score").
#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

TEST_CASE("a fruit only partly segmented is not outweighed by its smaller completion", "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  const cv::Vec3b red{40, 30, 185};
  const double z = 1.0;
  // The aimed-at apple (object 0) beside the image centre, its right part
  // in deep shade (below every profile's value floor, as a fruit's far side
  // at dusk, and without depth readings), so that only a part of it is
  // segmented and nothing says a part is hidden; a whole apple
  // (object 1) at the same depth, further out.
  s.ellipsoids.push_back({backproject(K, 350, 240, z), {0.037, 0.037, 0.037}, red});
  s.ellipsoids.push_back({backproject(K, 210, 240, z), {0.037, 0.037, 0.037}, red});
  Rendered r = render(s);
  for (int v = 0; v < r.ids.rows; ++v)
    for (int u = 343; u < r.ids.cols; ++u)
      if (r.ids.at<int>(v, u) == 0) {
        r.frame.bgr.at<cv::Vec3b>(v, u) = cv::Vec3b{8, 6, 12};
        r.frame.depth_m.at<float>(v, u) = 0;  // the sensor misses dark skin
      }
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  cfg.target.branch_weight = 1;  // the area term alone
  // The depth sphere's silhouette would complete the shaded apple's lit
  // cap too (docs/method.md, "The depth sphere's silhouette"); off, so that
  // the expected area alone is tested.
  cfg.sphere_completion.enabled = false;
  const EllipseCompletion ellipse(cfg.ellipse);
  CHECK(chosen_object(run_pipeline(r.frame, cfg, ellipse), r.ids, {0, 1}) == 0);
  // The completed area alone: the whole apple outweighs the hidden one.
  cfg.target.min_expected_area = 0;
  CHECK(chosen_object(run_pipeline(r.frame, cfg, ellipse), r.ids, {0, 1}) == 1);
}
