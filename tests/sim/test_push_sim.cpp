// Push simulator: a push of the occluding branch away from the fruit clears
// the view; a push towards the fruit's centre does not; far from any branch
// nothing moves; several threads can simulate at once.
#include <catch2/catch.hpp>

#include <cmath>
#include <thread>

#include "sim/ground_truth.hpp"
#include "sim/push_sim.hpp"
#include "sim/scene_renderer.hpp"
#include "sim/synth.hpp"

using namespace pushview;
using namespace pushview::sim;

namespace {

struct PushCase {
  SceneModel m;
  Eigen::Vector3d point, away;  // push point on the occluding branch, image-plane direction away from the fruit
  double offset_m = 0;          // branch axis to the fruit's line of sight at the push point, metres
  double diameter = 0;
};

// The occluding branch with most pixels over the target; its axis point
// nearest (in the image) to the target's projected centre.
PushCase make_case(uint64_t seed) {
  SynthParams p;
  p.fruit = "apple";
  p.lighting = "overcast";
  p.level = "low";
  p.seed = seed;
  PushCase pc;
  pc.m = choose_model(p);
  SceneRenderer& r = thread_renderer(p.camera.width, p.camera.height);
  const GroundTruth gt = ground_truth(pc.m, r.ids(pc.m), r);
  const Fruit& t = pc.m.fruits[pc.m.target_index()];
  pc.diameter = 2 * t.radii.maxCoeff();
  const Eigen::Vector2d c = project_px(pc.m.camera, t.center);
  int best = -1;
  for (size_t i = 0; i < pc.m.branches.size(); ++i)
    if (gt.occludes_target[i] && (best < 0 || gt.branch_visible_px[i] > gt.branch_visible_px[best])) best = int(i);
  REQUIRE(best >= 0);
  const auto& b = pc.m.branches[best];
  double bd = 1e9;
  for (int k = 0; k <= 400; ++k) {
    const Eigen::Vector3d q = b.p0 + (b.p1 - b.p0) * (k / 400.0);
    const Eigen::Vector2d u = project_px(pc.m.camera, q);
    if ((u - c).norm() < bd) bd = (u - c).norm(), pc.point = q, pc.away = Eigen::Vector3d((u - c).x(), (u - c).y(), 0);
  }
  pc.offset_m = bd * pc.point.z() / pc.m.camera.fx;
  if (pc.away.norm() < 1e-9) pc.away = Eigen::Vector3d(1, 0, 0);
  pc.away.normalize();
  return pc;
}

}  // namespace

TEST_CASE("push-sim: pushing the occluder away raises the visible fraction, towards the fruit does not") {
  const PushCase pc = make_case(4242);
  const PushOutcome good = simulate_push(pc.m, pc.point, pc.away, pc.diameter);
  INFO("before " << good.before << " after " << good.after << " angle " << good.angle_deg);
  CHECK(good.branch_id > 0);
  CHECK(good.angle_deg > 0);
  CHECK(good.after > good.before + 0.05);
  // Towards the fruit: the branch moves onto the fruit's centre line.
  const PushOutcome bad = simulate_push(pc.m, pc.point, -pc.away, std::max(0.005, pc.offset_m));
  INFO("wrong way: before " << bad.before << " after " << bad.after);
  CHECK(bad.before == Approx(good.before));
  CHECK(bad.after <= bad.before + 0.02);
  CHECK(bad.after < good.after);
}

TEST_CASE("push-sim: nothing within reach moves nothing; bad input throws") {
  const PushCase pc = make_case(4242);
  const PushOutcome none = simulate_push(pc.m, Eigen::Vector3d(0, 0, 0.05), pc.away, 0.05);
  CHECK(none.branch_id == -1);
  CHECK(none.angle_deg == 0);
  CHECK(none.after == Approx(none.before));
  CHECK_THROWS(simulate_push(pc.m, pc.point, Eigen::Vector3d::Zero(), 0.05));
  CHECK_THROWS(simulate_push(pc.m, pc.point, pc.away, -1.0));
  Scene no_model;
  no_model.dir = "/tmp/nowhere";
  CHECK_THROWS(simulate_push(no_model, pc.point, pc.away, 0.05));
}

TEST_CASE("push-sim from two threads gives the single-thread answers") {
  const PushCase pc = make_case(4242);
  const PushOutcome ref = simulate_push(pc.m, pc.point, pc.away, pc.diameter);
  PushOutcome a, b;
  std::thread ta([&] { a = simulate_push(pc.m, pc.point, pc.away, pc.diameter); });
  std::thread tb([&] { b = simulate_push(pc.m, pc.point, pc.away, pc.diameter); });
  ta.join();
  tb.join();
  CHECK(a.after == Approx(ref.after));
  CHECK(b.after == Approx(ref.after));
  CHECK(a.before == Approx(ref.before));
}
