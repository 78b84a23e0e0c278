// Sec. V-B, 2D Hough segments and similar-line removal (see hough2d.hpp).
#include "pipeline/hough2d.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace pushview {

void hough_params(const Segment2D& s, double* rho, double* theta) {
  const Eigen::Vector2d d = s.p1_px - s.p0_px;
  double th = std::atan2(d.y(), d.x()) + CV_PI / 2;  // normal direction
  th = std::fmod(th + 2 * CV_PI, CV_PI);
  *theta = th;
  *rho = s.p0_px.x() * std::cos(th) + s.p0_px.y() * std::sin(th);
}

namespace {

// Radii from the half-resolution distance transform are good to about a
// pixel each; two strips this much apart beyond their radii still touch.
constexpr double kTouchTolPx = 2.0;

double seg_length(const Segment2D& s) { return (s.p1_px - s.p0_px).norm(); }

bool similar(const Segment2D& a, const Segment2D& b, double rho_th, double theta_th) {
  double ra, ta, rb, tb;
  hough_params(a, &ra, &ta);
  hough_params(b, &rb, &tb);
  double dt = std::abs(ta - tb);
  double dr = std::abs(ra - rb);
  if (dt > CV_PI / 2) {  // theta wraps at pi, where rho changes sign
    dt = CV_PI - dt;
    dr = std::abs(ra + rb);
  }
  return dt < theta_th && dr < rho_th;
}

// The two segments' strips (each its radius either side) overlap or come
// within tol_px: the mean distance of s's end points from k's line is at
// most the two radii plus tol_px.
bool strips_touch(const BranchSegment2D& k, const BranchSegment2D& s, double tol_px) {
  const Eigen::Vector2d d = (k.seg.p1_px - k.seg.p0_px).normalized();
  auto dist = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d w = p - k.seg.p0_px;
    return std::abs(w.x() * d.y() - w.y() * d.x());
  };
  return 0.5 * (dist(s.seg.p0_px) + dist(s.seg.p1_px)) <= k.radius_px + s.radius_px + tol_px;
}

}  // namespace

std::vector<BranchSegment2D> remove_similar_lines(std::vector<BranchSegment2D> segs, double rho_th, double theta_th,
                                                  double touch_tol_px) {
  std::sort(segs.begin(), segs.end(),
            [](const BranchSegment2D& a, const BranchSegment2D& b) { return seg_length(a.seg) > seg_length(b.seg); });
  std::vector<BranchSegment2D> kept;
  for (const auto& s : segs) {
    bool merged = false;
    for (auto& k : kept) {
      if (!similar(k.seg, s.seg, rho_th, theta_th)) continue;
      if (touch_tol_px >= 0 && !strips_touch(k, s, touch_tol_px)) continue;  // two branches side by side
      // Extend the kept (longer) segment over the other's extent along it,
      // when the two overlap or nearly touch; otherwise they are distinct
      // pieces of collinear structure and both stay.
      const Eigen::Vector2d o = k.seg.p0_px, d = (k.seg.p1_px - k.seg.p0_px).normalized();
      const double len = seg_length(k.seg);
      const double t0 = (s.seg.p0_px - o).dot(d), t1 = (s.seg.p1_px - o).dot(d);
      const double lo = std::min(t0, t1), hi = std::max(t0, t1);
      if (hi < -rho_th || lo > len + rho_th) continue;
      const double nlo = std::min(0.0, lo), nhi = std::max(len, hi);
      k.seg.p0_px = o + nlo * d;
      k.seg.p1_px = o + nhi * d;
      merged = true;
      break;
    }
    if (!merged) kept.push_back(s);
  }
  return kept;
}

std::vector<BranchSegment2D> detect_segments_2d(const cv::Mat& branch_mask, const Hough2DConfig& cfg) {
  constexpr int kScale = 2;  // half resolution: 4x less work, branches stay several pixels wide
  cv::Mat small, dist, dil, ridge;
  cv::resize(branch_mask, small, cv::Size(branch_mask.cols / kScale, branch_mask.rows / kScale), 0, 0, cv::INTER_AREA);
  cv::threshold(small, small, 127, 255, cv::THRESH_BINARY);
  cv::distanceTransform(small, dist, cv::DIST_L2, 3);
  cv::dilate(dist, dil, cv::Mat());
  // Near-maxima of the distance transform, a full pixel inside the mask.
  ridge = (dist >= dil - 0.75f) & (dist >= 1.0f);
  if (cfg.thin_ridges) {
    // A part one or two pixels wide has no such pixel (0.955 beside the
    // edge with cv::DIST_L2's 3x3 mask): its pixels are its ridge, unless
    // within 3 px of a part 3 px wide or more, where they are the ragged
    // edge or holes of a thick branch, not a twig.
    cv::Mat near_thick;
    cv::dilate(dist >= 1.5f, near_thick, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
    ridge |= small & (dil < 1.0f) & ~near_thick;
  }
  std::vector<cv::Vec4i> raw;
  // Pixel lengths are for an image reference_width_px wide (config.hpp).
  const double px_scale = cfg.reference_width_px > 0 ? branch_mask.cols / cfg.reference_width_px : 1.0;
  const int votes = std::max(1, static_cast<int>(std::lround(px_scale * cfg.threshold / kScale)));
  cv::HoughLinesP(ridge, raw, cfg.rho_res_px, cfg.theta_res_rad, votes,
                  px_scale * cfg.min_length_px / kScale, px_scale * cfg.max_gap_px / kScale);
  std::vector<BranchSegment2D> segs;
  segs.reserve(raw.size());
  const double off = 0.5 * (kScale - 1);  // centre of a half-resolution pixel in full-resolution pixels
  for (const auto& l : raw) {
    BranchSegment2D b;
    b.seg.p0_px = {l[0] * kScale + off, l[1] * kScale + off};
    b.seg.p1_px = {l[2] * kScale + off, l[3] * kScale + off};
    // Width from the distance transform along the segment.
    double sum = 0;
    int n = 0;
    cv::LineIterator it(dist, cv::Point(l[0], l[1]), cv::Point(l[2], l[3]));
    for (int i = 0; i < it.count; ++i, ++it) {
      sum += dist.at<float>(it.pos());
      ++n;
    }
    b.radius_px = n ? kScale * sum / n : 0.0;
    segs.push_back(b);
  }
  segs = remove_similar_lines(std::move(segs), px_scale * cfg.rho_th_px, cfg.theta_th_rad,
                              cfg.similar_strips_touch ? px_scale * kTouchTolPx : -1.0);
  if (static_cast<int>(segs.size()) > cfg.max_segments) segs.resize(static_cast<size_t>(cfg.max_segments));
  return segs;
}

}  // namespace pushview
