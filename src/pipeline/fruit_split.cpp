// Touching fruit split into single fruits: depth-edge cut, distance
// transform, watershed, neck merge (see fruit_split.hpp).
#include "pipeline/fruit_split.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace pushview {
namespace {

}  // namespace

cv::Mat depth_edge_mask(const cv::Mat& mask, const cv::Mat& depth_m, double step_m, double noise_per_m2) {
  cv::Mat edge = cv::Mat::zeros(mask.size(), CV_8UC1);
  const float step_floor = static_cast<float>(step_m), noise = static_cast<float>(noise_per_m2);
  for (int r = 0; r < mask.rows; ++r) {
    const uchar* m = mask.ptr<uchar>(r);
    const float* z = depth_m.ptr<float>(r);
    const float* zd = r + 1 < mask.rows ? depth_m.ptr<float>(r + 1) : nullptr;
    const uchar* md = r + 1 < mask.rows ? mask.ptr<uchar>(r + 1) : nullptr;
    uchar* e = edge.ptr<uchar>(r);
    for (int c = 0; c < mask.cols; ++c) {
      if (!m[c] || z[c] <= 0) continue;
      const float step = std::max(step_floor, noise * z[c] * z[c]);
      if (c + 1 < mask.cols && m[c + 1] && z[c + 1] > 0 && std::abs(z[c + 1] - z[c]) > step) {
        // Mark the farther pixel: the nearer fruit keeps its outline.
        if (z[c + 1] > z[c]) e[c + 1] = 255; else e[c] = 255;
      }
      if (zd && md[c] && zd[c] > 0 && std::abs(zd[c] - z[c]) > step) {
        if (zd[c] > z[c]) edge.at<uchar>(r + 1, c) = 255; else e[c] = 255;
      }
    }
  }
  return edge;
}

namespace {

double median_depth(const cv::Mat& region, const cv::Mat& depth_m) {
  std::vector<float> zs;
  for (int r = 0; r < region.rows; ++r) {
    const uchar* m = region.ptr<uchar>(r);
    const float* z = depth_m.ptr<float>(r);
    for (int c = 0; c < region.cols; ++c)
      if (m[c] && z[c] > 0) zs.push_back(z[c]);
  }
  if (zs.empty()) return 0.0;
  auto mid = zs.begin() + static_cast<long>(zs.size() / 2);
  std::nth_element(zs.begin(), mid, zs.end());
  return *mid;
}

// Marker-based watershed by priority flood (Meyer 1991) on a map where
// higher is more inside: every mask pixel reached from a labelled one takes
// its label, the highest-valued pixels first. Pixels outside the mask stay 0.
void flood_from_markers(cv::Mat& labels, const cv::Mat& height, const cv::Mat& mask) {
  using Item = std::pair<float, int>;  // (height, pixel index)
  std::priority_queue<Item> queue;
  const int w = labels.cols, h = labels.rows;
  auto push_neighbours = [&](int idx) {
    const int x = idx % w, y = idx / w;
    const int l = labels.at<int>(y, x);
    const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
    for (int k = 0; k < 4; ++k) {
      if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
      int& ln = labels.at<int>(ny[k], nx[k]);
      if (ln != 0 || !mask.at<uchar>(ny[k], nx[k])) continue;
      ln = l;  // claimed now, so that no other region takes it
      queue.push({height.at<float>(ny[k], nx[k]), ny[k] * w + nx[k]});
    }
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (labels.at<int>(y, x) > 0) queue.push({height.at<float>(y, x), y * w + x});
  while (!queue.empty()) {
    const int idx = queue.top().second;
    queue.pop();
    push_neighbours(idx);
  }
}

// Union-find over region labels.
int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
  return i;
}

}  // namespace

cv::Mat window_maxima(const cv::Mat& map, const cv::Mat& kernel, float min_value) {
  CV_Assert(map.type() == CV_32FC1 && kernel.type() == CV_8UC1 && kernel.rows % 2 == 1 && kernel.cols % 2 == 1);
  // The window's offsets, those of the 3x3 neighbourhood first: a pixel with
  // a greater neighbour there fails at once, and only pixels on the map's
  // ridges scan their whole window.
  std::vector<cv::Point> offsets;
  for (const bool near : {true, false})
    for (int r = 0; r < kernel.rows; ++r)
      for (int c = 0; c < kernel.cols; ++c) {
        const cv::Point d(c - kernel.cols / 2, r - kernel.rows / 2);
        if (kernel.at<uchar>(r, c) && near == (std::abs(d.x) <= 1 && std::abs(d.y) <= 1)) offsets.push_back(d);
      }
  cv::Mat out = cv::Mat::zeros(map.size(), CV_8UC1);
  const int rows = map.rows, cols = map.cols;
  for (int r = 0; r < rows; ++r) {
    const float* m = map.ptr<float>(r);
    uchar* o = out.ptr<uchar>(r);
    for (int c = 0; c < cols; ++c) {
      const float v = m[c];
      if (!(v >= min_value)) continue;
      bool is_max = true;
      for (size_t k = 0; k < offsets.size() && is_max; ++k) {
        const int rr = r + offsets[k].y, cc = c + offsets[k].x;
        // Outside the map is lower than anything, as the dilation's border.
        is_max = rr < 0 || cc < 0 || rr >= rows || cc >= cols || !(map.at<float>(rr, cc) > v);
      }
      if (is_max) o[c] = 255;
    }
  }
  return out;
}

std::vector<cv::Mat> split_touching_fruit(const cv::Mat& mask, const cv::Mat& depth_m, double expected_diameter_px,
                                          double radius_m, const FruitSplitConfig& cfg) {
  const double r_px = 0.5 * expected_diameter_px;
  if (!cfg.enabled || r_px < 2 || cv::countNonZero(mask) == 0) return {mask.clone()};

  // Depth discontinuities between neighbours separate fruits at different
  // depths even where their colours touch without a neck.
  cv::Mat core = mask.clone();
  core.setTo(0, depth_edge_mask(mask, depth_m, cfg.depth_edge_radii * radius_m, cfg.depth_noise_per_m2));
  cv::Mat dist;
  cv::distanceTransform(core, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);

  // Markers: maxima of the distance map within a window of peak_window_radii
  // R, at least min_core_radii R deep (a fruit's inscribed disc).
  const int win = std::max(3, 2 * static_cast<int>(std::lround(cfg.peak_window_radii * r_px)) + 1);
  const float min_core = static_cast<float>(cfg.min_core_radii * r_px);
  const cv::Mat peaks =
      window_maxima(dist, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(win, win)), min_core);
  cv::Mat markers;
  int n_markers = cv::connectedComponents(peaks, markers, 8, CV_32S) - 1;
  if (n_markers <= 1) return {mask.clone()};

  // Watershed on the distance map: priority flooding from the markers,
  // deepest pixels first, so regions meet along the necks (saddles).
  flood_from_markers(markers, dist, mask);

  // Per region: its peak depth in the distance map and its median depth;
  // per pair of neighbours: the widest neck (largest distance value on
  // their shared boundary).
  std::vector<float> peak(static_cast<size_t>(n_markers + 1), 0.f);
  for (int r = 0; r < markers.rows; ++r)
    for (int c = 0; c < markers.cols; ++c) {
      const int l = markers.at<int>(r, c);
      if (l >= 1 && l <= n_markers) peak[static_cast<size_t>(l)] = std::max(peak[static_cast<size_t>(l)], dist.at<float>(r, c));
    }
  std::map<std::pair<int, int>, float> neck;
  for (int r = 0; r + 1 < markers.rows; ++r)
    for (int c = 0; c + 1 < markers.cols; ++c) {
      const int l = markers.at<int>(r, c);
      if (l < 1 || l > n_markers) continue;
      for (const cv::Point q : {cv::Point(c + 1, r), cv::Point(c, r + 1)}) {
        const int lq = markers.at<int>(q);
        if (lq < 1 || lq > n_markers || lq == l) continue;
        const auto key = std::minmax(l, lq);
        float& v = neck[{key.first, key.second}];
        v = std::max(v, std::min(dist.at<float>(r, c), dist.at<float>(q)));
      }
    }
  std::vector<cv::Mat> region(static_cast<size_t>(n_markers + 1));
  std::vector<double> z(static_cast<size_t>(n_markers + 1), 0.0);
  for (int l = 1; l <= n_markers; ++l) {
    region[static_cast<size_t>(l)] = markers == l;
    z[static_cast<size_t>(l)] = median_depth(region[static_cast<size_t>(l)], depth_m);
  }
  // Neighbours with a wide neck at one depth are one fruit: merge them,
  // unless the union is wider than a fruit could be.
  std::vector<int> parent(static_cast<size_t>(n_markers + 1));
  for (int l = 0; l <= n_markers; ++l) parent[static_cast<size_t>(l)] = l;
  for (const auto& [pair, w] : neck) {
    const int a = find_root(parent, pair.first), b = find_root(parent, pair.second);
    if (a == b) continue;
    const float smaller_peak = std::min(peak[static_cast<size_t>(pair.first)], peak[static_cast<size_t>(pair.second)]);
    const bool wide_neck = w >= cfg.merge_neck_ratio * smaller_peak;
    const bool same_depth = std::abs(z[static_cast<size_t>(pair.first)] - z[static_cast<size_t>(pair.second)]) <
                            cfg.depth_edge_radii * radius_m * 2;
    if (!wide_neck || !same_depth) continue;
    const cv::Rect joined = cv::boundingRect(region[static_cast<size_t>(a)] | region[static_cast<size_t>(b)]);
    if (std::max(joined.width, joined.height) > 2.5 * r_px) continue;
    parent[static_cast<size_t>(b)] = a;
    region[static_cast<size_t>(a)] |= region[static_cast<size_t>(b)];
  }
  std::vector<cv::Mat> parts;
  const double min_area = cfg.min_part_area_disc * CV_PI * r_px * r_px;
  for (int l = 1; l <= n_markers; ++l) {
    if (find_root(parent, l) != l) continue;
    cv::Mat m = region[static_cast<size_t>(l)] & mask;
    if (cv::countNonZero(m) >= min_area) parts.push_back(m);
  }
  if (parts.empty()) return {mask.clone()};
  std::sort(parts.begin(), parts.end(), [](const cv::Mat& a, const cv::Mat& b) { return cv::countNonZero(a) > cv::countNonZero(b); });
  return parts;
}

}  // namespace pushview
