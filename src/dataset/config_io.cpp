// The `--config` JSON (see config_io.hpp). One visitor per config struct
// lists its fields once; reading, writing and the unknown-key check all
// derive from it.
#include "dataset/config_io.hpp"

#include <limits>

#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "dataset/input_file.hpp"
#include "dataset/json_file.hpp"

namespace pushview {
namespace {

using nlohmann::json;

template <class F> void visit(FruitProfile& p, F&& f) {
  f("hue_lo", p.hue_lo); f("hue_hi", p.hue_hi); f("max_hue_half_width", p.max_hue_half_width);
  f("hue_slack", p.hue_slack);
  f("sat_min", p.sat_min); f("val_min", p.val_min); f("diameter_m", p.diameter_m);
  f("min_diameter_m", p.min_diameter_m); f("max_diameter_m", p.max_diameter_m);
}
template <class F> void visit(FruitShapeConfig& c, F&& f) {
  f("reject_non_spheres", c.reject_non_spheres); f("flat_sphere_vs_plane", c.flat_sphere_vs_plane);
  f("flat_min_readings_share", c.flat_min_readings_share); f("min_support_disc", c.min_support_disc);
  f("min_points", c.min_points); f("sphere_radius_lo", c.sphere_radius_lo);
  f("sphere_radius_hi", c.sphere_radius_hi); f("max_rms_radii", c.max_rms_radii);
  f("rms_noise_per_m2", c.rms_noise_per_m2); f("noisy_sphere_vs_plane", c.noisy_sphere_vs_plane);
  f("noisy_min_bulge_radii", c.noisy_min_bulge_radii);
  f("min_solidity", c.min_solidity); f("clear_sphere_vs_plane", c.clear_sphere_vs_plane);
  f("clear_sphere_min_solidity", c.clear_sphere_min_solidity); f("sphere_seeds", c.sphere_seeds);
  f("hue_modes", c.hue_modes); f("hue_mode_valley", c.hue_mode_valley); f("hue_modes_max", c.hue_modes_max);
  f("seed_ring_radii", c.seed_ring_radii); f("seed_min_ring_share", c.seed_min_ring_share);
  f("seed_min_surface_share", c.seed_min_surface_share);
  f("seed_bulge_lo", c.seed_bulge_lo); f("seed_bulge_hi", c.seed_bulge_hi); f("seed_disc_radii", c.seed_disc_radii);
  f("seed_outer_ring_radii", c.seed_outer_ring_radii); f("seed_min_curvature", c.seed_min_curvature);
  f("seed_max", c.seed_max);
  f("vote_seeds", c.vote_seeds); f("vote_baseline_radii", c.vote_baseline_radii);
  f("vote_cell_radii", c.vote_cell_radii); f("vote_min_disc_share", c.vote_min_disc_share);
  f("vote_max_normal_coherence", c.vote_max_normal_coherence); f("vote_min_purity", c.vote_min_purity);
  f("vote_radius_lo", c.vote_radius_lo); f("vote_radius_hi", c.vote_radius_hi);
}
template <class F> void visit(FruitSplitConfig& c, F&& f) {
  f("enabled", c.enabled); f("max_cluster_vs_diameter", c.max_cluster_vs_diameter);
  f("min_core_radii", c.min_core_radii); f("peak_window_radii", c.peak_window_radii);
  f("merge_neck_ratio", c.merge_neck_ratio); f("depth_edge_radii", c.depth_edge_radii);
  f("depth_noise_per_m2", c.depth_noise_per_m2);
  f("min_part_area_disc", c.min_part_area_disc);
}
template <class F> void visit(RequestSphereConfig& c, F&& f) {
  f("enabled", c.enabled); f("window_radii", c.window_radii); f("iterations", c.iterations);
  f("radii", c.radii); f("inlier_m", c.inlier_m); f("inlier_per_m2", c.inlier_per_m2); f("min_support_disc", c.min_support_disc);
  f("min_colour_share", c.min_colour_share);
  f("max_rms_vs_plane", c.max_rms_vs_plane); f("max_behind_share", c.max_behind_share); f("max_points", c.max_points);
  f("nearest_centre", c.nearest_centre); f("concentric_radii", c.concentric_radii);
}
template <class F> void visit(SurfaceGrowConfig& c, F&& f) {
  f("enabled", c.enabled); f("max_rms_radii", c.max_rms_radii); f("max_rms_noise_sigmas", c.max_rms_noise_sigmas);
  f("tolerance_radii", c.tolerance_radii); f("noise_per_m2", c.noise_per_m2); f("noise_sigmas", c.noise_sigmas);
  f("max_points", c.max_points); f("min_points", c.min_points); f("edge_radii", c.edge_radii);
  f("sliver_min_points", c.sliver_min_points);
  f("bridge_occluders", c.bridge_occluders); f("bridge_ray_tolerance", c.bridge_ray_tolerance);
  f("same_fruit_joins", c.same_fruit_joins);
}
template <class F> void visit(AppendageConfig& c, F&& f) {
  f("disc_diameters", c.disc_diameters); f("min_kept_share", c.min_kept_share);
  f("corner_reach_radii", c.corner_reach_radii); f("max_outside_share", c.max_outside_share);
}
template <class F> void visit(FruitSegmentationConfig& c, F&& f) {
  f("apple", c.apple); f("lemon", c.lemon); f("orange", c.orange);
  f("apple_green", c.apple_green); f("lemon_green", c.lemon_green); f("orange_green", c.orange_green);
  f("green_cultivars", c.green_cultivars);
  f("apple_yellow", c.apple_yellow); f("yellow_cultivars", c.yellow_cultivars);
  f("valley_fraction", c.valley_fraction); f("adaptive_sat_fraction", c.adaptive_sat_fraction);
  f("otsu_min_mode_gap", c.otsu_min_mode_gap); f("otsu_min_upper_share", c.otsu_min_upper_share);
  f("min_blob_area_px", c.min_blob_area_px); f("min_blob_disc_fraction", c.min_blob_disc_fraction);
  f("min_piece_area_fraction", c.min_piece_area_fraction); f("search_focal_px", c.search_focal_px);
  f("keep_depth_holes", c.keep_depth_holes); f("hole_reach_diameters", c.hole_reach_diameters);
  f("min_depth_coverage", c.min_depth_coverage); f("max_piece_vs_diameter", c.max_piece_vs_diameter);
  f("max_merged_vs_diameter", c.max_merged_vs_diameter);
  f("centrality_sigma_diagonal", c.centrality_sigma_diagonal); f("max_hole_fraction", c.max_hole_fraction);
  f("min_fill_ratio", c.min_fill_ratio);
  f("max_candidates", c.max_candidates); f("open_kernel_px", c.open_kernel_px);
  f("merge_depth_m", c.merge_depth_m); f("dark_search", c.dark_search);
  f("min_depth_m", c.min_depth_m); f("max_depth_m", c.max_depth_m);
  f("request_window_diameters", c.request_window_diameters);
  f("request_contained_first", c.request_contained_first); f("request_sphere_first", c.request_sphere_first);
  f("request_strip_elongation", c.request_strip_elongation);
  f("pale_sat_floor_scale", c.pale_sat_floor_scale);
  f("split", c.split); f("shape", c.shape); f("request_sphere", c.request_sphere);
  f("surface_grow", c.surface_grow); f("appendages", c.appendages);
  f("depthless_fallback", c.depthless_fallback); f("depthless_angular_size", c.depthless_angular_size); f("depthless_green", c.depthless_green);
  f("depthless_green_disc_radii", c.depthless_green_disc_radii);
  f("depthless_green_rim_radii", c.depthless_green_rim_radii);
  f("depthless_green_min_rim_share", c.depthless_green_min_rim_share);
  f("depthless_green_min_solidity", c.depthless_green_min_solidity);
  f("depthless_green_max_aspect", c.depthless_green_max_aspect);
  f("depthless_green_core_coverage", c.depthless_green_core_coverage); f("green_covered_by_pixels", c.green_covered_by_pixels);
}
template <class F> void visit(RoiConfig& c, F&& f) {
  f("d_roi_px", c.d_roi_px); f("adaptive_scale", c.adaptive_scale);
  f("min_side_px", c.min_side_px); f("net_side_px", c.net_side_px);
}
template <class F> void visit(EllipseCompletionConfig& c, F&& f) {
  f("occluder_margin_diameters", c.occluder_margin_diameters); f("occluder_margin_px", c.occluder_margin_px); f("min_boundary_points", c.min_boundary_points);
  f("max_aspect", c.max_aspect); f("max_size_vs_prior", c.max_size_vs_prior);
  f("min_visible_area_px", c.min_visible_area_px); f("min_inside_fraction", c.min_inside_fraction);
  f("min_ellipse_span_deg", c.min_ellipse_span_deg);
}
template <class F> void visit(CompletionGuardConfig& c, F&& f) {
  f("enabled", c.enabled); f("size_tolerance", c.size_tolerance);
}
template <class F> void visit(OccluderMaskConfig& c, F&& f) {
  f("depth_margin_radii", c.depth_margin_radii); f("hole_fill_diameters", c.hole_fill_diameters);
}
template <class F> void visit(ViewGradientConfig& c, F&& f) { f("r_o", c.r_o); }
template <class F> void visit(ColourConstancyConfig& c, F&& f) {
  f("enabled", c.enabled); f("white_balance", c.white_balance); f("minkowski_p", c.minkowski_p);
  f("value_percentile", c.value_percentile); f("value_target", c.value_target); f("max_gain", c.max_gain);
}
template <class F> void visit(BranchSegmentationConfig& c, F&& f) {
  f("sat_max", c.sat_max); f("val_min", c.val_min); f("val_max", c.val_max);
  f("leaf_hue_lo", c.leaf_hue_lo); f("leaf_hue_hi", c.leaf_hue_hi); f("leaf_sat_min", c.leaf_sat_min);
  f("max_depth_behind_fruit_m", c.max_depth_behind_fruit_m); f("open_kernel_px", c.open_kernel_px);
  f("fruit_min_inscribed_diameters", c.fruit_min_inscribed_diameters); f("work_focal_px", c.work_focal_px);
}
template <class F> void visit(BranchDepthConfig& c, F&& f) {
  f("enabled", c.enabled); f("offset_near_m", c.offset_near_m); f("offset_far_m", c.offset_far_m);
  f("margin_m", c.margin_m); f("margin_per_m2", c.margin_per_m2); f("median_filter", c.median_filter);
  f("holes_are_far", c.holes_are_far); f("exclude_leaf_colour", c.exclude_leaf_colour);
  f("max_width_m", c.max_width_m); f("min_elongation", c.min_elongation); f("min_length_m", c.min_length_m);
  f("open_kernel_px", c.open_kernel_px); f("colour_support_m", c.colour_support_m);
  f("colour_max_width", c.colour_max_width);
}
template <class F> void visit(Hough2DConfig& c, F&& f) {
  f("rho_res_px", c.rho_res_px); f("theta_res_rad", c.theta_res_rad); f("threshold", c.threshold);
  f("min_length_px", c.min_length_px); f("max_gap_px", c.max_gap_px); f("rho_th_px", c.rho_th_px);
  f("theta_th_rad", c.theta_th_rad); f("max_segments", c.max_segments);
  f("reference_width_px", c.reference_width_px); f("similar_strips_touch", c.similar_strips_touch);
  f("thin_ridges", c.thin_ridges);
}
template <class F> void visit(Hough3DConfig& c, F&& f) {
  f("d_pi_m", c.d_pi_m); f("extent_margin_px", c.extent_margin_px);
  f("extent_margin_m", c.extent_margin_m); f("cell_m", c.cell_m);
  f("threshold", c.threshold); f("min_length_m", c.min_length_m); f("max_gap_m", c.max_gap_m);
  f("short_min_length_m", c.short_min_length_m); f("short_max_angle_rad", c.short_max_angle_rad);
  f("short_max_offset_m", c.short_max_offset_m); f("short_max_gap_m", c.short_max_gap_m);
  f("point_stride", c.point_stride); f("merge_angle_rad", c.merge_angle_rad);
  f("merge_dist_m", c.merge_dist_m); f("offset_to_axis", c.offset_to_axis);
  f("max_raster_lines", c.max_raster_lines); f("refine_band_m", c.refine_band_m);
  f("seen_within_extent", c.seen_within_extent); f("raster_passes", c.raster_passes);
  f("min_refine_points", c.min_refine_points);
}
template <class F> void visit(RansacLinesConfig& c, F&& f) {
  f("point_stride", c.point_stride); f("voxel_m", c.voxel_m); f("inlier_dist_m", c.inlier_dist_m);
  f("max_iterations", c.max_iterations); f("max_lines", c.max_lines); f("min_inliers", c.min_inliers);
  f("max_gap_m", c.max_gap_m); f("min_length_m", c.min_length_m); f("min_segment_points", c.min_segment_points);
  f("max_points", c.max_points);
}
template <class F> void visit(LineDecisionConfig& c, F&& f) {
  f("frustum_margin", c.frustum_margin); f("d_v_m", c.d_v_m); f("distance_weight", c.distance_weight);
  f("front_radii", c.front_radii);
}
template <class F> void visit(PushConfig& c, F&& f) {
  f("tool_angle_rad", c.tool_angle_rad); f("robot_base_m", c.robot_base_m);
  f("min_distance_m", c.min_distance_m); f("away_from_fruit", c.away_from_fruit);
}
template <class F> void visit(SphereCompletionConfig& c, F&& f) {
  f("enabled", c.enabled); f("lemons", c.lemons); f("max_rms_vs_plane", c.max_rms_vs_plane);
  f("min_points", c.min_points); f("min_radius_share", c.min_radius_share);
  f("max_radius_share", c.max_radius_share); f("trim_radius_share", c.trim_radius_share);
  f("trim_max_rms_vs_plane", c.trim_max_rms_vs_plane);
}
template <class F> void visit(FreeSpaceConfig& c, F&& f) {
  f("enabled", c.enabled); f("margin_radii", c.margin_radii); f("noise_per_m2", c.noise_per_m2);
}
template <class F> void visit(TargetChoiceConfig& c, F&& f) {
  f("occluded_first", c.occluded_first); f("occluded_weight", c.occluded_weight);
  f("branch_weight", c.branch_weight); f("branch_min_cross_diameters", c.branch_min_cross_diameters);
  f("centre_weight", c.centre_weight);
  f("centrality_sigma_diagonal", c.centrality_sigma_diagonal); f("border_weight", c.border_weight);
  f("min_expected_area", c.min_expected_area);
  f("centre_window_share", c.centre_window_share); f("centre_sphere", c.centre_sphere);
  f("centre_sphere_min_support_disc", c.centre_sphere_min_support_disc);
  f("centre_sphere_max_points", c.centre_sphere_max_points);
  f("centre_sphere_nearest_centre", c.centre_sphere_nearest_centre); f("centre_sphere_max_rms_vs_plane", c.centre_sphere_max_rms_vs_plane);
  f("centre_depthless", c.centre_depthless);
}
template <class F> void visit(LineSupportConfig& c, F&& f) {
  f("enabled", c.enabled); f("sample_step_m", c.sample_step_m); f("offset_near_m", c.offset_near_m);
  f("offset_far_m", c.offset_far_m); f("margin_m", c.margin_m); f("margin_per_m2", c.margin_per_m2);
  f("on_line_m", c.on_line_m); f("min_share", c.min_share);
  f("side_window_m", c.side_window_m);
  f("nearer_side_counts", c.nearer_side_counts);
  f("dropout_probes", c.dropout_probes);
  f("dropout_probe_step", c.dropout_probe_step);
  f("dropout_min_readings", c.dropout_min_readings);
}
template <class F> void visit(LineCrossingConfig& c, F&& f) {
  f("enabled", c.enabled); f("band_m", c.band_m); f("min_share", c.min_share);
  f("min_angle_rad", c.min_angle_rad); f("sample_step_m", c.sample_step_m);
}
template <class F> void visit(PipelineConfig& c, F&& f) {
  f("fruit", c.fruit); f("roi", c.roi); f("ellipse", c.ellipse);
  f("completion_guard", c.completion_guard); f("sphere_completion", c.sphere_completion);
  f("free_space", c.free_space); f("occluder", c.occluder);
  f("view_gradient", c.view_gradient); f("colour_constancy", c.colour_constancy);
  f("branch", c.branch); f("branch_depth", c.branch_depth); f("hough2d", c.hough2d); f("hough3d", c.hough3d);
  f("line_support", c.line_support); f("line_crossing", c.line_crossing); f("ransac", c.ransac);
  f("line_decision", c.line_decision); f("push", c.push); f("target", c.target);
  f("always_detect_lines", c.always_detect_lines);
}

struct Reader;
struct Writer;

template <class T> constexpr bool is_leaf =
    std::is_arithmetic_v<T> || std::is_same_v<T, Eigen::Vector3d>;

void read_value(const json& j, double& v, const std::string& key, const std::string& origin) {
  if (!j.is_number()) throw InputError(origin, "\"" + key + "\" must be a number");
  v = j.get<double>();
}
void read_value(const json& j, int& v, const std::string& key, const std::string& origin) {
  if (!j.is_number_integer()) throw InputError(origin, "\"" + key + "\" must be an integer");
  const auto wide = j.get<int64_t>();  // a uint64 beyond int64 reads negative: refused too
  if ((j.is_number_unsigned() && j.get<uint64_t>() > uint64_t(std::numeric_limits<int>::max())) ||
      wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max())
    throw InputError(origin, "\"" + key + "\" is out of range for an integer");
  v = static_cast<int>(wide);
}
void read_value(const json& j, bool& v, const std::string& key, const std::string& origin) {
  if (!j.is_boolean()) throw InputError(origin, "\"" + key + "\" must be true or false");
  v = j.get<bool>();
}
void read_value(const json& j, Eigen::Vector3d& v, const std::string& key, const std::string& origin) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw InputError(origin, "\"" + key + "\" must be an array of 3 numbers");
  v = {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

template <class S> void read_struct(const json& j, S& s, const std::string& path, const std::string& origin);

struct Reader {
  const json& j;
  const std::string& path;
  const std::string& origin;
  template <class T> void operator()(const char* name, T& field) const {
    auto it = j.find(name);
    if (it == j.end()) return;
    const std::string key = path.empty() ? name : path + "." + name;
    if constexpr (is_leaf<T>) read_value(*it, field, key, origin);
    else read_struct(*it, field, key, origin);
  }
};

template <class S> void read_struct(const json& j, S& s, const std::string& path, const std::string& origin) {
  if (!j.is_object()) throw InputError(origin, "\"" + path + "\" must be an object");
  // Every key present must be a known field.
  json known = json::object();
  visit(s, [&](const char* name, auto&) { known[name] = true; });
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.contains(it.key()))
      throw InputError(origin, "unknown key \"" + (path.empty() ? it.key() : path + "." + it.key()) + "\"");
  visit(s, Reader{j, path, origin});
}

struct Writer {
  json& j;
  template <class T> void operator()(const char* name, T& field) const {
    if constexpr (std::is_same_v<T, Eigen::Vector3d>) j[name] = {field.x(), field.y(), field.z()};
    else if constexpr (is_leaf<T>) j[name] = field;
    else {
      json sub = json::object();
      visit(field, Writer{sub});
      j[name] = sub;
    }
  }
};

}  // namespace

RunConfig parse_run_config(const std::string& text, const std::string& origin) {
  const json j = parse_json_text(text, origin);
  if (!j.is_object()) throw InputError(origin, "the config must be a JSON object");
  RunConfig cfg;
  json stages = j;
  // "arm" is the arm executor's object, read by src/arm (arm_config_io.hpp).
  for (const char* top : {"fruit_type", "target_px", "completion", "unet_model", "lines", "arm"}) stages.erase(top);
  read_struct(stages, cfg.pipeline, "", origin);
  if (j.contains("fruit_type")) {
    const json& t = j["fruit_type"];
    if (t.is_null()) {
      cfg.pipeline.fruit_type.reset();
    } else {
      cfg.pipeline.fruit_type = t.is_string() ? parse_fruit_type(t.get<std::string>()) : std::nullopt;
      if (!cfg.pipeline.fruit_type)
        throw InputError(origin, "\"fruit_type\" must be \"apple\", \"lemon\" or \"orange\"");
    }
  }
  if (j.contains("target_px")) {
    const json& t = j["target_px"];
    if (t.is_null()) {
      cfg.pipeline.target_px.reset();
    } else {
      if (!t.is_array() || t.size() != 2 || !t[0].is_number() || !t[1].is_number())
        throw InputError(origin, "\"target_px\" must be [u, v] (image pixels) or null");
      cfg.pipeline.target_px = Eigen::Vector2d(t[0].get<double>(), t[1].get<double>());
    }
  }
  if (j.contains("completion")) {
    const json& c = j["completion"];
    if (!c.is_string() || (c != "ellipse" && c != "unet"))
      throw InputError(origin, "\"completion\" must be \"ellipse\" or \"unet\"");
    cfg.completion = c.get<std::string>();
    cfg.completion_requested = true;
  }
  if (j.contains("lines")) {
    const json& l = j["lines"];
    if (!l.is_string() || (l != "hough3d" && l != "ransac"))
      throw InputError(origin, "\"lines\" must be \"hough3d\" or \"ransac\"");
    cfg.lines = l.get<std::string>();
  }
  if (j.contains("unet_model")) {
    if (!j["unet_model"].is_string()) throw InputError(origin, "\"unet_model\" must be a path string");
    cfg.unet_model = j["unet_model"].get<std::string>();
  }
  return cfg;
}

RunConfig load_run_config(const std::string& path) {
  return parse_run_config(read_file_bytes(path, kMaxJsonBytes), path);
}

json run_config_json(const RunConfig& cfg_in) {
  RunConfig cfg = cfg_in;
  json j = json::object();
  visit(cfg.pipeline, Writer{j});
  j["fruit_type"] = cfg.pipeline.fruit_type ? json(to_string(*cfg.pipeline.fruit_type)) : json(nullptr);
  j["target_px"] = cfg.pipeline.target_px ? json{cfg.pipeline.target_px->x(), cfg.pipeline.target_px->y()} : json(nullptr);
  j["completion"] = cfg.completion;
  j["unet_model"] = cfg.unet_model;
  j["lines"] = cfg.lines;
  return j;
}

std::string run_config_to_json(const RunConfig& cfg) { return run_config_json(cfg).dump(2); }

}  // namespace pushview
