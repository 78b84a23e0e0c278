// The simulated arm's trial (src/arm/trial.hpp, sim_arm.hpp, docs/arm.md): on a
// committed benchmark scene the executed push raises the target's visible
// fraction; a dry run moves nothing; the arm config's JSON keys.
#include <catch2/catch.hpp>

#include "arm/arm_config_io.hpp"
#include "arm/sim_arm.hpp"
#include "arm/trial.hpp"
#include "core/input_error.hpp"
#include "dataset/scene_io.hpp"
#include "pipeline/ellipse_completion.hpp"

using namespace pushview;
using namespace pushview::arm;

namespace {

// The simulated LWR on the committed scene whose target it can reach.
struct SimTrial {
  Scene scene = load_scene(std::string(PUSHVIEW_SCENES_DIR) + "/apple_dusk_01", true);
  ArmConfig cfg;
  ArmModel arm{cfg};
  SimArm backend{scene, arm, cfg};
  EllipseCompletion ellipse;
  NullLog log;
  TrialOutcome run(bool dry_run) {
    return run_trial(backend, arm, cfg, PipelineConfig{}, ellipse, log, scene.id, dry_run);
  }
};

}  // namespace

TEST_CASE("a sim trial on a committed scene raises the target's visible fraction", "[arm]") {
  SimTrial t;
  const Scene& scene = t.scene;
  SimArm& backend = t.backend;
  const TrialOutcome o = t.run(false);
  INFO(o.status << " " << o.reason);
  REQUIRE(o.plan.ok());
  REQUIRE(o.execution.completed);
  REQUIRE(o.visible_before);
  REQUIRE(o.visible_after);
  CHECK(*o.visible_before == Approx(scene.target()->visible_fraction).margin(0.02));
  CHECK(*o.visible_after > *o.visible_before + 0.05);
  CHECK(backend.push_outcome().branch_id > 0);
  // The executed tool path reaches the push point (camera frame).
  double nearest = 1e9;
  for (const auto& p : backend.executed_tip_cam()) nearest = std::min(nearest, (p - o.result_before.push->point_m).norm());
  CHECK(nearest < 0.002);
  CHECK(!o.frame_after.bgr.empty());
}

TEST_CASE("a dry run plans and moves nothing", "[arm]") {
  SimTrial t;
  const TrialOutcome o = t.run(true);
  CHECK(o.status == "dry_run");
  CHECK(o.plan.ok());
  CHECK(o.execution.samples.empty());
  CHECK((t.backend.joints() - t.cfg.q_observe).norm() == 0.0);
}

TEST_CASE("the arm config reads its keys and rejects unknown or bad ones", "[arm]") {
  const ArmConfig c = parse_arm_config(
      R"({"completion": "ellipse", "arm": {"tool_length_m": 0.2, "camera": {"preset": "eye_in_hand"},
          "q_observe": [0, 0.1, 0, 1.5, 0, -0.5, 0], "command_topic": "/x/command"}})", "cfg.json");
  CHECK(c.tool_length_m == 0.2);
  CHECK(c.camera.eye_in_hand);
  CHECK(c.q_observe[1] == 0.1);
  CHECK(c.command_topic == "/x/command");
  const ArmConfig back = parse_arm_config(arm_config_to_json(c), "round trip");
  CHECK(back.tool_length_m == 0.2);
  CHECK(back.camera.eye_in_hand);
  const ArmConfig fixed = parse_arm_config(
      R"({"arm": {"camera": {"preset": "custom", "T_base_camera": {"xyz": [0.1, 0.2, 0.3], "rpy": [0.1, -0.2, 0.3]}}}})", "c");
  const ArmConfig fixed_back = parse_arm_config(arm_config_to_json(fixed), "c");
  CHECK((fixed_back.camera.T_base_camera.matrix() - fixed.camera.T_base_camera.matrix()).norm() < 1e-9);
  CHECK_THROWS_AS(parse_arm_config(R"({"arm": {"tool_lenght_m": 0.2}})", "cfg.json"), InputError);
  CHECK_THROWS_AS(parse_arm_config(R"({"arm": {"q_observe": [0, 1]}})", "cfg.json"), InputError);
  CHECK_THROWS_AS(parse_arm_config(R"({"arm": {"camera": {"preset": "nowhere"}}})", "cfg.json"), InputError);
  CHECK_THROWS_AS(parse_arm_config(R"({"arm": {"contact_speed_mps": -1}})", "cfg.json"), InputError);
  try {
    parse_arm_config(R"({"arm": {"tool_lenght_m": 0.2}})", "cfg.json");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("cfg.json") != std::string::npos);
    CHECK(std::string(e.what()).find("arm.tool_lenght_m") != std::string::npos);
  }
}

TEST_CASE("a trial without a push logs why the pipeline found no branch", "[arm]") {
  SimTrial t;
  PipelineConfig pcfg;
  pcfg.line_decision.front_radii = 100;  // no line can be in front of the fruit
  const TrialOutcome o = run_trial(t.backend, t.arm, t.cfg, pcfg, t.ellipse, t.log, t.scene.id, false);
  CHECK(o.status == "no_push");
  CHECK(o.pipeline_before == "no_branch");
  CHECK(o.reason == "none_in_front");
  CHECK(o.execution.samples.empty());
}
