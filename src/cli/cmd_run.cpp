// `pushview run`: one frame through the pipeline, result directory out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "cli/estimator_factory.hpp"
#include "dataset/config_io.hpp"
#include "core/input_error.hpp"
#include "dataset/run_io.hpp"

namespace pushview::cli {

namespace {

// "U,V" in image pixels (numbers, non-negative).
Eigen::Vector2d parse_target_px(const std::string& text) {
  const auto comma = text.find(',');
  double u = -1, v = -1;
  bool ok = comma != std::string::npos;
  if (ok) {
    try {
      size_t nu = 0, nv = 0;
      const std::string su = text.substr(0, comma), sv = text.substr(comma + 1);
      u = std::stod(su, &nu);
      v = std::stod(sv, &nv);
      ok = nu == su.size() && nv == sv.size() && std::isfinite(u) && std::isfinite(v) && u >= 0 && v >= 0;
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok) throw InputError("--target-px", "must be U,V (two non-negative pixel coordinates), got \"" + text + "\"");
  return {u, v};
}

// A named pixel must lie in the frame: a pixel of another image's
// coordinates (a detection on a differently sized colour stream) would
// otherwise end as a silent no_fruit. `origin` is the option or the config
// file that named it.
void check_target_in_frame(const Eigen::Vector2d& px, const Frame& frame, const std::string& origin) {
  if (px.x() < frame.bgr.cols && px.y() < frame.bgr.rows) return;
  char msg[160];
  std::snprintf(msg, sizeof msg, "target pixel %g,%g lies outside the %dx%d image", px.x(), px.y(), frame.bgr.cols,
                frame.bgr.rows);
  throw InputError(origin, msg);
}

// --explain: the automatic target choice's candidates as they were scored
// (docs/method.md, "Target choice"), best first; the chosen one starred.
void print_candidates(const PipelineResult& r) {
  if (r.target_source == TargetSource::Request) {
    std::printf("target named by pixel: no ranking\n");
    return;
  }
  if (r.candidates.empty()) {
    std::printf("%s: no ranking\n", r.fruit ? "one fruit candidate" : "no fruit candidate");
    return;
  }
  std::vector<CandidateScore> c = r.candidates;
  std::stable_sort(c.begin(), c.end(),
                   [](const CandidateScore& a, const CandidateScore& b) { return a.score > b.score; });
  std::printf("target choice (docs/method.md, \"Target choice\"): score = completed area x centrality x weights\n");
  std::printf("   type     box x,y wxh          area px  depth m  centre px   r_o   occluded border centre branch"
              "     score\n");
  auto yes = [](bool b) { return b ? "yes" : "-"; };
  for (const CandidateScore& s : c) {
    char box[40];
    std::snprintf(box, sizeof box, "%d,%d %dx%d", s.bbox.x, s.bbox.y, s.bbox.width, s.bbox.height);
    std::printf("%s  %-7s%s %-20s %7.0f  %7.3f  %4.0f,%-4.0f  %5.2f  %-8s %-6s %-6s %-6s %9.0f\n", s.chosen ? "*" : " ",
                to_string(s.type), s.type_known ? " " : "?", box, s.area_px, s.depth_m, s.center_px.x(),
                s.center_px.y(), s.occlusion_ratio, yes(s.occluded), yes(s.at_border), yes(s.holds_centre),
                yes(s.branch_crossed), s.score);
  }
}

// "0.123 m at 1.19-1.17 m": a 3D line's length and its ends' depths.
std::string line_extent(const Segment3D& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f m at %.2f-%.2f m", length_m(s), s.p0_m.z(), s.p1_m.z());
  return buf;
}

// "line 3 (0.169 m)": a kept line by its index, or by its length alone when
// the lines kept for the target no longer hold it.
std::string kept_line_name(const PipelineResult& r, const Segment3D& s) {
  char len[32];
  std::snprintf(len, sizeof len, "%.3f m", length_m(s));
  for (size_t i = 0; i < r.lines.size(); ++i)
    if (r.lines[i].p0_m == s.p0_m && r.lines[i].p1_m == s.p1_m) return "line " + std::to_string(i) + " (" + len + ")";
  return std::string("a ") + len + " line";
}

// --explain: the 3D lines kept, the one pushed marked, and those the checks
// after the estimator dropped, with why (docs/method.md, "Lines that stand
// out" and "Lines across a branch").
void print_lines(const PipelineResult& r, const PipelineConfig& cfg) {
  std::printf("3D lines (docs/method.md, stages 9-10): %zu kept, %zu dropped by the checks\n", r.lines.size(),
              r.dropped_lines.size());
  for (size_t i = 0; i < r.lines.size(); ++i) {
    const bool pushed = r.push && r.push->line_index == static_cast<int>(i);
    std::printf("  line %2zu  %s%s%s\n", i, line_extent(r.lines[i]).c_str(), r.lines[i].near_view ? "  near the view" : "",
                pushed ? "  <- pushed" : "");
  }
  for (const DroppedLine& d : r.dropped_lines) {
    char why[160];
    if (d.check == DroppedLine::Check::StandsOut)
      std::snprintf(why, sizeof why, "stands out on %.0f%% of its samples (line_support.min_share %.0f%%)",
                    100 * d.share, 100 * cfg.line_support.min_share);
    else
      std::snprintf(why, sizeof why, "crosses %s at %.0f deg, %.0f%% of it within %.0f mm",
                    kept_line_name(r, d.crossed).c_str(), d.angle_deg, 100 * d.share, 1000 * cfg.line_crossing.band_m);
    std::printf("  dropped  %-26s%s\n", line_extent(d.line).c_str(), why);
  }
}

}  // namespace

void register_run(CLI::App& app) {
  struct Opts {
    std::string scene, rgb, depth, camera, out, config, fruit, target_px;
    bool explain = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("run", "Run the pipeline on one scene or raw RGB-D frame; write result.json and masks");
  auto* scene = sub->add_option("--scene", o->scene, "Scene directory (pushview-scene/1)");
  auto* rgb = sub->add_option("--rgb", o->rgb, "Raw frame: 8-bit RGB PNG");
  auto* depth = sub->add_option("--depth", o->depth, "Raw frame: 16-bit depth PNG (z in camera.depth_scale_m units)");
  auto* camera = sub->add_option("--camera", o->camera, "Raw frame: camera JSON (the contract's camera object)");
  sub->add_option("--out", o->out, "Output directory for result.json and its masks")->required();
  sub->add_option("--config", o->config, "JSON overriding pipeline parameters (see docs/config.md)");
  sub->add_option("--fruit", o->fruit, "Request a fruit type")->check(CLI::IsMember({"apple", "lemon", "orange"}));
  sub->add_option("--target-px", o->target_px,
                  "Name the target: the fruit at (or within one fruit radius of) image pixel U,V");
  sub->add_flag("--explain", o->explain,
                 "Print the automatic target choice's candidates with their scores (type? = a guessed type), "
                 "and the 3D lines kept and dropped, with why");
  scene->excludes(rgb)->excludes(depth)->excludes(camera);
  rgb->needs(depth)->needs(camera);
  depth->needs(rgb);
  camera->needs(rgb);
  sub->callback([o] {
    if (o->scene.empty() && o->rgb.empty()) throw CLI::RequiredError("--scene or --rgb/--depth/--camera");
    RunConfig cfg = o->config.empty() ? RunConfig{} : load_run_config(o->config);
    if (!o->fruit.empty()) {
      cfg.pipeline.fruit_type = parse_fruit_type(o->fruit);
    }
    if (!o->target_px.empty()) cfg.pipeline.target_px = parse_target_px(o->target_px);
    const Frame frame = o->scene.empty() ? load_raw_frame(o->rgb, o->depth, o->camera) : load_scene_frame(o->scene);
    if (cfg.pipeline.target_px)
      check_target_in_frame(*cfg.pipeline.target_px, frame, o->target_px.empty() ? o->config : "--target-px");
    cfg = with_line_estimator(cfg);
    const auto estimator = make_estimator(cfg);
    const PipelineResult result = run_pipeline(frame, cfg.pipeline, *estimator);
    std::string id = o->scene.empty() ? std::filesystem::path(o->rgb).stem().string()
                                      : std::filesystem::path(o->scene).lexically_normal().filename().string();
    if (id.empty()) id = std::filesystem::path(o->scene).parent_path().filename().string();
    write_result_dir(result, id, o->out);
    double total = 0;
    for (const auto& [k, v] : result.timings_ms)
      if (k == "total") total = v;
    const std::string reason =
        result.status == Status::NoBranch ? std::string(" (") + to_string(result.no_branch_reason) + ")" : "";
    std::printf("%s: %s%s, %zu lines, %.1f ms -> %s/result.json\n", id.c_str(), to_string(result.status),
                reason.c_str(), result.lines.size(), total, o->out.c_str());
    if (o->explain) {
      print_candidates(result);
      print_lines(result, cfg.pipeline);
    }
    const NoBranchReason why = result.no_branch_reason;
    const char* no_depth =
        why == NoBranchReason::OccluderWithoutDepth
            ? "most of the fruit's hidden part reads no depth (an occluder nearer than the sensor's range, or too "
              "dark)"
        : why == NoBranchReason::FruitWithoutDepth
            ? "neither the fruit nor what hides it reads depth (nearer than the sensor's range, or outside its "
              "depth view)"
            : nullptr;
    if (no_depth) std::fprintf(stderr, "run: %s: %s: no 3D branch to push\n", id.c_str(), no_depth);
  });
}

}  // namespace pushview::cli
