// Area averaging by two separable passes (see area_resize.hpp).
#include "pipeline/area_resize.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace pushview {
namespace {

// The input indices and weights of each output index along one axis, as
// OpenCV's computeResizeAreaTab forms them (a cell's partial edge pixels
// count when they overlap by more than 1e-3 of a pixel).
struct AreaTaps {
  std::vector<int> begin;   // per output index, into index/weight
  std::vector<int> index;   // input index
  std::vector<float> weight;
};

AreaTaps area_taps(int src_n, int dst_n) {
  AreaTaps t;
  const double scale = static_cast<double>(src_n) / dst_n;
  for (int d = 0; d < dst_n; ++d) {
    t.begin.push_back(static_cast<int>(t.index.size()));
    const double f1 = d * scale, f2 = f1 + scale;
    const int s2 = std::min(static_cast<int>(std::floor(f2)), src_n - 1);
    const int s1 = std::min(static_cast<int>(std::ceil(f1)), s2);
    const double cell = std::min(scale, src_n - f1);
    auto add = [&](int s, double w) { t.index.push_back(s), t.weight.push_back(static_cast<float>(w / cell)); };
    if (s1 - f1 > 1e-3) add(s1 - 1, s1 - f1);
    for (int s = s1; s < s2; ++s) add(s, 1.0);
    if (f2 - s2 > 1e-3) add(s2, std::min(std::min(f2 - s2, 1.0), cell));
  }
  t.begin.push_back(static_cast<int>(t.index.size()));
  return t;
}

// The taps padded to `k` per output index (zero weights on index 0), so
// that the pass along a row is a fixed, branch-free sum.
struct FixedTaps {
  int k = 0;
  std::vector<int> index;
  std::vector<float> weight;
};

FixedTaps fixed_taps(const AreaTaps& t, int channels) {
  FixedTaps f;
  const int n = static_cast<int>(t.begin.size()) - 1;
  for (int d = 0; d < n; ++d) f.k = std::max(f.k, t.begin[d + 1] - t.begin[d]);
  f.index.assign(static_cast<size_t>(n) * f.k, 0);
  f.weight.assign(static_cast<size_t>(n) * f.k, 0.0f);
  for (int d = 0; d < n; ++d)
    for (int j = t.begin[d]; j < t.begin[d + 1]; ++j) {
      const size_t at = static_cast<size_t>(d) * f.k + (j - t.begin[d]);
      f.index[at] = t.index[j] * channels;  // the first channel's offset in the row
      f.weight[at] = t.weight[j];
    }
  return f;
}

// K > 0: the taps' count known at compile time (a scale under 2 has at most
// 3), so that the sum unrolls; K = 0: tx.k.
template <int CH, int K>
void along_row(const float* row, const FixedTaps& tx, uchar* out, int width) {
  const int k = K > 0 ? K : tx.k;
  for (int x = 0; x < width; ++x) {
    const int* idx = &tx.index[static_cast<size_t>(x) * k];
    const float* w = &tx.weight[static_cast<size_t>(x) * k];
    float v[CH] = {};
    for (int j = 0; j < k; ++j)
      for (int c = 0; c < CH; ++c) v[c] += w[j] * row[idx[j] + c];
    for (int c = 0; c < CH; ++c) out[x * CH + c] = cv::saturate_cast<uchar>(v[c]);
  }
}

}  // namespace

cv::Mat area_downsample(const cv::Mat& src, cv::Size size) {
  if (src.depth() != CV_8U || (src.channels() != 1 && src.channels() != 3) || size.width < 1 || size.height < 1 ||
      size.width > src.cols || size.height > src.rows)
    throw std::invalid_argument("area_downsample: CV_8UC1 or CV_8UC3 to a size no larger than the image");
  const int ch = src.channels();
  const AreaTaps ty = area_taps(src.rows, size.height);
  const FixedTaps tx = fixed_taps(area_taps(src.cols, size.width), ch);
  cv::Mat out(size, src.type());
  std::vector<float> rows(static_cast<size_t>(src.cols) * ch);
  for (int y = 0; y < size.height; ++y) {
    // The output row's input rows, weighted, as one row of floats.
    std::fill(rows.begin(), rows.end(), 0.0f);
    for (int k = ty.begin[y]; k < ty.begin[y + 1]; ++k) {
      const uchar* in = src.ptr<uchar>(ty.index[k]);
      const float w = ty.weight[k];
      float* acc = rows.data();
      const size_t n = rows.size();
      for (size_t i = 0; i < n; ++i) acc[i] += w * in[i];
    }
    // Then along the row.
    uchar* o = out.ptr<uchar>(y);
    if (ch == 3 && tx.k == 3) along_row<3, 3>(rows.data(), tx, o, size.width);
    else if (ch == 3) along_row<3, 0>(rows.data(), tx, o, size.width);
    else if (tx.k == 3) along_row<1, 3>(rows.data(), tx, o, size.width);
    else along_row<1, 0>(rows.data(), tx, o, size.width);
  }
  return out;
}

}  // namespace pushview
