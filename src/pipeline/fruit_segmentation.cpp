// Sec. IV-A, partial fruit segmentation in HSV (see fruit_segmentation.hpp):
// the blobs of each profile's hue band (fruit_hue_band.hpp), refined at full
// resolution and split into single fruits.
#include "pipeline/fruit_segmentation.hpp"

#include <algorithm>
#include <iterator>
#include <limits>
#include <utility>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipeline/angular_size.hpp"
#include "pipeline/components.hpp"
#include "pipeline/fruit_hue_band.hpp"
#include "pipeline/fruit_shape.hpp"
#include "pipeline/fruit_split.hpp"

namespace pushview {

const FruitProfile& profile_for(const FruitSegmentationConfig& cfg, FruitType t) {
  switch (t) {
    case FruitType::Apple: return cfg.apple;
    case FruitType::Lemon: return cfg.lemon;
    case FruitType::Orange: return cfg.orange;
  }
  return cfg.orange;
}

namespace {

double median_of(std::vector<float>& v) {
  if (v.empty()) return 0.0;
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct Piece {
  int label;
  cv::Rect bbox;
  double area;
  double depth;
  bool cluster;  // wider than one fruit: touching fruits, split at full resolution
  bool depthless = false;  // no reading: depth is the one its size gives (depthless_pass)
};

// Fills holes smaller than a fraction of the blob (specular highlights are
// unsaturated and punch holes into the mask; occluders do not sit inside).
void fill_small_holes(cv::Mat& mask, double max_fraction) {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask.clone(), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
  for (size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] < 0) continue;  // outer contour
    const double hole = cv::contourArea(contours[i]);
    const double outer = cv::contourArea(contours[static_cast<size_t>(hierarchy[i][3])]);
    if (hole < max_fraction * outer) cv::drawContours(mask, contours, static_cast<int>(i), 255, cv::FILLED);
  }
}

}  // namespace

namespace {

constexpr int kRefineMarginSearchPx = 2;  // refinement box margin, in search pixels

// The camera of the search image: every scale-th pixel of the frame (a
// nearest-neighbour resize by an integer factor, so pixel x of it is pixel
// scale x of the frame; intrinsics_at_size maps pixel centres, as an area
// resize does).
Intrinsics search_camera(const Intrinsics& K, int scale) {
  Intrinsics s = K;
  s.width = K.width / scale, s.height = K.height / scale;
  s.fx = K.fx / scale, s.fy = K.fy / scale, s.cx = K.cx / scale, s.cy = K.cy / scale;
  return s;
}

struct Candidate {
  FruitType type;
  HueBand band;
  cv::Mat small_mask;  // the merged pieces, at the search resolution
  cv::Rect small_bbox;
  double score = 0;
  bool cluster = false;  // split into single fruits when refined (fruit_split.hpp)
  const FruitProfile* profile = nullptr;
  double depth_m = 0;    // median depth of its pieces
  bool green = false;    // a green/yellow window shared with leaves: shape evidence required
  // Found as a sphere in the depth (FruitShapeConfig::sphere_seeds): the
  // fruit is the window's pixels within this disc (full-image pixels) and
  // depth range.
  bool disc = false;
  cv::Point2d disc_centre_px;
  double disc_radius_px = 0, z_lo_m = 0, z_hi_m = 0;
  bool depthless = false;  // no reading: depth_m is the one its size gives (depthless_pass)
  bool voted = false;      // its disc's seed came from the normals' votes alone (no ring seed)
};

// The pixels of `mask` inside a disc and a depth range (CV_8UC1 0/255);
// `origin` is the image position of mask(0, 0).
cv::Mat disc_part(const cv::Mat& mask, const cv::Mat& depth_m, const cv::Point2d& centre, double radius,
                  double z_lo, double z_hi, const cv::Point& origin) {
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_8UC1);
  const double r2 = radius * radius;
  for (int r = 0; r < mask.rows; ++r) {
    const uchar* m = mask.ptr<uchar>(r);
    const float* z = depth_m.ptr<float>(r);
    uchar* o = out.ptr<uchar>(r);
    const double dy = r + origin.y - centre.y;
    for (int c = 0; c < mask.cols; ++c) {
      const double dx = c + origin.x - centre.x;
      if (m[c] && z[c] >= z_lo && z[c] <= z_hi && dx * dx + dy * dy <= r2) o[c] = 255;
    }
  }
  return out;
}

// A fruit without a depth reading (fruit.depthless_fallback) is taken to be
// the profile's typical diameter across the larger side of its box.
double depth_from_size(const FruitProfile& p, double f, int side_px, const FruitSegmentationConfig& cfg) {
  return std::clamp(p.diameter_m * f / side_px, cfg.min_depth_m, cfg.max_depth_m);
}

// A refined fruit without depth: the depth at which the profile's typical
// diameter spans its box as the camera sees it (off the optical axis a
// sphere's image is stretched radially by 1/cos, so its larger pixel side
// alone places it too near), or with fruit.depthless_angular_size = false
// across the box's larger side as on the axis.
double depthless_blob_depth(const FruitProfile& p, const Intrinsics& K, const cv::Rect& box,
                            const FruitSegmentationConfig& cfg) {
  if (!cfg.depthless_angular_size) return depth_from_size(p, K.fx, std::max(box.width, box.height), cfg);
  return std::clamp(depth_for_angular_size(p.diameter_m, box, K), cfg.min_depth_m, cfg.max_depth_m);
}

// The smallest blob that can be a fruit at depth z: the floor or a share of
// the expected disc, whichever is larger.
double min_blob_area(const FruitProfile& p, double fx, double z, const FruitSegmentationConfig& cfg) {
  const double d_px = z > 0 ? p.diameter_m * fx / z : 0.0;
  return std::max(double(cfg.min_blob_area_px), cfg.min_blob_disc_fraction * 0.25 * CV_PI * d_px * d_px);
}

std::vector<Candidate> blob_candidates(cv::Mat mask, const HueBand& band, const cv::Mat& hsv, const cv::Mat& depth_m,
                                       const cv::Mat& valid, double fx, int scale, FruitType t,
                                       const FruitProfile& prof, bool green, const FruitSegmentationConfig& cfg);

// The share of 64 rays from `centre` on which component `label` of `labels`
// ends within `radius` (pixels): near 1 for a disc, low for a mass that
// goes on past it. A ray leaving the image is not known to end.
double rim_share(const cv::Mat& labels, int label, const cv::Point2d& centre, double radius) {
  constexpr int kRays = 64;
  int ended = 0;
  for (int k = 0; k < kRays; ++k) {
    const double a = 2 * CV_PI * k / kRays;
    const cv::Point p(static_cast<int>(std::lround(centre.x + radius * std::cos(a))),
                      static_cast<int>(std::lround(centre.y + radius * std::sin(a))));
    const bool inside = p.x >= 0 && p.y >= 0 && p.x < labels.cols && p.y < labels.rows;
    if (inside && labels.at<int>(p) != label) ++ended;
  }
  return double(ended) / kRays;
}

// Two candidates are one fruit when the overlap of their boxes exceeds half
// of the smaller box (the same fruit seen through two profiles).
bool boxes_overlap_by_half(const Candidate& a, const Candidate& b) {
  return (a.small_bbox & b.small_bbox).area() > 0.5 * std::min(a.small_bbox.area(), b.small_bbox.area());
}

// A green candidate is the ripe one with which it shares over half of the
// smaller one's pixels at the search resolution (by_pixels), or with
// by_pixels false whose box overlaps its box by half of the smaller box: a
// ripe blob in a corner of a green disc's box took the disc's fruit
// (fruit.green_covered_by_pixels). Asking the ripe one to cover half of
// the green one alone measured worse ("Variants measured and left out").
bool ripe_covers_green(const Candidate& ripe, const Candidate& green, bool by_pixels) {
  if (!by_pixels || ripe.small_mask.empty() || green.small_mask.empty()) return boxes_overlap_by_half(ripe, green);
  const cv::Rect both = ripe.small_bbox & green.small_bbox;
  if (both.area() == 0) return false;
  const int n_ripe = cv::countNonZero(ripe.small_mask(ripe.small_bbox));
  const int n_green = cv::countNonZero(green.small_mask(green.small_bbox));
  return cv::countNonZero(ripe.small_mask(both) & green.small_mask(both)) > 0.5 * std::min(n_ripe, n_green);
}

// The share of a piece's pixels with a reading (valid), over the whole
// piece, or with core over its largest inscribed disc only: a fruit too
// near for the sensor touching leaves or a background that have readings.
double read_share(const cv::Mat& piece, const cv::Mat& valid, const InscribedDisc& in, bool core) {
  cv::Mat part = piece;
  if (core) {
    part = cv::Mat::zeros(piece.size(), CV_8UC1);
    cv::circle(part, in.centre, static_cast<int>(std::floor(in.radius_px)), 255, cv::FILLED);
    part &= piece;
  }
  const int n = cv::countNonZero(part);
  return n > 0 ? double(cv::countNonZero(part & valid)) / n : 1.0;
}

// The depthless pass on a green window (fruit.depthless_green): each piece
// with too few readings to be judged by its depth gives the largest disc
// inscribed in it (a neighbour or a leaf touching it joins through a neck
// narrower than the fruit), widened by depthless_green_disc_radii, at the
// depth a fruit of the profile's diameter across the disc would have.
std::vector<Candidate> depthless_green_candidates(cv::Mat mask, const HueBand& band, const cv::Mat& valid, double fx,
                                                  int scale, FruitType t, const FruitProfile& prof,
                                                  const FruitSegmentationConfig& cfg) {
  std::vector<Candidate> found;
  if (cfg.open_kernel_px > 1) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::Mat());
  const Components comps = connected_components(mask);
  const double a2 = double(scale) * scale;
  const cv::Point2d img_centre(0.5 * (mask.cols - 1), 0.5 * (mask.rows - 1));
  const double sigma = cfg.centrality_sigma_diagonal * 2.0 * cv::norm(img_centre);
  const cv::Rect img(0, 0, mask.cols, mask.rows);
  for (int l = 1; l < comps.count(); ++l) {
    const ComponentStats& st = comps.stats[static_cast<size_t>(l)];
    if (st.area * a2 < cfg.min_blob_area_px) continue;
    cv::Mat piece = comps.labels(st.box) == l;
    const InscribedDisc in = largest_inscribed_disc(piece);
    const double r_in = in.radius_px;
    if (read_share(piece, valid(st.box), in, cfg.depthless_green_core_coverage) >= cfg.min_depth_coverage)
      continue;  // judged by its depth
    const cv::Point2d c_small(st.box.x + in.centre.x, st.box.y + in.centre.y);
    if (rim_share(comps.labels, l, c_small, cfg.depthless_green_rim_radii * r_in) < cfg.depthless_green_min_rim_share)
      continue;  // the piece goes on past the disc on most sides: a leaf mass, not a fruit's outline
    const double r_disc = cfg.depthless_green_disc_radii * r_in;
    const double z = depth_from_size(prof, fx / scale, static_cast<int>(std::lround(2 * r_in)), cfg);
    Candidate cand{t, band, cv::Mat::zeros(mask.size(), CV_8UC1), cv::Rect(), 0, false, &prof, z, true, false, {}, 0, 0, 0, true};
    cand.disc = true;
    cand.disc_centre_px = cv::Point2d((c_small.x + 0.5) * scale, (c_small.y + 0.5) * scale);
    cand.disc_radius_px = r_disc * scale;
    cand.z_lo_m = -std::numeric_limits<double>::infinity(), cand.z_hi_m = std::numeric_limits<double>::infinity();
    const int ri = static_cast<int>(std::ceil(r_disc));
    const cv::Rect db = cv::Rect(static_cast<int>(c_small.x) - ri, static_cast<int>(c_small.y) - ri, 2 * ri + 1, 2 * ri + 1) & img;
    // The depth range is open: no reading is asked of the disc's pixels.
    const cv::Mat no_depth = cv::Mat::zeros(db.size(), CV_32FC1);
    disc_part(comps.labels(db) == l, no_depth, c_small, r_disc, cand.z_lo_m, cand.z_hi_m, db.tl()).copyTo(cand.small_mask(db));
    const double area = cv::countNonZero(cand.small_mask);
    if (area * a2 < min_blob_area(prof, fx, z, cfg)) continue;
    cand.small_bbox = cv::boundingRect(cand.small_mask);
    const cv::Point2d cc(cand.small_bbox.x + 0.5 * cand.small_bbox.width, cand.small_bbox.y + 0.5 * cand.small_bbox.height);
    const double rr = cv::norm(cc - img_centre);
    cand.score = area * a2 * std::exp(-0.5 * rr * rr / (sigma * sigma));
    found.push_back(std::move(cand));
  }
  return found;
}

// Blob search on one profile at reduced resolution: band, opening, pieces,
// merging of the pieces one occluder cut apart. Returns every fruit found.
std::vector<Candidate> candidates_for(const cv::Mat& hsv, const cv::Mat& depth_m, const cv::Mat& valid,
                                        const Intrinsics& K, int scale, FruitType t, const FruitProfile& prof, bool green,
                                        const FruitSegmentationConfig& cfg) {
  const double fx = K.fx;
  std::vector<Candidate> found;
  std::optional<HueBand> band;
  // Without depth (the depthless pass) a green window's pieces are judged by
  // their outline (depthless_green_candidates, shape_accepts).
  const bool sphere_search = green && cfg.shape.sphere_seeds && !cfg.depthless_pass;
  if (green && (cfg.shape.sphere_seeds || cfg.depthless_pass)) {
    // The whole window: the histogram's peak there is the leaves', and the
    // shape, not the hue, tells the fruit.
    band = HueBand{prof.hue_lo, prof.hue_hi, prof.sat_min, prof.val_min};
  } else {
    band = derive_hue_band(hsv, prof, cfg);
  }
  if (!band) return found;
  cv::Mat mask = band_mask(hsv, *band);
  if (green && cfg.depthless_pass) return depthless_green_candidates(mask, *band, valid, fx, scale, t, prof, cfg);
  const double a2s = double(scale) * scale;
  const cv::Point2d img_centre(0.5 * (hsv.cols - 1), 0.5 * (hsv.rows - 1));
  const double sigma_s = cfg.centrality_sigma_diagonal * 2.0 * cv::norm(img_centre);
  if (sphere_search) {
    // Leaves share the hue and touch the fruit: the fruit is where the
    // window's pixels form a sphere's front in the depth.
    const double f_s = fx / scale;
    const cv::Mat window = mask & valid;
    std::vector<SphereSeed> seeds = depth_sphere_seeds(window, depth_m, f_s, prof.diameter_m, cfg.shape);
    const size_t ring_seeds = seeds.size();
    if (cfg.shape.vote_seeds) {
      // A front hidden by a leaf or branch gives no ring seed; what shows of
      // the fruit still votes for its centre. One seed per fruit.
      for (const SphereSeed& v : voted_sphere_seeds(window, depth_m, search_camera(K, scale), prof, cfg.shape)) {
        bool taken = false;
        for (size_t i = 0; i < ring_seeds; ++i) taken |= cv::norm(seeds[i].px - v.px) < seeds[i].radius_px;
        if (!taken) seeds.push_back(v);
      }
    }
    for (size_t si = 0; si < seeds.size(); ++si) {
      const SphereSeed& seed = seeds[si];
      const double r_m = 0.5 * prof.diameter_m;
      Candidate cand{t, *band, cv::Mat(), cv::Rect(), 0, false, &prof, seed.z_m, green, false, {}, 0, 0, 0};
      cand.disc = true;
      cand.voted = si >= ring_seeds;
      cand.disc_centre_px = cv::Point2d((seed.px.x + 0.5) * scale, (seed.px.y + 0.5) * scale);
      cand.disc_radius_px = cfg.shape.seed_disc_radii * seed.radius_px * scale;
      cand.z_lo_m = seed.z_m - 0.3 * r_m;
      cand.z_hi_m = seed.z_m + 1.0 * r_m;
      const double rs = cfg.shape.seed_disc_radii * seed.radius_px;
      const int ri = static_cast<int>(std::ceil(rs));
      const cv::Rect db = cv::Rect(seed.px.x - ri, seed.px.y - ri, 2 * ri + 1, 2 * ri + 1) & cv::Rect(0, 0, mask.cols, mask.rows);
      cand.small_mask = cv::Mat::zeros(mask.size(), CV_8UC1);
      disc_part(mask(db), depth_m(db), cv::Point2d(seed.px), rs, cand.z_lo_m, cand.z_hi_m, db.tl()).copyTo(cand.small_mask(db));
      const double area = cv::countNonZero(cand.small_mask);
      if (area * a2s < min_blob_area(prof, fx, seed.z_m, cfg)) continue;
      cand.small_bbox = cv::boundingRect(cand.small_mask);
      const cv::Point2d cc(cand.small_bbox.x + 0.5 * cand.small_bbox.width, cand.small_bbox.y + 0.5 * cand.small_bbox.height);
      const double rr = cv::norm(cc - img_centre);
      cand.score = area * a2s * std::exp(-0.5 * rr * rr / (sigma_s * sigma_s));
      found.push_back(std::move(cand));
    }
    // A fruit of its own hue among the leaves (a yellow-green lemon, a
    // golden apple) is a smaller mode of the window's histogram: its blobs
    // too, found as the ripe colours' are (fruit.shape.hue_modes).
    if (cfg.shape.hue_modes)
      for (const HueBand& mode : secondary_hue_bands(hsv, prof, cfg))
        for (auto& c : blob_candidates(band_mask(hsv, mode), mode, hsv, depth_m, valid, fx, scale, t, prof, true, cfg))
          found.push_back(std::move(c));
    return found;
  }
  return blob_candidates(mask, *band, hsv, depth_m, valid, fx, scale, t, prof, green, cfg);
}

// The blob path of candidates_for on one band's mask.
std::vector<Candidate> blob_candidates(cv::Mat mask, const HueBand& band_in, const cv::Mat& hsv, const cv::Mat& depth_m,
                                       const cv::Mat& valid, double fx, int scale, FruitType t,
                                       const FruitProfile& prof, bool green, const FruitSegmentationConfig& cfg) {
  std::vector<Candidate> found;
  const std::optional<HueBand> band = band_in;
  // Leaves share a green fruit's hue: cut the mask where the depth steps,
  // so that a fruit in front of leaves is a blob of its own.
  if (green) mask.setTo(0, depth_edge_mask(mask, depth_m, cfg.split.depth_edge_radii * 0.5 * prof.diameter_m, cfg.split.depth_noise_per_m2));
  if (cfg.open_kernel_px > 1) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::Mat());
  const Components comps = connected_components(mask);
  const cv::Mat& labels = comps.labels;
  const int n = comps.count();
  const double a2 = double(scale) * scale;  // area of one search pixel in image pixels
  const double f_small = fx / scale;
  std::vector<Piece> pieces;
  for (int l = 1; l < n; ++l) {
    const int area = comps.stats[static_cast<size_t>(l)].area;
    if (area * a2 < cfg.min_piece_area_fraction * cfg.min_blob_area_px) continue;  // small pieces may still join a fruit
    const cv::Rect bb = comps.stats[static_cast<size_t>(l)].box;
    std::vector<float> zs;
    for (int r = bb.y; r < bb.y + bb.height; ++r) {
      const int* lr = labels.ptr<int>(r);
      const float* dr = depth_m.ptr<float>(r);
      const uchar* vr = valid.ptr<uchar>(r);
      for (int c = bb.x; c < bb.x + bb.width; ++c)
        if (lr[c] == l && vr[c]) zs.push_back(dr[c]);
    }
    double z_piece = 0;
    bool depthless = false;
    if (zs.size() >= cfg.min_depth_coverage * area) {
      z_piece = median_of(zs);
    } else if (cfg.depthless_pass && !green) {
      // No reading, or too few to be the fruit's own (the background through
      // a gap, a neighbour's edge): at the depth its size gives, as a whole
      // fruit.
      z_piece = depth_from_size(prof, f_small, std::max(bb.width, bb.height), cfg);
      depthless = true;
    } else {
      continue;  // colour without depth: not a reachable fruit
    }
    if (area * a2 < cfg.min_piece_area_fraction * min_blob_area(prof, fx, z_piece, cfg)) continue;
    // Larger than a fruit: a cluster of touching fruits (split later) or
    // something that is no fruit.
    const double extent = std::max(bb.width, bb.height) / (prof.diameter_m * f_small / z_piece);
    const bool cluster = extent > cfg.max_piece_vs_diameter;
    if (cluster && (!cfg.split.enabled || extent > cfg.split.max_cluster_vs_diameter)) continue;
    pieces.push_back({l, bb, double(area), z_piece, cluster, depthless});
  }
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.area > b.area; });
  const cv::Point2d centre(0.5 * (hsv.cols - 1), 0.5 * (hsv.rows - 1));
  const double sigma = cfg.centrality_sigma_diagonal * 2.0 * cv::norm(centre);
  std::vector<bool> used(pieces.size(), false);
  for (size_t i = 0; i < pieces.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    const double diam = prof.diameter_m * f_small / pieces[i].depth;
    std::vector<int> members{pieces[i].label};
    cv::Rect bb = pieces[i].bbox;
    double area = pieces[i].area;
    for (size_t k = i + 1; k < pieces.size() && !pieces[i].cluster && !pieces[i].depthless; ++k) {
      if (used[k] || pieces[k].cluster || pieces[k].depthless || std::abs(pieces[k].depth - pieces[i].depth) > cfg.merge_depth_m)
        continue;
      const cv::Rect joined = bb | pieces[k].bbox;
      if (std::max(joined.width, joined.height) > cfg.max_merged_vs_diameter * diam) continue;  // larger than one fruit
      used[k] = true;
      members.push_back(pieces[k].label);
      bb = joined;
      area += pieces[k].area;
    }
    if (area * a2 < min_blob_area(prof, fx, pieces[i].depth, cfg)) continue;
    // Not compact: bark or leaf edges, not a fruit (a cluster's parts are
    // checked one by one after the split).
    if (!pieces[i].cluster && area < cfg.min_fill_ratio * bb.area()) continue;
    const cv::Point2d c(bb.x + 0.5 * bb.width, bb.y + 0.5 * bb.height);
    const double r = cv::norm(c - centre);
    const double score = area * a2 * std::exp(-0.5 * r * r / (sigma * sigma));
    Candidate cand{t, *band, cv::Mat::zeros(mask.size(), CV_8UC1), bb, score, pieces[i].cluster, &prof, pieces[i].depth, green, false, {}, 0, 0, 0, pieces[i].depthless};
    for (int row = bb.y; row < bb.y + bb.height; ++row) {
      const int* lr = labels.ptr<int>(row);
      uchar* o = cand.small_mask.ptr<uchar>(row);
      for (int cc = bb.x; cc < bb.x + bb.width; ++cc)
        if (std::find(members.begin(), members.end(), lr[cc]) != members.end()) o[cc] = 255;
    }
    found.push_back(std::move(cand));
  }
  return found;
}


// Full resolution inside the candidate's box (plus a margin): the band's
// pixels connected to the candidate.
FruitBlob refine_candidate(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K, int kScale, const Candidate& cand,
                           const FruitSegmentationConfig& cfg, cv::Rect* box_out) {
  const cv::Rect img(0, 0, hsv.cols, hsv.rows);
  const cv::Rect sb = cand.small_bbox;
  const int margin = kRefineMarginSearchPx * kScale;
  const cv::Rect box = cv::Rect(sb.x * kScale - margin, sb.y * kScale - margin, sb.width * kScale + 2 * margin,
                                sb.height * kScale + 2 * margin) & img;
  *box_out = box;
  cv::Mat local = band_mask(hsv(box), cand.band);
  // Depth in range; pixels without a reading (holes at edges, on dark or
  // shiny skin) keep their colour's verdict when they lie within a small
  // share of the fruit's diameter of its pixels with a reading (large
  // regions without depth, such as the sky, are no fruit).
  cv::Mat in_range = (depth_m(box) > cfg.min_depth_m) & (depth_m(box) < cfg.max_depth_m);
  if (cfg.keep_depth_holes && cand.depth_m > 0) {
    const double d_px = cand.profile->diameter_m * K.fx / cand.depth_m;
    const int k = 2 * std::max(1, static_cast<int>(std::lround(cfg.hole_reach_diameters * d_px))) + 1;
    cv::Mat near_fruit;
    cv::dilate(local & in_range, near_fruit, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
    in_range |= (depth_m(box) <= 0) & near_fruit;
  }
  if (!cand.depthless) local &= in_range;
  if (cand.disc)
    local = disc_part(local, depth_m(box), cand.disc_centre_px, cand.disc_radius_px, cand.z_lo_m, cand.z_hi_m, box.tl());
  else if (cand.green)
    local.setTo(0, depth_edge_mask(local, depth_m(box), cfg.split.depth_edge_radii * 0.5 * cand.profile->diameter_m,
                                     cfg.split.depth_noise_per_m2));
  if (cfg.open_kernel_px > 1)
    cv::morphologyEx(local, local, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(cfg.open_kernel_px, cfg.open_kernel_px)));
  // The candidate's pixels (search resolution) looked up inside the box only.
  cv::Mat seed_box(box.size(), CV_8UC1);
  for (int r = 0; r < box.height; ++r) {
    const int sr = std::min((box.y + r) / kScale, cand.small_mask.rows - 1);
    const uchar* in = cand.small_mask.ptr<uchar>(sr);
    uchar* o = seed_box.ptr<uchar>(r);
    for (int c = 0; c < box.width; ++c) o[c] = in[std::min((box.x + c) / kScale, cand.small_mask.cols - 1)];
  }
  FruitBlob blob;
  blob.type = cand.type;
  blob.band = cand.band;
  blob.mask = cv::Mat::zeros(hsv.size(), CV_8UC1);
  cv::Mat mbox = blob.mask(box);
  components_touching(local, seed_box).copyTo(mbox);
  fill_small_holes(mbox, cfg.max_hole_fraction);
  blob.area_px = cv::countNonZero(mbox);
  if (blob.area_px < cfg.min_blob_area_px) return blob;
  measure_blob(blob, box, depth_m, cfg);
  // Too few readings to be the fruit's own (depthless_pass): the depth its
  // size gives.
  if (cand.depthless) blob.depth_median_m = depthless_blob_depth(*cand.profile, K, blob.bbox, cfg);
  return blob;
}

// A refined cluster as single fruits: each part of the split with its own
// mask, depth, and the search score of its box (area times centrality).
std::vector<FruitBlob> split_cluster(const FruitBlob& cluster, const cv::Rect& box, const cv::Mat& depth_m,
                                     const Intrinsics& K, const FruitProfile& prof, const FruitSegmentationConfig& cfg) {
  const double d_px = prof.diameter_m * K.fx / cluster.depth_median_m;
  const std::vector<cv::Mat> parts =
      split_touching_fruit(cluster.mask(box), depth_m(box), d_px, 0.5 * prof.diameter_m, cfg.split);
  const cv::Point2d centre(0.5 * (depth_m.cols - 1), 0.5 * (depth_m.rows - 1));
  const double sigma = cfg.centrality_sigma_diagonal * 2.0 * cv::norm(centre);
  std::vector<FruitBlob> out;
  for (const cv::Mat& part : parts) {
    FruitBlob b;
    b.type = cluster.type;
    b.type_known = cluster.type_known;
    b.band = cluster.band;
    b.mask = cv::Mat::zeros(cluster.mask.size(), CV_8UC1);
    part.copyTo(b.mask(box));
    measure_blob(b, box, depth_m, cfg);
    if (b.depth_median_m <= 0 || b.area_px < min_blob_area(prof, K.fx, b.depth_median_m, cfg)) continue;
    // A part wider than a fruit (the split found no neck) is no fruit.
    const double d_part = prof.diameter_m * K.fx / b.depth_median_m;
    if (std::max(b.bbox.width, b.bbox.height) > cfg.max_piece_vs_diameter * d_part) continue;
    if (b.area_px < cfg.min_fill_ratio * b.bbox.area()) continue;
    const cv::Point2d c(b.bbox.x + 0.5 * b.bbox.width, b.bbox.y + 0.5 * b.bbox.height);
    const double r = cv::norm(c - centre);
    b.score = b.area_px * std::exp(-0.5 * r * r / (sigma * sigma));
    out.push_back(std::move(b));
  }
  return out;
}

// Shape evidence (fruit_shape.hpp): a green candidate must show a fruit's
// sphere in the depth and a convex outline; a ripe-coloured one is dropped
// when its depth is flatter than a sphere, or (reject_non_spheres, the
// yellow window) clearly no fruit: flat, concave or too large.
bool shape_accepts(const FruitBlob& b, const cv::Mat& depth_m, const Intrinsics& K, const Candidate& c,
                   const FruitSegmentationConfig& cfg) {
  // The yellow window holds bark and dry leaves too: the depth must not say
  // flat, concave or larger than a fruit.
  const bool yellow = c.profile == &cfg.apple_yellow;
  if (c.green && c.depthless)  // no depth to show a sphere: the outline alone
    return round_outline(b.mask(b.bbox), cfg.depthless_green_min_solidity, cfg.depthless_green_max_aspect);
  const bool judge_round = c.green || cfg.shape.reject_non_spheres || yellow;
  if (!judge_round && cfg.shape.flat_sphere_vs_plane <= 0) return true;
  const ShapeEvidence ev = fruit_shape_evidence(b.mask, depth_m, b.bbox, K, b.depth_median_m, *c.profile, cfg.shape);
  if (!c.green && ev.flat) return false;  // flat is only ever set on a judged part
  if (!judge_round) return true;
  if (c.green) {
    // Found by votes alone (no front in view), or cut into a crescent, it
    // must be clearly a sphere.
    const bool clear = ev.fit.rms_m <= cfg.shape.clear_sphere_vs_plane * ev.fit.plane_rms_m;
    if (c.voted && !clear) return false;
    return ev.judged && ev.sphere &&
           (ev.solidity >= cfg.shape.min_solidity || (clear && ev.solidity >= cfg.shape.clear_sphere_min_solidity));
  }
  return !ev.judged || !ev.not_round;
}

}  // namespace

std::vector<const FruitProfile*> ripe_profiles(const FruitSegmentationConfig& cfg, FruitType t, bool type_requested) {
  std::vector<const FruitProfile*> out{&profile_for(cfg, t)};
  if (t == FruitType::Apple && type_requested && cfg.yellow_cultivars) out.push_back(&cfg.apple_yellow);
  return out;
}

const FruitProfile& green_profile_for(const FruitSegmentationConfig& cfg, FruitType t) {
  switch (t) {
    case FruitType::Apple: return cfg.apple_green;
    case FruitType::Lemon: return cfg.lemon_green;
    case FruitType::Orange: return cfg.orange_green;
  }
  return cfg.apple_green;
}

std::vector<FruitBlob> segment_fruit_candidates(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                                const FruitSegmentationConfig& cfg, std::optional<FruitType> type,
                                                int max_candidates) {
  // Search at reduced resolution (a fruit is tens of pixels across; the
  // scale follows the focal length, so a fruit at a given depth is about
  // as many search pixels wide on any camera), refine the kept fruits at
  // full resolution around them.
  const int kScale = std::max(1, static_cast<int>(std::lround(K.fx / cfg.search_focal_px)));
  cv::Mat hsv_s, depth_s;
  cv::resize(hsv, hsv_s, cv::Size(hsv.cols / kScale, hsv.rows / kScale), 0, 0, cv::INTER_NEAREST);
  cv::resize(depth_m, depth_s, hsv_s.size(), 0, 0, cv::INTER_NEAREST);
  const cv::Mat valid_s = (depth_s > cfg.min_depth_m) & (depth_s < cfg.max_depth_m);
  std::vector<FruitType> types = type ? std::vector<FruitType>{*type}
                                      : std::vector<FruitType>{FruitType::Apple, FruitType::Lemon, FruitType::Orange};
  std::vector<Candidate> all;
  for (FruitType t : types)
    for (const FruitProfile* prof : ripe_profiles(cfg, t, type.has_value()))
      for (auto& x : candidates_for(hsv_s, depth_s, valid_s, K, kScale, t, *prof, false, cfg)) all.push_back(std::move(x));
  // Green and yellow cultivars: the requested type's green window, or the
  // apple's when no type is requested. A green blob that a ripe-coloured
  // candidate already covers is that candidate.
  if (cfg.green_cultivars) {
    const FruitType gt = type ? *type : FruitType::Apple;
    const size_t ripe = all.size();
    for (auto& x : candidates_for(hsv_s, depth_s, valid_s, K, kScale, gt, green_profile_for(cfg, gt), true, cfg)) {
      bool covered = false;
      for (size_t i = 0; i < ripe; ++i) covered |= ripe_covers_green(all[i], x, cfg.green_covered_by_pixels);
      if (!covered) all.push_back(std::move(x));
    }
  }
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<FruitBlob> out;
  std::vector<const Candidate*> taken;
  for (const auto& c : all) {
    if (static_cast<int>(out.size()) >= max_candidates) break;
    // The same fruit seen through two overlapping profiles counts once.
    bool dup = false;
    for (const Candidate* r : taken) dup |= boxes_overlap_by_half(*r, c);
    if (dup) continue;
    cv::Rect box;
    FruitBlob b = refine_candidate(hsv, depth_m, K, kScale, c, cfg, &box);
    if (b.area_px < cfg.min_blob_area_px) continue;
    // A cluster's parts are measured one by one.
    if (!c.cluster && b.area_px < min_blob_area(*c.profile, K.fx, b.depth_median_m, cfg)) continue;
    b.score = c.score;
    b.type_known = type.has_value() || !c.green;
    taken.push_back(&c);
    std::vector<FruitBlob> found;
    if (c.cluster) found = split_cluster(b, box, depth_m, K, *c.profile, cfg);
    else found.push_back(std::move(b));
    for (auto& f : found)
      if (shape_accepts(f, depth_m, K, c, cfg)) out.push_back(std::move(f));
  }
  // Parts of a cluster carry their own scores; the others keep their order.
  std::stable_sort(out.begin(), out.end(), [](const FruitBlob& a, const FruitBlob& b) { return a.score > b.score; });
  if (static_cast<int>(out.size()) > max_candidates) out.resize(static_cast<size_t>(max_candidates));
  return out;
}

std::optional<double> depth_near(const cv::Mat& depth_m, const Intrinsics& K, const cv::Point& p,
                                 const FruitSegmentationConfig& cfg) {
  const cv::Rect img(0, 0, depth_m.cols, depth_m.rows);
  for (int half = std::max(2, static_cast<int>(0.02 * K.fx)); half < 2 * std::max(depth_m.cols, depth_m.rows); half *= 2) {
    const cv::Rect r = cv::Rect(p.x - half, p.y - half, 2 * half + 1, 2 * half + 1) & img;
    std::vector<float> zs;
    for (int y = r.y; y < r.y + r.height; ++y) {
      const float* d = depth_m.ptr<float>(y);
      for (int x = r.x; x < r.x + r.width; ++x)
        if (d[x] > cfg.min_depth_m && d[x] < cfg.max_depth_m) zs.push_back(d[x]);
    }
    if (zs.size() >= 5) return median_of(zs);
  }
  return std::nullopt;
}

void measure_blob(FruitBlob& blob, const cv::Rect& box, const cv::Mat& depth_m, const FruitSegmentationConfig& cfg) {
  blob.area_px = cv::countNonZero(blob.mask(box));
  blob.bbox = cv::boundingRect(blob.mask(box)) + box.tl();
  std::vector<float> zs;
  for (int r = blob.bbox.y; r < blob.bbox.y + blob.bbox.height; ++r)
    for (int c = blob.bbox.x; c < blob.bbox.x + blob.bbox.width; ++c) {
      const float z = depth_m.at<float>(r, c);
      if (blob.mask.at<uchar>(r, c) && z > cfg.min_depth_m && z < cfg.max_depth_m) zs.push_back(z);
    }
  blob.depth_median_m = median_of(zs);
}

std::pair<double, double> plausible_diameters(const FruitSegmentationConfig& cfg, std::optional<FruitType> type) {
  double d_lo = std::numeric_limits<double>::infinity(), d_hi = 0;
  for (FruitType t : {FruitType::Apple, FruitType::Lemon, FruitType::Orange}) {
    if (type && *type != t) continue;
    for (const FruitProfile* p : {&profile_for(cfg, t), &green_profile_for(cfg, t)})
      d_lo = std::min(d_lo, p->min_diameter_m), d_hi = std::max(d_hi, p->max_diameter_m);
  }
  return {d_lo, d_hi};
}

std::vector<FruitBlob> segment_fruit_near(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                          const FruitSegmentationConfig& cfg, std::optional<FruitType> type,
                                          const cv::Point2d& px, int max_candidates) {
  const cv::Point p(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y)));
  const cv::Rect img(0, 0, hsv.cols, hsv.rows);
  const std::optional<double> z = cfg.request_window_diameters > 0 && img.contains(p)
                                      ? depth_near(depth_m, K, p, cfg) : std::nullopt;
  if (!z) return segment_fruit_candidates(hsv, depth_m, K, cfg, type, max_candidates);
  const double d_max = plausible_diameters(cfg, type).second;
  const int half = static_cast<int>(std::ceil(0.5 * cfg.request_window_diameters * d_max * K.fx / *z));
  const cv::Rect win = cv::Rect(p.x - half, p.y - half, 2 * half + 1, 2 * half + 1) & img;
  if (win.width < 8 || win.height < 8) return segment_fruit_candidates(hsv, depth_m, K, cfg, type, max_candidates);
  return segment_fruit_in_window(hsv, depth_m, K, cfg, type, win, max_candidates);
}

std::vector<FruitBlob> segment_fruit_in_window(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                               const FruitSegmentationConfig& cfg, std::optional<FruitType> type,
                                               const cv::Rect& window, int max_candidates) {
  const cv::Rect win = window & cv::Rect(0, 0, hsv.cols, hsv.rows);
  if (win.width < 8 || win.height < 8) return {};
  Intrinsics Kw = K;
  Kw.cx -= win.x, Kw.cy -= win.y, Kw.width = win.width, Kw.height = win.height;
  std::vector<FruitBlob> local =
      segment_fruit_candidates(hsv(win).clone(), depth_m(win).clone(), Kw, cfg, type, max_candidates);
  for (FruitBlob& b : local) {
    cv::Mat full = cv::Mat::zeros(hsv.size(), CV_8UC1);
    b.mask.copyTo(full(win));
    b.mask = full;
    b.bbox += win.tl();
  }
  return local;
}

std::optional<FruitBlob> segment_target_fruit(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                              const FruitSegmentationConfig& cfg, std::optional<FruitType> type) {
  auto c = segment_fruit_candidates(hsv, depth_m, K, cfg, type, 1);
  if (c.empty()) return std::nullopt;
  return std::move(c.front());
}


}  // namespace pushview
