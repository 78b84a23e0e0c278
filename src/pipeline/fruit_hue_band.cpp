// Sec. IV-A, the fruit's hue band from the frame's own histograms: the
// peak of the profile's hue window and its extent, the saturation floor
// from the in-band pixels (Otsu or a share of their median), the smaller
// modes of a green window, and the band's mask (see fruit_hue_band.hpp).
#include "pipeline/fruit_hue_band.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

namespace pushview {

namespace {

bool hue_in(double h, double lo, double hi) { return lo <= hi ? (h >= lo && h <= hi) : (h >= lo || h <= hi); }
int wrap180(int h) { return ((h % 180) + 180) % 180; }

// A hue peak of fewer (smoothed) pixels is noise, not a fruit's colour.
constexpr double kMinHuePeakPixels = 4;

// The median of integer values 0..255 given as their histogram (n in all):
// the value at index n / 2 of the sorted values, as median_of takes it.
double histogram_median(const double (&hist)[256], double n) {
  if (n <= 0) return 0.0;
  const double index = std::floor(n / 2);
  double below = 0;
  for (int v = 0; v < 256; ++v) {
    below += hist[v];
    if (below > index) return v;
  }
  return 255.0;
}


}  // namespace


OtsuSplit otsu_split(const double (&hist)[256]) {
  OtsuSplit out;
  double n = 0, total = 0;
  for (int i = 0; i < 256; ++i) n += hist[i], total += i * hist[i];
  if (n <= 0) return out;
  // Otsu (1979): the threshold maximising the between-class variance
  // w0 w1 (m0 - m1)^2; class 0 is [0, t], class 1 is (t, 255].
  double w0 = 0, sum0 = 0, best_var = -1;
  for (int t = 0; t < 255; ++t) {
    w0 += hist[t], sum0 += t * hist[t];
    const double w1 = n - w0;
    if (w0 < 1 || w1 < 1) continue;
    const double m0 = sum0 / w0, m1 = (total - sum0) / w1;
    const double var = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (var > best_var) best_var = var, out.threshold = t;
  }
  double w = 0, s0 = 0;
  for (int i = 0; i <= out.threshold; ++i) w += hist[i], s0 += i * hist[i];
  out.count_lo = w;
  out.count_hi = n - w;
  out.mean_lo = w > 0 ? s0 / w : 0;
  out.mean_hi = n - w > 0 ? (total - s0) / (n - w) : 0;
  return out;
}

namespace {

// Histogram of hue over the pixels coloured enough to be fruit of profile p.
// Integer counts in four interleaved tables, folded at the end: runs of one
// hue (a fruit, the sky) would otherwise stall on the same counter.
void hue_histogram(const cv::Mat& hsv, const FruitProfile& p, double (&hist)[180]) {
  const uchar smin = static_cast<uchar>(std::clamp(p.sat_min, 0.0, 255.0));
  const uchar vmin = static_cast<uchar>(std::clamp(p.val_min, 0.0, 255.0));
  int counts[4][256] = {};
  for (int r = 0; r < hsv.rows; ++r) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(r);
    for (int c = 0; c < hsv.cols; ++c)
      counts[c & 3][row[c][0]] += int(row[c][1] >= smin) & int(row[c][2] >= vmin);
  }
  std::fill(std::begin(hist), std::end(hist), 0.0);
  for (int h = 0; h < 256; ++h) hist[h % 180] += counts[0][h] + counts[1][h] + counts[2][h] + counts[3][h];
}

}  // namespace

std::optional<HueBand> derive_hue_band(const cv::Mat& hsv, const FruitProfile& p, const FruitSegmentationConfig& cfg) {
  double hist[180];
  hue_histogram(hsv, p, hist);
  const uchar smin = static_cast<uchar>(std::clamp(p.sat_min, 0.0, 255.0));
  const uchar vmin = static_cast<uchar>(std::clamp(p.val_min, 0.0, 255.0));
  double smooth[180];
  for (int h = 0; h < 180; ++h) smooth[h] = (hist[wrap180(h - 1)] + 2 * hist[h] + hist[wrap180(h + 1)]) / 4.0;
  int peak = -1;
  double best = 0;
  for (int h = 0; h < 180; ++h)
    if (hue_in(h, p.hue_lo, p.hue_hi) && smooth[h] > best) best = smooth[h], peak = h;
  if (peak < 0 || best < kMinHuePeakPixels) return std::nullopt;
  // Walk out from the peak while the histogram stays above the valley level,
  // never past the profile's window nor the half-width clamp.
  const double level = cfg.valley_fraction * best;
  const int maxw = static_cast<int>(p.max_hue_half_width);
  int lo = 0, hi = 0;
  while (lo < maxw && hue_in(wrap180(peak - lo - 1), p.hue_lo, p.hue_hi) && smooth[wrap180(peak - lo - 1)] > level) ++lo;
  while (hi < maxw && hue_in(wrap180(peak + hi + 1), p.hue_lo, p.hue_hi) && smooth[wrap180(peak + hi + 1)] > level) ++hi;
  HueBand band;
  const int slack = static_cast<int>(p.hue_slack);
  band.lo = wrap180(peak - lo - slack);
  band.hi = wrap180(peak + hi + slack);
  // Saturation threshold follows the lighting: when the in-band pixels
  // split into two well-separated saturation modes (fruit against bark or
  // dry leaves of a similar hue), Otsu's threshold between them; otherwise a
  // fraction of their median. Floored by the profile either way.
  uchar in_band[256];
  for (int h = 0; h < 256; ++h) in_band[h] = hue_in(h, band.lo, band.hi);
  int scount[256] = {};
  for (int r = 0; r < hsv.rows; ++r) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(r);
    for (int c = 0; c < hsv.cols; ++c)
      scount[row[c][1]] += in_band[row[c][0]] & int(row[c][1] >= smin) & int(row[c][2] >= vmin);
  }
  double shist[256];
  double n = 0;
  for (int x = 0; x < 256; ++x) shist[x] = scount[x], n += scount[x];
  double thr = cfg.adaptive_sat_fraction * histogram_median(shist, n);
  const OtsuSplit split = otsu_split(shist);
  if (split.mean_hi - split.mean_lo > cfg.otsu_min_mode_gap && split.count_hi > cfg.otsu_min_upper_share * n)
    thr = std::max(thr, double(split.threshold + 1));
  band.sat_min = std::max(p.sat_min, thr);
  band.val_min = p.val_min;
  return band;
}

std::vector<HueBand> secondary_hue_bands(const cv::Mat& hsv, const FruitProfile& p, const FruitSegmentationConfig& cfg) {
  std::vector<HueBand> out;
  if (p.hue_lo > p.hue_hi) return out;  // the green windows do not wrap through red
  double hist[180];
  hue_histogram(hsv, p, hist);
  const int lo = static_cast<int>(std::ceil(p.hue_lo)), hi = static_cast<int>(std::floor(p.hue_hi));
  std::vector<double> sm;  // [1 2 1]-smoothed, inside the window only
  for (int h = lo; h <= hi; ++h)
    sm.push_back((hist[wrap180(h - 1)] + 2 * hist[h % 180] + hist[wrap180(h + 1)]) / 4.0);
  const int n = static_cast<int>(sm.size());
  // Local maxima (plateaus count once), then the valley between neighbours.
  std::vector<int> peaks;
  for (int i = 0; i < n; ++i) {
    const double left = i > 0 ? sm[size_t(i - 1)] : -1.0, right = i + 1 < n ? sm[size_t(i + 1)] : -1.0;
    if (sm[size_t(i)] >= kMinHuePeakPixels && sm[size_t(i)] > left && sm[size_t(i)] >= right) peaks.push_back(i);
  }
  if (peaks.size() < 2) return out;
  const int main_peak = *std::max_element(peaks.begin(), peaks.end(), [&](int a, int b) { return sm[size_t(a)] < sm[size_t(b)]; });
  struct Mode {
    int lo, hi;
    double height;
  };
  // The lowest bin between two peaks: a mode's catchment reaches it.
  auto valley = [&](int a, int b) {
    int arg = a;
    for (int i = a; i <= b; ++i)
      if (sm[size_t(i)] < sm[size_t(arg)]) arg = i;
    return arg;
  };
  std::vector<Mode> modes;
  for (size_t k = 0; k < peaks.size(); ++k) {
    const int pk = peaks[k];
    if (pk == main_peak) continue;
    const int left = k > 0 ? valley(peaks[k - 1], pk) : 0;
    const int right = k + 1 < peaks.size() ? valley(pk, peaks[k + 1]) : n - 1;
    // A mode of its own: both valleys well below it (else a bump on the
    // leaves' slope).
    const double edge = std::max(k > 0 ? sm[size_t(left)] : 0.0, k + 1 < peaks.size() ? sm[size_t(right)] : 0.0);
    if (edge > cfg.shape.hue_mode_valley * sm[size_t(pk)]) continue;
    modes.push_back({left, right, sm[size_t(pk)]});
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.height > b.height; });
  for (const Mode& m : modes) {
    if (static_cast<int>(out.size()) >= cfg.shape.hue_modes_max) break;
    FruitProfile sub = p;
    sub.hue_lo = lo + m.lo;
    sub.hue_hi = lo + m.hi;
    if (auto band = derive_hue_band(hsv, sub, cfg)) out.push_back(*band);
  }
  return out;
}

cv::Mat band_mask(const cv::Mat& hsv, const HueBand& band) {
  cv::Mat m(hsv.size(), CV_8UC1);
  const uchar smin = static_cast<uchar>(std::clamp(band.sat_min, 0.0, 255.0));
  const uchar vmin = static_cast<uchar>(std::clamp(band.val_min, 0.0, 255.0));
  // Indexed by the 8-bit hue itself (wrapped as OpenCV's 0..179 hues are),
  // and without branches, so that the loop is one table read and two compares.
  uchar lut[256];
  for (int h = 0; h < 256; ++h) lut[h] = hue_in(h % 180, band.lo, band.hi) ? 255 : 0;
  for (int r = 0; r < hsv.rows; ++r) {
    const uchar* in = hsv.ptr<uchar>(r);
    uchar* out = m.ptr<uchar>(r);
    for (int c = 0; c < hsv.cols; ++c, in += 3)
      out[c] = lut[in[0]] & static_cast<uchar>(-int(in[1] >= smin)) & static_cast<uchar>(-int(in[2] >= vmin));
  }
  return m;
}

}  // namespace pushview
