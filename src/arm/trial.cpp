// One live trial (see trial.hpp, docs/arm.md).
#include "arm/trial.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>

#include <nlohmann/json.hpp>

#include "dataset/run_io.hpp"

namespace pushview::arm {
namespace {

// The backend reports joint states in time from the start of its execution;
// the trial log wants time from the start of the trial.
class OffsetLog : public TrialLog {
 public:
  OffsetLog(TrialLog& inner, double offset_s) : inner_(inner), offset_(offset_s) {}
  void frame(const std::string& st, const Frame& f, double t) override { inner_.frame(st, f, t + offset_); }
  void result(const std::string& st, const Frame& f, const PipelineResult& r, const std::string& j, double t) override {
    inner_.result(st, f, r, j, t + offset_);
  }
  void plan(const PushPlan& p, double t) override { inner_.plan(p, t + offset_); }
  void joint_state(const JointVector& q, const JointVector& qd, double t) override { inner_.joint_state(q, qd, t + offset_); }
  void outcome(const std::string& j, double t) override { inner_.outcome(j, t + offset_); }

 private:
  TrialLog& inner_;
  double offset_;
};

}  // namespace

TrialOutcome run_trial(ArmBackend& backend, const ArmModel& arm, const ArmConfig& cfg,
                       const PipelineConfig& pipeline_cfg, const CompletionEstimator& completion, TrialLog& log,
                       const std::string& scene_id, bool dry_run) {
  const auto t0 = std::chrono::steady_clock::now();
  // Trial time: wall time, plus the simulated motion's lead when a simulated
  // arm runs faster than real time (so the log's stamps keep their order).
  double sim_lead_s = 0;
  auto wall_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto now_s = [&] { return wall_s() + sim_lead_s; };
  auto process_cpu_ms = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  };
  const double cpu0 = process_cpu_ms();
  TrialOutcome o;
  o.scene_id = scene_id;
  o.backend = backend.name();
  auto done = [&](const std::string& status) {
    o.status = status;
    o.trial_ms = wall_s() * 1000.0;
    o.trial_cpu_ms = process_cpu_ms() - cpu0;
    log.outcome(outcome_to_json(o), now_s());
    return o;
  };

  const JointVector q_now = backend.joints();
  // Sec. VI-B takes the push point "closer to the robot": the pipeline's
  // robot base is where the mounted arm's base really is (camera frame).
  PipelineConfig pcfg = pipeline_cfg;
  if (cfg.robot_base_from_mount) pcfg.push.robot_base_m = arm.T_base_camera(q_now).inverse().translation();
  // One observation and pipeline run, logged; the occlusion ratio stays 0
  // when no fruit is found (the report shows the status too).
  auto observe = [&](const char* phase, Frame& frame, PipelineResult& result, std::string& status,
                     double& occlusion, std::optional<double>& visible) {
    frame = backend.observe();
    log.frame(phase, frame, now_s());
    result = run_pipeline(frame, pcfg, completion);
    log.result(phase, frame, result, result_to_json(result, scene_id), now_s());
    status = to_string(result.status);
    if (result.fruit) occlusion = result.fruit->occlusion_ratio;
    visible = backend.true_visible_fraction();
  };
  observe("before", o.frame_before, o.result_before, o.pipeline_before, o.occlusion_before, o.visible_before);
  log.joint_state(q_now, JointVector::Zero(), now_s());
  if (!o.result_before.push) {
    if (o.result_before.status == Status::NoBranch) o.reason = to_string(o.result_before.no_branch_reason);
    return done("no_push");
  }

  std::optional<FruitSphere> fruit;
  if (o.result_before.fruit)
    fruit = FruitSphere{o.result_before.fruit->center_m, 0.5 * o.result_before.fruit->size_m.maxCoeff()};
  o.plan = plan_push(arm, cfg, *o.result_before.push, fruit, q_now);
  o.plan_ms = o.plan.plan_ms;
  o.duration_s = o.plan.duration_s;
  log.plan(o.plan, now_s());
  if (!o.plan.ok()) {
    o.refusal = to_string(o.plan.refusal);
    o.reason = o.plan.reason;
    return done("refused");
  }
  if (dry_run) return done("dry_run");

  const double exec_start = now_s();
  OffsetLog exec_log(log, exec_start);
  o.execution = backend.execute(o.plan, exec_log);
  if (!o.execution.samples.empty())
    sim_lead_s = std::max(sim_lead_s, exec_start + o.execution.samples.back().t_s - wall_s());
  if (!o.execution.completed) {
    o.reason = o.execution.abort_reason;
    return done("aborted");
  }
  observe("after", o.frame_after, o.result_after, o.pipeline_after, o.occlusion_after, o.visible_after);
  o.ground_truth = o.visible_before && o.visible_after;
  const double vb = o.ground_truth ? *o.visible_before : 1.0 - o.occlusion_before;
  const double va = o.ground_truth ? *o.visible_after : 1.0 - o.occlusion_after;
  o.success = va - vb >= kSuccessGain || va >= kSuccessVisible;
  return done(o.success ? "success" : "no_gain");
}

std::string outcome_to_json(const TrialOutcome& o) {
  using nlohmann::json;
  json j;
  j["format"] = "pushview-trial/1";
  j["scene_id"] = o.scene_id;
  j["backend"] = o.backend;
  j["status"] = o.status;
  j["success"] = o.success;
  j["refusal"] = o.refusal;
  j["reason"] = o.reason;
  j["pipeline_before"] = o.pipeline_before;
  j["pipeline_after"] = o.pipeline_after;
  j["occlusion_ratio_before"] = o.occlusion_before;
  j["occlusion_ratio_after"] = o.occlusion_after;
  j["visible_fraction_before"] = o.visible_before ? json(*o.visible_before) : json(nullptr);
  j["visible_fraction_after"] = o.visible_after ? json(*o.visible_after) : json(nullptr);
  j["success_from"] = o.ground_truth ? "ground_truth" : "pipeline_occlusion_ratio";
  j["plan_ms"] = o.plan_ms;
  j["trajectory_s"] = o.duration_s;
  j["trial_ms"] = o.trial_ms;
  j["trial_cpu_ms"] = o.trial_cpu_ms;
  j["plan_cpu_ms"] = o.plan.plan_cpu_ms;
  j["executed_samples"] = o.execution.samples.size();
  return j.dump(1);
}

}  // namespace pushview::arm
