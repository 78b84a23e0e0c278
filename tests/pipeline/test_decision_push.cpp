// Algorithm 2 and Sec. VI-B: the line decision picks the candidate most
// perpendicular to O_f; both cases of the push-point rule.
#include <catch2/catch.hpp>

#include "pipeline/line_decision.hpp"
#include "pipeline/push_action.hpp"
#include "pipeline/view_frustum.hpp"

#include <opencv2/imgproc.hpp>

using namespace pushview;

namespace {

ViewFrustum frustum_ahead() {
  return make_view_frustum(Eigen::Vector3d(0, 0, 0.6), Eigen::Vector2d(0.08, 0.08), 1.0);
}

}  // namespace

TEST_CASE("the line decision picks the near-view line most perpendicular to O_f", "[decision]") {
  Intrinsics K;
  const ViewFrustum V = frustum_ahead();
  const Eigen::Vector2d o_f(0, 1);  // occluded part below the centre
  std::vector<Segment3D> lines;
  // 0: through the frustum, 30 degrees off horizontal.
  lines.push_back({{-0.1, 0.01 - 0.0577, 0.5}, {0.1, 0.01 + 0.0577, 0.5}, false});
  // 1: through the frustum, horizontal: the most perpendicular to O_f = (0, 1).
  lines.push_back({{-0.1, 0.01, 0.52}, {0.1, 0.01, 0.52}, false});
  // 2: horizontal too but behind the fruit: excluded.
  lines.push_back({{-0.1, 0.0, 0.75}, {0.1, 0.0, 0.75}, false});
  // 3: horizontal, far from the frustum: excluded.
  lines.push_back({{-0.1, 0.4, 0.5}, {0.1, 0.4, 0.5}, false});
  const int best = decide_push_line(lines, V, o_f, K, LineDecisionConfig{});
  CHECK(best == 1);
  CHECK(lines[0].near_view);
  CHECK(lines[1].near_view);
  CHECK_FALSE(lines[2].near_view);
  CHECK_FALSE(lines[3].near_view);
  // gamma = |alpha - pi/2|: 0 for the horizontal line, 30 degrees for the other.
  CHECK(perpendicularity_gap(lines[1], o_f, K) == Approx(0.0).margin(1e-6));
  CHECK(perpendicularity_gap(lines[0], o_f, K) == Approx(M_PI / 6).margin(0.02));
}

TEST_CASE("push point: a line crossing the frustum is pushed where it meets the surface nearer the robot", "[push]") {
  Intrinsics K;
  const ViewFrustum V = frustum_ahead();
  const Segment3D line{{-0.1, 0.0, 0.5}, {0.1, 0.0, 0.5}, true};
  PushConfig cfg;
  cfg.robot_base_m = {0.4, 0.0, 0.0};  // robot to the right
  const PushAction p = plan_push(line, 0, V, {0, 1}, 0.07, K, cfg);
  CHECK(p.crosses_frustum);
  // The cone's half-width at z = 0.5 is 0.04 * 0.5 / 0.6.
  CHECK(p.point_m.x() == Approx(0.04 * 0.5 / 0.6).margin(1e-3));
  CHECK(p.point_m.y() == Approx(0.0).margin(1e-6));
  CHECK(distance_to_frustum(V, p.point_m) < 1e-3);
  cfg.robot_base_m = {-0.4, 0.0, 0.0};  // robot to the left: the other crossing
  CHECK(plan_push(line, 0, V, {0, 1}, 0.07, K, cfg).point_m.x() == Approx(-0.04 * 0.5 / 0.6).margin(1e-3));
}

TEST_CASE("push point: a line missing the frustum is pushed at its point nearest the frustum", "[push]") {
  Intrinsics K;
  const ViewFrustum V = frustum_ahead();
  const Segment3D line{{-0.1, 0.06, 0.5}, {0.1, 0.06, 0.5}, true};  // 6 cm below the axis
  const PushAction p = plan_push(line, 0, V, {0, 1}, 0.07, K, PushConfig{});
  CHECK_FALSE(p.crosses_frustum);
  CHECK(p.point_m.x() == Approx(0.0).margin(0.003));
  CHECK(p.point_m.y() == Approx(0.06).margin(1e-9));
}

TEST_CASE("push direction, length and tool axis", "[push]") {
  Intrinsics K;
  const Eigen::Vector3d d = push_direction({0.6, -0.8}, K);
  CHECK(d.norm() == Approx(1.0));
  CHECK(d.z() == Approx(0.0));
  CHECK(d.x() == Approx(0.6).margin(1e-6));
  // Tool at pi/4 to the principal axis, pointing away from the image plane.
  const Eigen::Vector3d t = tool_axis({0.0, -0.1, 0.6}, PushConfig{});
  CHECK(t.norm() == Approx(1.0));
  CHECK(std::acos(t.z()) == Approx(M_PI / 4).margin(1e-9));
  // d_push: a 100 px wide disc at 0.6 m is 100 * 0.6 / 615 m across.
  cv::Mat m = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::circle(m, {320, 240}, 50, 255, cv::FILLED);
  CHECK(push_distance(m, 0.6, K) == Approx(100 * 0.6 / 615.0).epsilon(0.03));
}

TEST_CASE("points inside the frustum are at distance 0; distance grows outside", "[frustum]") {
  const ViewFrustum V = frustum_ahead();
  CHECK(inside_frustum(V, {0, 0, 0.3}));
  CHECK(distance_to_frustum(V, {0.0, 0.0, 0.3}) == 0.0);
  CHECK_FALSE(inside_frustum(V, {0.1, 0, 0.3}));
  const double d1 = distance_to_frustum(V, {0.05, 0, 0.3}), d2 = distance_to_frustum(V, {0.1, 0, 0.3});
  CHECK(d1 > 0);
  CHECK(d2 > d1);
  CHECK(d1 == Approx(0.05 - 0.02).epsilon(0.05));
}

TEST_CASE("departures, reachable by config: crossing lines beat near misses; pushes go away from the fruit",
          "[decision][push]") {
  Intrinsics K;
  const ViewFrustum V = frustum_ahead();
  const Eigen::Vector2d o_f(0, 1);
  // 0: horizontal, 4 cm below the cone at z = 0.5 (a near miss, within d_V);
  // 1: crossing the cone, 20 degrees off horizontal.
  std::vector<Segment3D> lines;
  lines.push_back({{-0.1, 0.075, 0.5}, {0.1, 0.075, 0.5}, false});
  lines.push_back({{-0.1, 0.01 - 0.0364, 0.5}, {0.1, 0.01 + 0.0364, 0.5}, false});
  LineDecisionConfig paper;
  paper.distance_weight = 0.0;
  CHECK(decide_push_line(lines, V, o_f, K, paper) == 0);               // Algorithm 2 as printed
  CHECK(decide_push_line(lines, V, o_f, K, LineDecisionConfig{}) == 1);  // the default
  // O_f pointing up while the line lies below the fruit centre: the default
  // pushes down (away from the fruit), the paper's rule along O_f.
  const Segment3D below{{-0.1, 0.03, 0.5}, {0.1, 0.03, 0.5}, true};
  const Eigen::Vector2d centre = project_px(K, V.center_m);
  PushConfig cfg;
  CHECK(push_image_direction(below, centre, {0, -1}, K, cfg).y() > 0.99);
  CHECK(push_image_direction(below, centre, {0.6, 0.8}, K, cfg).isApprox(Eigen::Vector2d(0.6, 0.8)));
  cfg.away_from_fruit = false;
  CHECK(push_image_direction(below, centre, {0, -1}, K, cfg).y() < -0.99);
}

TEST_CASE("a line beside the fruit at its depth is no occluder; a nearer one is", "[decision]") {
  // The fruit: centre at 0.6 m, radius 4 cm, its front surface at 0.56 m.
  Intrinsics K;
  const ViewFrustum V = frustum_ahead();
  const Eigen::Vector2d o_f(0, 1);
  std::vector<Segment3D> lines;
  // 0: horizontal, grazing the fruit's top at 0.59 m: between the front
  // surface and the centre, so beside or inside the fruit, not in front.
  lines.push_back({{-0.1, -0.035, 0.59}, {0.1, -0.035, 0.59}, false});
  // 1: 25 degrees off horizontal, crossing the cone at 0.5 m, in front.
  lines.push_back({{-0.1, 0.01 - 0.0466, 0.5}, {0.1, 0.01 + 0.0466, 0.5}, false});
  const int best = decide_push_line(lines, V, o_f, K, LineDecisionConfig{});
  CHECK(best == 1);
  CHECK_FALSE(lines[0].near_view);
  CHECK(lines[1].near_view);
  LineDecisionConfig paper;
  paper.front_radii = 0;  // Algorithm 2: nearer than the centre is in front
  CHECK(decide_push_line(lines, V, o_f, K, paper) == 0);
  CHECK(lines[0].near_view);
}
