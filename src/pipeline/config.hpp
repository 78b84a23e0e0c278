// Parameters of every stage, one small struct per stage, grouped in
// PipelineConfig. Defaults are the paper's where it gives a value; where it
// does not, the comment says where the value comes from. Every field can be
// overridden from the `--config` JSON (src/eval/config_io.cpp), by the same
// name, under the stage's key (e.g. {"hough2d": {"rho_th_px": 15}}).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/fruit_type.hpp"

namespace pushview {

class LineEstimator;  // pipeline/line_estimator.hpp

// A requested target (target_px) that no colour search finds is looked for
// in the depth alone: a sphere of a plausible fruit radius (the profiles'
// min/max diameters, widened by 10 %) whose projected disc holds the pixel,
// among the depth readings in any fruit window (ripe or green, so leaves
// too) within window_radii of the largest radius around the pixel, sampled
// on a grid of at most max_points. RANSAC: `iterations` readings drawn, each
// with its surface normal and `radii` radii (evenly over the plausible
// range) giving a centre; a hypothesis scores the readings on it less those
// behind it; the best are refined by least squares. Its readings within
// inlier_m + inlier_per_m2 z^2 of the sphere are the visible fruit, kept when
// they cover min_support_disc of the sphere's disc and min_colour_share of
// its readings of any colour (the surface is of fruit colour), fit it better than a
// plane (rms <= max_rms_vs_plane of the plane's) and at most
// max_behind_share of the readings within 0.8 of its silhouette lie behind
// its surface (a fruit there would hide them). The hypotheses are judged
// in the order of their projected centre's distance from the pixel (in
// projected radii), the first accepted is the fruit (nearest_centre; false:
// most inliers first, in a cluster often the neighbour). A caller who names a pixel
// says a fruit is there; the colour of an unripe or shaded fruit among
// leaves need not say so. enabled = false: no_fruit instead.
// See docs/method.md, "A fruit found at the named pixel".
struct RequestSphereConfig {
  bool enabled = true;
  double window_radii = 2.5;
  int iterations = 300;
  int radii = 4;  // evenly over the plausible range; the least-squares refinement finds the fruit's own
  double inlier_m = 0.003, inlier_per_m2 = 0.003;  // stereo noise grows with z^2
  double min_support_disc = 0.1;  // a third-visible fruit shows ~0.1-0.15 of its disc on its sphere (0.15: the former rule)
  double min_colour_share = 0.6;
  double max_rms_vs_plane = 0.7;
  double max_behind_share = 0.1;
  int max_points = 8000;  // 2000 (the former rule) left ~8 readings on a third-visible small fruit
  bool nearest_centre = true;
  // With nearest_centre: the accepted sphere gives way to a later one centred
  // within this many of its projected radii of it (the same fruit at
  // another radius) that explains its readings and more (docs/method.md,
  // "A fruit found at the named pixel"); a sphere smaller than the fruit
  // fits the central cap of its front as well. 0: the first accepted stays
  // (the former rule).
  double concentric_radii = 0.25;
};

// The chosen fruit's visible mask grown on its own surface in the depth
// (fruit_surface_grow.hpp; docs/method.md, "The visible fruit grown on its
// surface"): a sphere of the profile's typical radius (or the visible
// part's half extent, if larger, within the plausible range) fitted to M's
// readings away from its edge (edge_radii; at most max_points), accepted
// when centred behind M and its rms residual is at most max_rms_radii of
// the radius; then the readings within tolerance_radii of the radius (or
// noise_sigmas of the sensor's noise, noise_per_m2 z^2, if more) of its
// surface, on its camera side and inside its silhouette, join M when
// connected to it. enabled = false: M as the colour windows found it.
struct SurfaceGrowConfig {
  bool enabled = true;
  double max_rms_radii = 0.12;
  // or, where the sensor's noise at the sphere's front depth (noise_per_m2
  // z^2) times max_rms_noise_sigmas is more, within that: a far fruit's
  // readings scatter about its surface by more than 0.12 radii. 1.5 x 0.003
  // z^2 is a D435's own noise, 0.08 px z^2 / (383 px x 5 cm) = 0.0042 z^2
  // (docs/method.md, "The visible fruit grown on its surface"). 0:
  // max_rms_radii alone.
  double max_rms_noise_sigmas = 1.5;
  double tolerance_radii = 0.12;
  double noise_per_m2 = 0.003, noise_sigmas = 2.0;
  int max_points = 2000;
  int min_points = 30;
  double edge_radii = 0.15;  // readings this near M's edge (in expected radii) stay out of the fit
  // unless fewer than min_points lie inside: then every reading of M enters
  // the fit, when there are at least sliver_min_points (a visible sliver
  // between occluders has no inside; 0: no growth then).
  int sliver_min_points = 10;
  // Inside an opaque sphere's silhouette every reading lies on its surface
  // or in front of it: readings on the surface join M also when connected to
  // it only through readings in front of the surface (a branch or leaf
  // across the fruit) or holes, within the silhouette. false: only what
  // touches M through the surface itself. A reading so joined must lie
  // where its ray meets the sphere (within the tolerance along the ray;
  // near the rim the surface runs along the ray, so a distance to the
  // surface holds almost any depth there).
  bool bridge_occluders = true;
  double bridge_ray_tolerance = 1;  // that tolerance, in the surface's (tolerance_radii or the noise)
  // Other candidates' pixels never join M, except those of a candidate that
  // shares over half of the smaller of the two masks with M: the same fruit
  // found twice (the depth sphere at a named pixel and the colour blob
  // around it), whose pixels on M's sphere are M's. false: every other
  // candidate's pixels stay out.
  bool same_fruit_joins = true;
};

// Thin appendages of the visible fruit (fruit_appendages.hpp): an opening
// with a disc of disc_diameters of the expected diameter at the fruit's
// depth, kept when at least min_kept_share of M survives; M's pixels within
// corner_reach_radii of the disc's radius of the opened body stay.
struct AppendageConfig {
  double disc_diameters = 0.3;  // 0: no pruning
  double min_kept_share = 0.6;
  double corner_reach_radii = 0.5;
  // A thin piece stays unless more than this share of it lies beyond the
  // largest plausible fruit radius of the body's centre (negative: every thin piece goes).
  double max_outside_share = 0.1;
};

// Sec. IV-A, partial fruit segmentation in HSV. OpenCV's HSV ranges: H in
// [0, 180), S and V in [0, 255]. The hue window of a profile bounds where the
// histogram peak is searched; the final thresholds come from the histogram
// (peak +- the width at which the histogram falls to `valley_fraction` of the
// peak), so that they follow the lighting.
struct FruitProfile {
  double hue_lo = 0, hue_hi = 180;  // search window; lo > hi wraps through 0 (red)
  double max_hue_half_width = 12;   // clamp of the histogram-derived half width
  double hue_slack = 1;             // bins added beyond the valley (2-3 measured worse on benchmarks/scenes)
  double sat_min = 90;              // floor of the saturation threshold
  double val_min = 35;              // floor of the value threshold
  double diameter_m = 0.075;        // typical diameter, a prior for ROI and merging
  double min_diameter_m = 0.055, max_diameter_m = 0.100;  // plausible diameters (caliper, across the view)
};

// The profiles' defaults, field by field. Floors are low so that shaded and
// backlit fruit (dark, less saturated) stay in; the histogram then raises
// the saturation threshold per image.
inline FruitProfile default_apple_profile() {  // red to green-red (hue wraps through 0)
  FruitProfile p;
  p.hue_lo = 168, p.hue_hi = 11, p.max_hue_half_width = 14, p.hue_slack = 1;
  p.sat_min = 70, p.val_min = 20, p.diameter_m = 0.075;
  p.min_diameter_m = 0.055, p.max_diameter_m = 0.100;  // dessert and cooking apples
  return p;
}
inline FruitProfile default_lemon_profile() {  // yellow; leaves start above ~34
  FruitProfile p;
  p.hue_lo = 19, p.hue_hi = 34, p.max_hue_half_width = 9, p.hue_slack = 1;
  p.sat_min = 75, p.val_min = 20, p.diameter_m = 0.065;
  p.min_diameter_m = 0.045, p.max_diameter_m = 0.090;  // lemons, across the view (not the long axis)
  return p;
}
inline FruitProfile default_orange_profile() {
  FruitProfile p;
  p.hue_lo = 9, p.hue_hi = 21, p.max_hue_half_width = 9, p.hue_slack = 1;
  p.sat_min = 80, p.val_min = 20, p.diameter_m = 0.075;
  p.min_diameter_m = 0.055, p.max_diameter_m = 0.110;  // mandarins to navels
  return p;
}
// Golden and yellow apple cultivars: between the red and the green windows
// (hue 11-22 in sun, down to 10 under dusk light) and across the lemon's;
// a ripe colour of its own, its band from the histogram like the red one's.
inline FruitProfile default_apple_yellow_profile() {
  FruitProfile p = default_apple_profile();
  p.hue_lo = 11, p.hue_hi = 34, p.max_hue_half_width = 9, p.hue_slack = 1;
  p.sat_min = 75;
  return p;
}
// Green and yellow cultivars and unripe fruit: a hue window shared with
// leaves, so candidates of these profiles must also show a fruit's shape
// in the depth (fruit_shape.hpp).
inline FruitProfile default_green_profile(double diameter_m, double min_d, double max_d) {
  FruitProfile p;
  p.hue_lo = 22, p.hue_hi = 60, p.max_hue_half_width = 10, p.hue_slack = 1;
  p.sat_min = 60, p.val_min = 20, p.diameter_m = diameter_m;
  p.min_diameter_m = min_d, p.max_diameter_m = max_d;
  return p;
}

// Shape evidence of a candidate (fruit_shape.hpp); sizes relative to the
// profile's plausible diameters, so they hold for any camera.
struct FruitShapeConfig {
  // A ripe-coloured candidate whose depth is flat, concave or a sphere larger
  // than any fruit is dropped. Off by default: on benchmarks/scenes it drops
  // real targets (completion IoU 0.61 -> 0.51), see docs/method.md.
  bool reject_non_spheres = false;
  // Whatever reject_non_spheres says, a ripe-coloured candidate whose depth
  // a plane fits better than the fruit's sphere does (the sphere's RMS over
  // flat_sphere_vs_plane times the best plane's) is dropped: lit bark and
  // stems fall in the ripe windows and are flat or a thin cylinder, and a
  // fruit's visible part, however noisy, never fits a plane that much
  // better (docs/method.md, "Ripe-coloured blobs that are flat"). 0: off.
  // Only judged when depth reads on flat_min_readings_share of the part.
  double flat_sphere_vs_plane = 1.5;
  double flat_min_readings_share = 0.5;
  double min_support_disc = 0.3;   // judged only when the visible part covers this share of the expected disc
  int min_points = 40;             // and has this many depth readings (subsampled)
  double sphere_radius_lo = 0.5;   // fitted radius at least this times the smallest plausible radius
  double sphere_radius_hi = 1.8;   // and at most this times the largest
  double max_rms_radii = 0.15;     // RMS distance to the sphere, in fitted radii;
  // or, far away, within the depth noise at the fruit's depth (a stereo
  // camera's grows with z^2: at 1.3 m a 3 cm radius is within the noise of
  // 0.15 radii) when the sphere's RMS is at most noisy_sphere_vs_plane of the
  // best plane's and its centre lies at least noisy_min_bulge_radii radii
  // behind the visible part's median depth (a whole front half: 0.7; a
  // noisy flat patch fits a small sphere centred on itself). 0: radii only.
  double rms_noise_per_m2 = 0.004;
  double noisy_sphere_vs_plane = 0.7;
  double noisy_min_bulge_radii = 0.25;
  double min_solidity = 0.85;      // green candidates: area / convex hull area
  // or at least clear_sphere_min_solidity when the depth is clearly a
  // sphere: its RMS at most clear_sphere_vs_plane of the best plane's (a
  // fruit cut by a leaf or branch into a crescent or pieces has a low
  // solidity, and a leaf clump no such sphere). clear_sphere_vs_plane = 0:
  // min_solidity alone (and no fruit found by votes alone, vote_seeds).
  double clear_sphere_vs_plane = 0.3;
  double clear_sphere_min_solidity = 0.4;
  // Green and yellow candidates are found as spheres in the depth, not as
  // hue blobs (leaves share the hue and touch the fruit): a pixel of the
  // colour window is a fruit's front when, on a ring of seed_ring_radii R
  // around it (R the expected radius at its depth), at least
  // seed_min_ring_share of the ring lies on the same surface (colour window,
  // depth within [-0.15 R, +0.9 R] of it), so does seed_min_surface_share of
  // the ring points not hidden by something nearer, and that surface recedes by
  // seed_bulge_lo..seed_bulge_hi R on average (a sphere: 0.2 R at 0.6 R).
  // The fruit is then the colour window's pixels within seed_disc_radii R of
  // the seed and less than a radius behind it. false: the hue blobs as the
  // ripe colours.
  bool sphere_seeds = true;
  // Beside the sphere seeds, the blobs of the window's smaller hue modes (a
  // fruit of its own hue among the leaves, whose mode is the window's main
  // one): modes whose valleys fall below hue_mode_valley of their height, at
  // most hue_modes_max. false: the seeds alone.
  bool hue_modes = true;
  double hue_mode_valley = 0.5;
  int hue_modes_max = 2;
  double seed_ring_radii = 0.6;
  double seed_min_ring_share = 0.4;
  double seed_min_surface_share = 0.75;
  double seed_bulge_lo = 0.08, seed_bulge_hi = 0.5;
  double seed_disc_radii = 1.15;
  // and on a ring of seed_outer_ring_radii R the surface recedes by at least
  // seed_min_curvature R more than on the first (curved, not a tilted or
  // folded leaf); at most seed_max seeds (the best ring shares) per window.
  double seed_outer_ring_radii = 0.85;
  double seed_min_curvature = 0.1;
  int seed_max = 8;
  // Beside those seeds, spheres found by their normals' votes
  // (voted_sphere_seeds in fruit_shape.hpp), so that a fruit whose front a
  // leaf or branch hides is found from what shows of it: each pixel votes
  // one radius R behind it along its normal (from the depth
  // vote_baseline_radii R to either side); votes are counted in cubes of
  // vote_cell_radii R, three cubes across. A centre holding at least
  // vote_min_disc_share of the expected disc's pixels is a seed when its
  // voters' mean normal is shorter than vote_max_normal_coherence (curved,
  // not a plane), they cast vote_min_purity of the votes from its disc (the
  // pixels within R of its projection and [-0.3 R, +R] of its front's depth:
  // noise on a far surface or a leaf's fold puts a few votes anywhere), and
  // their own radius (Cov(p, n) / Var(n)) lies within vote_radius_lo x the
  // profile's smallest and vote_radius_hi x its largest radius. A fruit
  // found by votes alone must be clearly a sphere (clear_sphere_vs_plane).
  // false: the ring seeds alone.
  bool vote_seeds = true;
  double vote_baseline_radii = 0.25;
  double vote_cell_radii = 0.25;
  double vote_min_disc_share = 0.08;
  double vote_max_normal_coherence = 0.95;
  double vote_min_purity = 0.4;
  double vote_radius_lo = 0.7, vote_radius_hi = 1.3;
};

// Touching fruit split into one candidate each (fruit_split.hpp). Sizes are
// relative to the expected fruit radius R at the blob's depth (profile
// diameter, depth and focal length), so they hold for any camera.
struct FruitSplitConfig {
  bool enabled = true;                 // false: a cluster wider than a fruit is dropped (the paper's blob)
  double max_cluster_vs_diameter = 5.5;  // wider blobs are no cluster of fruit either
  double min_core_radii = 0.35;        // a marker's distance-transform depth, in R
  double peak_window_radii = 0.6;      // maxima closer than this (in R) are one marker
  double merge_neck_ratio = 0.75;      // neighbours whose neck is this wide (vs the smaller peak) merge
  double depth_edge_radii = 0.3;       // depth steps between neighbouring pixels above this (in R) cut
  // and above this times z^2 (m): a stereo camera's depth noise grows with
  // z^2 (D435-like frames: 99% of neighbour steps on one fruit below
  // 0.0075 z^2); 0 = the fixed step alone (neighbour noise then cuts a fruit
  // beyond about 1.2 m into pieces).
  double depth_noise_per_m2 = 0.012;
  double min_part_area_disc = 0.08;    // parts smaller than this share of the expected disc are dropped
};

struct FruitSegmentationConfig {
  FruitProfile apple = default_apple_profile();
  FruitProfile lemon = default_lemon_profile();
  FruitProfile orange = default_orange_profile();
  // Green/yellow windows per type; without a requested type only the apple
  // one is searched (a green sphere of fruit size is taken for an apple).
  FruitProfile apple_green = default_green_profile(0.075, 0.055, 0.100);
  FruitProfile lemon_green = default_green_profile(0.065, 0.045, 0.090);
  FruitProfile orange_green = default_green_profile(0.075, 0.055, 0.110);
  bool green_cultivars = true;      // false: ripe colours only (the paper's single HSV window)
  // With the apple type requested, its yellow window is searched too
  // (golden cultivars); without a type the lemon and orange windows cover
  // those hues. false: red and green apples only.
  FruitProfile apple_yellow = default_apple_yellow_profile();
  bool yellow_cultivars = true;
  double valley_fraction = 0.15;    // histogram level that ends the fruit's hue band
  double adaptive_sat_fraction = 0.45;  // S threshold = max(sat_min, this * S median of hue band)
  // Otsu's split of the in-band saturations is used only when the two modes
  // are this far apart (S units) and the upper one holds this share.
  double otsu_min_mode_gap = 60;
  double otsu_min_upper_share = 0.1;
  // Smaller blobs are noise, not fruit: the larger of a floor (below it no
  // shape can be judged) and a share of the expected fruit disc at the
  // blob's depth (diameter_m * fx / z), so that it holds for any camera.
  int min_blob_area_px = 30;
  double min_blob_disc_fraction = 0.04;
  double min_piece_area_fraction = 0.25;  // pieces down to this share of the minimum blob area may join a fruit
  double search_focal_px = 300;     // blobs are searched on an image scaled to about this focal length
  // Fruit-coloured pixels without a depth reading stay in the mask when
  // within this share of the expected diameter of fruit pixels with one
  // Off by default (every pixel without a reading dropped, as before): on
  // benchmarks/scenes it lets non-fruit pixels in (size MAPE 0.09 -> 0.15).
  bool keep_depth_holes = false;
  // A ripe-coloured fruit without depth (nearer than a time-of-flight
  // camera's 0.5 m, outside its depth field of view, dark or shiny skin):
  // when the search with depth finds no fruit (auto) or none at the named
  // pixel, the search is run again taking blobs with readings on less than
  // min_depth_coverage of them (none, or a few of the background through a
  // gap) as fruit at the depth their size gives (the profile's typical
  // diameter). false: no_fruit.
  bool depthless_fallback = true;
  // That depth is where the typical diameter spans the blob's box as the
  // camera sees it, by the angle between the rays through its edges (a
  // fruit off the optical axis, as at the edge of a wide camera or in a
  // crop of one, images stretched); false: its pixel side over fx, as on
  // the axis (docs/method.md, "Fruit without depth").
  bool depthless_angular_size = true;
  // In that search, a piece of a green window (green and yellow cultivars,
  // unripe fruit) with too few readings for its depth's sphere to tell it
  // from leaves counts too when its outline is a fruit's (docs/method.md,
  // "Green fruit without depth"): cut to its largest inscribed disc times
  // depthless_green_disc_radii (a touching neighbour or leaf shares the
  // window), it must end within depthless_green_rim_radii of that disc's
  // radius on at least depthless_green_min_rim_share of the directions from
  // its centre (a leaf or a leaf mass goes on past it), and the cut piece
  // must be convex (solidity at least depthless_green_min_solidity) and
  // round (rotated box at most depthless_green_max_aspect long for its
  // width). false: green windows stay out of the search without depth.
  bool depthless_green = true;
  double depthless_green_disc_radii = 1.15;
  double depthless_green_rim_radii = 1.3;
  double depthless_green_min_rim_share = 0.7;
  double depthless_green_min_solidity = 0.9;
  double depthless_green_max_aspect = 1.4;
  // The readings that leave a green piece to the search with depth are
  // counted over its largest inscribed disc (the fruit, if any), not the
  // whole piece: a green apple too near for the sensor touches leaves or a
  // background of its hue that have readings. false: over the whole piece.
  bool depthless_green_core_coverage = true;
  // A green-window candidate is the ripe-coloured one it shares over half
  // of the smaller one's pixels with; false: whose box overlaps its box by
  // half of the smaller box (a ripe blob in a corner of its box took it).
  bool green_covered_by_pixels = true;
  // Set by the pipeline for that second search only; not a key of the file.
  bool depthless_pass = false;
  double hole_reach_diameters = 0.08;
  // When every search finds no fruit (auto) or none at the named pixel, one
  // more with every profile's value floor divided by the gain by which the
  // value normalisation of `colour_constancy` would brighten the frame (an
  // underexposed frame; docs/method.md, "Dark frames"). false: no_fruit.
  bool dark_search = true;
  double min_depth_coverage = 0.2;  // share of a piece with a depth reading; less is colour without depth
  double max_piece_vs_diameter = 1.6;   // a piece wider than this times the expected diameter is no fruit
  double max_merged_vs_diameter = 1.25; // merged pieces stay within this times the expected diameter
  double centrality_sigma_diagonal = 0.35;  // centrality falls off over this share of the image diagonal
  double max_hole_fraction = 0.03;  // holes (highlights) below this share of the blob are filled
  double min_fill_ratio = 0.3;      // blob area / bbox area: fruit pieces are compact
  int max_candidates = 4;           // fruits whose occlusion is estimated for the target choice
  int open_kernel_px = 3;           // morphological opening before blob extraction
  double merge_depth_m = 0.04;      // blobs of one fruit cut by an occluder: depth within this
  double min_depth_m = 0.1, max_depth_m = 3.0;  // valid fruit depth range
  // A requested target (target_px) is searched in a window of this many of
  // the largest plausible fruit diameters at the request's depth, so that
  // the hue histograms are those of the fruit there and not of the whole
  // frame (leaves, sky, other fruit). 0: the whole frame, as the automatic
  // search (the printed rule: one histogram per image).
  double request_window_diameters = 3.0;
  // A requested pixel that no fruit of the frame search holds is searched in
  // that window before a neighbour within one radius is taken: the fruit
  // that holds the pixel is the one named. false: the frame's nearest first.
  bool request_contained_first = true;
  // With it, a fruit-sized sphere in the depth at the pixel (request_sphere)
  // also comes before a neighbour beside the pixel.
  bool request_sphere_first = true;
  // A fruit that holds the named pixel but is a strip, its visible part at
  // least this many times as long (its rotated box's long side) as it is
  // wide (its largest inscribed disc), comes after the window's fruits and
  // the sphere at the pixel, as a neighbour at distance 0: light-brown bark
  // in the orange or lemon window on a branch across the named fruit's
  // centre, where a fruit's own part, even a crescent, is at most about
  // four times as long as wide (docs/method.md, "A fruit found at the named
  // pixel"). 0: it comes first, as any fruit holding the pixel.
  double request_strip_elongation = 5.0;
  // When the search finds no fruit (auto, after the depthless search) or
  // none at a named pixel, it runs once more with every profile's
  // saturation floor times this: a fruit against a bright sky, under
  // veiling glare, reads paler than any ripe floor (docs/method.md, "Pale
  // fruit"). 1 or 0: no such search.
  double pale_sat_floor_scale = 0.5;
  FruitSplitConfig split;
  FruitShapeConfig shape;
  RequestSphereConfig request_sphere;
  SurfaceGrowConfig surface_grow;
  AppendageConfig appendages;
};

// Eq. (crop) and the map r: a square ROI centred on the segmented fruit.
struct RoiConfig {
  int d_roi_px = 0;             // fixed side; 0 = adaptive: scale * max(visible bbox, prior diameter)
  double adaptive_scale = 2.2;  // Hypothesis 1: the whole fruit must fit in the ROI
  int min_side_px = 56;         // never smaller than the network input
  int net_side_px = 56;         // the U-Net input of Sec. IV-B
};

// Hypothesis 2: the geometric completion fits an ellipse to the fruit's own
// silhouette boundary, leaving out the part it shares with an occluder.
struct EllipseCompletionConfig {
  // Contour points this close to an occluder are shared boundary: this share
  // of the expected fruit diameter, or occluder_margin_px when it is unknown.
  double occluder_margin_diameters = 0.04;
  int occluder_margin_px = 3;
  int min_visible_area_px = 20;     // smaller visible parts are not completed
  double min_inside_fraction = 0.85;  // a fit must contain this share of the visible pixels
  double min_ellipse_span_deg = 200;  // own boundary around this much of the fit: 5 parameters, else a circle
  int min_boundary_points = 12;     // fewer own-boundary points: fall back to the whole contour
  double max_aspect = 2.2;          // fits more elongated than this are rejected (fruits are not)
  double max_size_vs_prior = 2.0;   // fits larger than this times the prior diameter are rejected
};

// A learnt completion (Sec. IV-B's U-Net) sees only the visible depth, not
// what hides the fruit nor the image border, so on a blob of touching fruit
// or a fruit cut by the frame it can complete a fruit twice the size of any
// real one. When its diameter leaves the profile's plausible range
// (FruitProfile min/max_diameter_m) by more than size_tolerance (a share of
// the bound), the geometric completion of Hypothesis 2 replaces it if that
// one is nearer the range. enabled = false: the estimator's mask as it is.
// See docs/method.md, "Completion size guard".
struct CompletionGuardConfig {
  bool enabled = true;
  double size_tolerance = 0.0;  // 0.1 measured worse (docs/method.md, "Completion size guard")
};

// After the completion of Sec. IV-B: the completed mask widened to the
// silhouette of the depth sphere through the visible fruit, when that
// sphere fits much better than a plane and has a fruit's radius, and cut
// beyond a wider one (sphere_completion.hpp; docs/method.md, "The depth
// sphere's silhouette"). Lemons are no spheres: off for them unless
// `lemons`. enabled = false: the estimator's mask as it is.
struct SphereCompletionConfig {
  bool enabled = true;
  bool lemons = false;
  double max_rms_vs_plane = 0.25;
  int min_points = 30;
  double min_radius_share = 0.8;  // of the profile's smallest radius
  double max_radius_share = 1.0;  // of its largest
  // The estimator's mask beyond the silhouette of a sphere this many times
  // the fitted radius is cut (an over-grown completion); 0: kept. The cut
  // asks less of the fit (rms at most trim_max_rms_vs_plane of the plane's):
  // a neighbour's strip in the visible mask spoils the fit's rms, and the
  // cut only takes what lies well beyond the fruit.
  double trim_radius_share = 1.2;
  double trim_max_rms_vs_plane = 0.5;
};

// Sec. IV-B, after the completion: a pixel outside the visible fruit whose
// depth reading lies behind the fruit (beyond its median visible depth by
// margin_radii fruit radii plus noise_per_m2 z^2) shows what is behind the
// fruit, so the fruit does not cover it; it is taken out of the completed
// mask. Pixels without a reading and pixels of occluders stay. enabled =
// false: the estimator's mask as it is. See docs/method.md, "Free space".
struct FreeSpaceConfig {
  bool enabled = true;
  double margin_radii = 1.0;
  double noise_per_m2 = 0.012;
};

// What stands in front of the fruit inside the ROI (the occluder mask the
// completion leaves out of its fit, Hypothesis 2).
struct OccluderMaskConfig {
  double depth_margin_radii = 0.5;  // nearer than the fruit's depth plus this many fruit radii
  // Depth holes take the nearest non-fruit reading within a window of this
  // share of the expected fruit diameter (at least 3 px).
  double hole_fill_diameters = 0.12;
};

// Sec. V-A: occlusion ratio and view gradient O_f.
struct ViewGradientConfig {
  double r_o = 0.10;  // not given in the paper; 0.1 separates the fit noise of a whole fruit
};

// Colour constancy before the colour thresholds (colour_constancy.hpp; not
// in the paper, whose fixed HSV windows fail under dusk light, exposure
// changes and colour casts; enabled = false restores the printed rule).
struct ColourConstancyConfig {
  bool enabled = true;
  // Shades of gray: off by default. Orchard frames are mostly leaves, so the
  // gray-world family reads the foliage's green as the illuminant and turns
  // leaves grey and bark red: measured on benchmarks/scenes, line recall
  // 0.66 -> 0.08 (p = 6), 0.29 (p = 20), 0.34 (p = 60).
  bool white_balance = false;
  double minkowski_p = 6;        // Finlayson and Trezzi's best p on their data sets
  double value_percentile = 0.97;  // this share of pixels at or below value_target (0 = no normalisation)
  double value_target = 180;     // measured: 180 keeps benchmarks/scenes' recall, 210 lowers precision
  double max_gain = 4;           // gains clamp to [1/max_gain, max_gain] (2 EV)
};

// Sec. V-B: branch segmentation in HSV (bark: brown to grey, not saturated)
// and the 2D Hough transform with removal of similar lines.
struct BranchSegmentationConfig {
  double sat_max = 150;           // bark is less saturated than fruit
  double val_min = 12, val_max = 200;
  double leaf_hue_lo = 30, leaf_hue_hi = 95, leaf_sat_min = 60;  // green leaves are not branch
  double max_depth_behind_fruit_m = 0.6;  // ignore background beyond fruit depth + this
  int open_kernel_px = 3;
  // Fruit candidates other than the target are kept out of the branch mask
  // only when fruit-shaped (docs/method.md, "Fruit kept out of the branch
  // mask"): their largest inscribed disc spans at least this share of the
  // fruit's expected diameter at their depth. The orange and lemon windows
  // hold light-brown bark, whose blobs along a branch are thin. 0: every
  // candidate is kept out.
  double fruit_min_inscribed_diameters = 0.4;
  // The branch stages (this segmentation, the depth ridges, both Hough
  // transforms, the line checks) run on the frame scaled down to this mean
  // focal length when its own is longer (docs/method.md, "Branches at a
  // working resolution"): their thresholds were measured at a D435's 640x480
  // (615 px), and a 1920x1080 frame (917 px) only adds work. 0: the frame's
  // full resolution.
  double work_focal_px = 620;
};

// Branch pixels from depth geometry beside the colour rule (branch_depth.hpp;
// not in the paper, whose bark colour window finds nothing at dusk, on a
// bark-coloured background or against the light). enabled = false restores
// the printed colour-only rule.
struct BranchDepthConfig {
  bool enabled = true;
  // Side offsets (m) at which both sides must lie behind the pixel: about
  // 1.3 and 2.7 times the radius of the thin (1.5 cm) branches a push moves.
  double offset_near_m = 0.02, offset_far_m = 0.04;
  double margin_m = 0.02;       // a side is behind when this much deeper
  double margin_per_m2 = 0.005; // plus this times z^2 (stereo depth noise grows with z^2)
  bool median_filter = true;    // 5x5 median of the depth before the test (speckle)
  bool holes_are_far = true;    // a side without a depth reading (sky, out of range) counts as behind
  bool exclude_leaf_colour = true;  // ridge pixels in branch.leaf_* (green leaves) are not branch
  double max_width_m = 0.05;    // pieces wider (twice the inscribed radius) are no branch a push moves, nor fruit
  double min_elongation = 3;    // piece length (area / width) over width: leaves and fruit are compact
  double min_length_m = 0.04;   // shorter pieces are noise
  int open_kernel_px = 3;
  // Colour pixels are kept only near depth evidence: within this many metres
  // (image distance at their depth) of a depth-branch pixel, so that a
  // bark-coloured background wall is not branch. 0 = colour pixels kept as
  // the colour rule gives them (union).
  double colour_support_m = 0.0;
  // The colour rule's pixels in parts wider than max_width_m are dropped too
  // (a bark-coloured trunk, wall or ground behind the tree). false: kept.
  // (The whole shape test on them, elongation too, measured worse: recall
  // 0.70 -> 0.66 on benchmarks/scenes.)
  bool colour_max_width = true;
};

struct Hough2DConfig {
  double rho_res_px = 1.0;
  double theta_res_rad = 0.0174533;  // 1 degree
  int threshold = 20;
  double min_length_px = 25;  // short: a curved branch is a chain of short straight pieces
  // Measured on the coverage metric (docs/format.md) with the depth-ridge
  // mask: 16 bridges leaves across a branch (benchmarks/scenes recall 0.68 ->
  // 0.70 with hough3d.min_length_m 0.06; 8 was the earlier value).
  double max_gap_px = 16;
  // The pixel lengths and votes above (min_length_px, max_gap_px, rho_th_px,
  // threshold) hold for an image this wide and scale with the frame's width,
  // so that a 1280-px frame is treated as a 640-px one. 0: taken as they are.
  double reference_width_px = 640;
  double rho_th_px = 25;             // paper, Sec. VII (15-25 in other scenes)
  double theta_th_rad = 0.5235988;   // pi/6, paper Sec. VII
  // Similar lines are one branch only when their strips touch (docs/method.md,
  // "Similar lines side by side"): two thin branches 20-30 px apart are
  // within rho_th_px and were merged into one. false: the printed rule.
  bool similar_strips_touch = true;
  int max_segments = 40;             // longest kept; bounds the 3D stage's work
  // The ridge the Hough runs on: the distance transform's near-maxima at
  // least a pixel inside the half-resolution mask, and, away from thick
  // parts, those of thin parts too, so that a twig one or two pixels wide
  // there (5-10 mm at 1 m) has a connected ridge (docs/method.md, "Thin
  // branches' ridges"). false: the first alone; cv::DIST_L2's 3x3 mask gives
  // 0.955 beside the edge, so a thin twig kept its odd diagonal pixels, a
  // dotted line HoughLinesP does not join.
  bool thin_ridges = true;
};

// Algorithm 1: the 3D extension of the Hough transform.
struct Hough3DConfig {
  double d_pi_m = 0.012;           // keep branch points within this of the plane Pi
  double extent_margin_px = 10;    // and whose projection falls along the 2D segment, this far beyond its ends,
  // or, when > 0, this far in metres at each point's own depth (f / z; any
  // camera, and a near branch split into short 2D pieces still reaches its
  // neighbours' points); 0: extent_margin_px, the fixed pixel margin.
  double extent_margin_m = 0.02;
  double cell_m = 0.005;           // the in-plane raster ("new 2D image") cell
  int threshold = 6;               // second Hough votes, in cells
  // Measured on the coverage metric: 0.03 let short pieces of background
  // texture through (benchmarks/scenes precision 0.81; 0.06: 0.95, recall
  // 0.71 -> 0.70 with hough2d.max_gap_px 16).
  double min_length_m = 0.06;
  // A shorter line (at least short_min_length_m) is kept when it continues
  // a kept line across an occluder: parallel within short_max_angle_rad,
  // both its ends within short_max_offset_m of that line, and its nearer
  // end within short_max_gap_m of that line's extent (docs/method.md,
  // "Short pieces of a branch behind an occluder"). 0: no short line kept.
  double short_min_length_m = 0.03;
  double short_max_angle_rad = 0.17;  // ~10 degrees
  double short_max_offset_m = 0.025;
  double short_max_gap_m = 0.20;      // a fruit or a few leaves across the branch
  double max_gap_m = 0.02;
  int point_stride = 2;            // every 2nd pixel in u and v: 4x faster, same accuracy
  double merge_angle_rad = 0.17;   // 3D duplicates: within ~10 degrees and
  double merge_dist_m = 0.02;      // this distance between the lines
  bool offset_to_axis = true;      // move the front-surface line back by the branch radius
  // Refinement of each raster line on the in-plane points (not in the
  // paper, which stops at the raster's Hough): the longest raster lines
  // first, at most this many per plane (a plane holds one to three branches,
  // Hough gives a few lines per branch strip);
  int max_raster_lines = 12;
  double refine_band_m = 0.01;     // points within max(2 cells, this) of a raster line are its own
  // A raster line on an already refined line is skipped only when its middle
  // lies within that line's extent (plus max_gap_m); false: anywhere along
  // the infinite line, which lost a branch's collinear continuation.
  bool seen_within_extent = true;
  // Lines 8-9 repeated on the points no refined line explains, up to this
  // many times (1: the paper's single raster Hough): OpenCV's probabilistic
  // Hough clears the pixels of walks too short to be lines, and a short
  // piece beside a long one could vanish from a single pass.
  int raster_passes = 3;
  int min_refine_points = 4;       // fewer: no line is fitted
};

// The depth check of every 3D line, whichever estimator found it
// (line_support.hpp; docs/method.md, "Lines that stand out"; not in the
// paper): a branch stands in front of what is behind it, so along a line
// found on a flat surface (a trunk, a wall, a leaf, a fruit) the depth on
// both sides is not behind the line. A sample of the line (every
// sample_step_m) stands out when, at a side offset (metric, at its depth)
// of offset_near_m or offset_far_m, the depth on BOTH sides is deeper than
// the line's by margin_m + margin_per_m2 z^2, or has no reading. Samples
// hidden behind something nearer than the line (by on_line_m), or without
// depth, tell nothing. A line is kept when at least min_share of the
// samples that tell stand out. enabled = false keeps every line.
struct LineSupportConfig {
  bool enabled = true;
  double sample_step_m = 0.01;
  double offset_near_m = 0.02, offset_far_m = 0.03;
  double margin_m = 0.02;
  double margin_per_m2 = 0.005;
  double on_line_m = 0.05;  // the depth at a sample within this of the line: the line is seen there
  // Each side reads the median of nine readings spanning a square of this
  // half side (metric, at the sample's depth), missing when fewer than half
  // have a reading: single dropped readings on a dim surface are no gap
  // behind the line. 0: the one pixel.
  double side_window_m = 0.005;
  double min_share = 0.2;
  // A side nearer than the line by the margin is something in front beside
  // the branch (a thicker branch it runs behind, a leaf over it), not the
  // surface the line lies on, and counts as standing out like a side behind.
  // false: only a side behind counts (a twig beside a nearer branch failed).
  bool nearer_side_counts = true;
  // A side without a reading is probed further out along the normal, at
  // 1 + k * dropout_probe_step times its offset (k = 1..dropout_probes); when
  // at least dropout_min_readings probes read and all lie within the margin
  // of the line's depth, the hole is a dropout on the surface the line lies
  // on (a dark trunk at dusk), and the sample stands out only if the other
  // side reads behind the line. 0 probes: a hole always counts as behind.
  int dropout_probes = 6;
  double dropout_probe_step = 0.5;
  int dropout_min_readings = 3;
};

// Lines across a branch (line_crossing.hpp; docs/method.md, "Lines across a
// branch"; not in the paper): after the depth check, a line with at least
// min_share of its samples (every sample_step_m) within band_m of a longer
// kept line, in a direction more than min_angle_rad from it, crosses that
// branch and is dropped. band_m is about a branch's radius plus the 3D
// lines' scatter about its axis; min_angle_rad, 15 degrees, is where two
// lines stop being one branch's (the 3D duplicates merge within
// hough3d.merge_angle_rad). enabled = false keeps every line.
struct LineCrossingConfig {
  bool enabled = true;
  double band_m = 0.02;
  double min_share = 0.5;
  double min_angle_rad = 0.26;
  double sample_step_m = 0.01;  // <= 0: 0.01; under 0.001: 0.001
};

// The RANSAC line baseline beside Algorithm 1 (src/pcl_lines/, "lines":
// "ransac"): the branch points as a cloud, a voxel grid, then lines by
// pcl::SACSegmentation (SACMODEL_LINE) extracted one after the other, each
// inlier set cut into segments at its gaps. Not in the paper: the standard
// alternative a user would reach for, measured against it.
struct RansacLinesConfig {
  int point_stride = 2;            // as hough3d.point_stride
  double voxel_m = 0.005;          // voxel-grid leaf: about the in-plane raster cell
  double inlier_dist_m = 0.012;    // as hough3d.d_pi_m: a branch's front surface is within a radius of its line
  int max_iterations = 300;        // RANSAC iterations per line
  int max_lines = 16;              // lines extracted per frame
  int min_inliers = 12;            // a line needs this many voxels (6 cm of branch at 5 mm)
  double max_gap_m = 0.02;         // as hough3d.max_gap_m: inliers further apart are two segments
  double min_length_m = 0.03;      // as hough3d.min_length_m
  int min_segment_points = 6;      // a piece with fewer voxels is dropped
  // At most this many voxels enter RANSAC (a seeded random subsample), so
  // that a large mask's time stays bounded; 0 = no cap. Lines are found at
  // the same relative inlier density, so min_inliers and min_segment_points
  // scale by the kept share.
  int max_points = 4000;
};

// Sec. VI-A: the view frustum (elliptical cone from the camera to the fruit)
// and Algorithm 2.
struct LineDecisionConfig {
  // The printed cone has the fruit's full width and height as semi-axes; we
  // use half the estimated size times this margin (1 = the fruit's outline).
  double frustum_margin = 1.0;
  double d_v_m = 0.05;  // not given in the paper
  // Departure from Algorithm 2 (0 = the paper's rule): the score is
  // gamma / (pi/2) + distance_weight * dist(l, V) / d_V, so that among lines
  // almost as perpendicular, one that crosses the frustum beats a near miss.
  double distance_weight = 3.0;  // measured: push plausibility 0.56 -> 0.73 on benchmarks/scenes
  // Departure (0 = Algorithm 2's "in front of the fruit": nearer than its
  // centre): a line's point nearest the frustum must be nearer than the
  // centre by this many of the fruit's radii. Between the front surface and
  // the centre a line near the frustum runs beside the fruit, not in front.
  double front_radii = 0.5;
};

// Sec. VI-B: the push action.
struct PushConfig {
  double tool_angle_rad = 0.7853982;  // pi/4 to the principal axis
  // Where the arm comes from, in the camera frame: the push point on the
  // frustum nearer to it is taken (paper: "closer to the robot"). Default:
  // below and right of the camera, as the BAZAR right arm.
  Eigen::Vector3d robot_base_m{0.25, 0.30, 0.0};
  double min_distance_m = 0.03;  // floor on d_push for tiny visible parts
  // Departure from Sec. VI-B (false = the paper's rule): when O_f points from
  // the fruit towards the far side of the chosen line's image (a noisy O_f
  // for a small hidden part), push along the image vector from the fruit
  // centre to the line instead, so the branch moves away from the fruit.
  bool away_from_fruit = true;
};

// The target among several candidates (target_choice.hpp, pipeline.cpp choose_auto_target): the
// camera is pointed at the fruit of interest and the method is for occluded
// fruit. Not in the paper (one fruit in view), see docs/method.md.
struct TargetChoiceConfig {
  bool occluded_first = false;          // true: the former strict rule (occluded candidates always first)
  double occluded_weight = 2.0;         // score factor of a candidate the completion finds occluded
  double centrality_sigma_diagonal = 0.2;  // centrality of the completed centre, share of the diagonal
  // A candidate's size in the score is at least this share of the profile's
  // disc at its depth: the quick ellipse completes a fruit segmented only in
  // part to that part (docs/method.md, "The expected area in the score").
  // 0: its completed area.
  double min_expected_area = 1.0;
  double border_weight = 0.25;          // score factor of a candidate whose completion reaches the image border
  // Score factor of an occluded candidate whose hidden part a branch line
  // crosses in front of it over branch_min_cross_diameters of its completed
  // size (the method is for fruit a branch hides); 1: the lines do not take
  // part in the choice.
  double branch_weight = 2.0;
  double branch_min_cross_diameters = 0.3;
  // Score factor of a candidate whose visible part holds the image centre
  // pixel: the camera, or a crop around a detection, is aimed at it. 1: no
  // such preference.
  double centre_weight = 4.0;
  // The camera is aimed at the fruit of interest: without a requested
  // target, the central window of this share of the image's width and
  // height is searched again with its own histograms (a frame-wide
  // histogram can be dominated by other fruit or the background), and its
  // fruits join the frame's. 0: the frame-wide search only.
  double centre_window_share = 0.5;
  // And the depth sphere of fruit.request_sphere at the image centre joins
  // them when no candidate holds the centre pixel, with its own support,
  // sample grid and order: no caller has said a fruit is there, so those of
  // fruit.request_sphere's former rule (a lower support took a leaf mass at
  // the centre of a 1920x1080 frame for a fruit; see docs/method.md, "A
  // fruit found at the named pixel").
  bool centre_sphere = true;
  double centre_sphere_min_support_disc = 0.15;
  int centre_sphere_max_points = 2000;
  bool centre_sphere_nearest_centre = false;
  // and a fit clearly better than a plane's: rms at most this share of the
  // plane's (fruit.request_sphere's 0.7 took a leaf clump at the centre for
  // a fruit; docs/method.md, "Target choice").
  double centre_sphere_max_rms_vs_plane = 0.5;
  // And, before it, a ripe-coloured blob of the central window without any
  // depth reading that holds the centre pixel (a fruit nearer than the
  // sensor's minimum range), when no candidate holds it.
  bool centre_depthless = true;
};

struct PipelineConfig {
  FruitSegmentationConfig fruit;
  RoiConfig roi;
  EllipseCompletionConfig ellipse;
  CompletionGuardConfig completion_guard;
  SphereCompletionConfig sphere_completion;
  FreeSpaceConfig free_space;
  OccluderMaskConfig occluder;
  ViewGradientConfig view_gradient;
  ColourConstancyConfig colour_constancy;  // used by the branch segmentation
  BranchSegmentationConfig branch;
  BranchDepthConfig branch_depth;
  Hough2DConfig hough2d;
  Hough3DConfig hough3d;
  LineSupportConfig line_support;
  LineCrossingConfig line_crossing;
  LineDecisionConfig line_decision;
  PushConfig push;
  RansacLinesConfig ransac;
  TargetChoiceConfig target;
  std::optional<FruitType> fruit_type;  // set: only look for this type
  // The 3D line estimator (Sec. V-B); null: the paper's Algorithm 1 with
  // `hough3d`. Set by the CLI from the config's "lines" key.
  std::shared_ptr<const LineEstimator> line_estimator;
  // Set: the caller names the target (e.g. a detector's hit), in image
  // pixels: the fruit whose visible part contains it, or the nearest within
  // one expected fruit radius at that fruit's depth; none: status no_fruit.
  // Unset: the target rule of target_choice.hpp (docs/method.md).
  std::optional<Eigen::Vector2d> target_px;
  bool always_detect_lines = true;  // detect lines even when not occluded (for line recall)
};

}  // namespace pushview
