// Percentile bootstrap of the summary metrics (see bootstrap.hpp).
#include "metrics/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace pushview {

namespace {

void check(const BootstrapConfig& cfg) {
  if (cfg.resamples < 1) throw std::invalid_argument("bootstrap: resamples must be at least 1");
  if (!(cfg.level > 0.0 && cfg.level < 1.0)) throw std::invalid_argument("bootstrap: level must lie in (0, 1)");
}

// The q-quantile of v (sorted in place), linear between order statistics.
double quantile(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

Interval percentile_interval(std::vector<double>& draws, double level) {
  return {quantile(draws, 0.5 * (1.0 - level)), quantile(draws, 0.5 * (1.0 + level))};
}

std::vector<const SceneScore*> scored(const std::vector<SceneScore>& scenes) {
  std::vector<const SceneScore*> out;
  for (const auto& s : scenes)
    if (s.scored) out.push_back(&s);
  return out;
}

// Draws `resamples` index sets of size n (with replacement) and hands each
// to `visit` as a list of indices.
template <class Visit>
void for_each_resample(size_t n, const BootstrapConfig& cfg, Visit&& visit) {
  std::mt19937_64 rng(cfg.seed);
  std::uniform_int_distribution<size_t> pick(0, n - 1);
  std::vector<size_t> idx(n);
  for (int r = 0; r < cfg.resamples; ++r) {
    for (auto& i : idx) i = pick(rng);
    visit(idx);
  }
}

std::vector<const SceneScore*> gather(const std::vector<const SceneScore*>& from, const std::vector<size_t>& idx) {
  std::vector<const SceneScore*> out;
  out.reserve(idx.size());
  for (size_t i : idx) out.push_back(from[i]);
  return out;
}

}  // namespace

std::map<std::string, Interval> summary_intervals(const std::vector<SceneScore>& scenes, const BootstrapConfig& cfg) {
  check(cfg);
  const auto pool = scored(scenes);
  std::map<std::string, Interval> out;
  if (pool.size() < 2) return out;
  std::map<std::string, std::vector<double>> draws;
  for_each_resample(pool.size(), cfg, [&](const std::vector<size_t>& idx) {
    const Summary s = summarize(gather(pool, idx));
    for (const auto& m : summary_metric_names())
      if (const auto v = summary_value(s, m)) draws[m].push_back(*v);
  });
  const Summary all = summarize(scenes);
  for (auto& [m, d] : draws)
    if (summary_value(all, m) && !d.empty()) out[m] = percentile_interval(d, cfg.level);
  return out;
}

std::map<std::string, PairedDelta> paired_deltas(const std::vector<SceneScore>& a, const std::vector<SceneScore>& b,
                                                 const BootstrapConfig& cfg) {
  check(cfg);
  std::map<std::string, const SceneScore*> b_by_id;
  for (const auto* s : scored(b)) b_by_id[s->id] = s;
  std::vector<const SceneScore*> pa, pb;
  for (const auto* s : scored(a))
    if (auto it = b_by_id.find(s->id); it != b_by_id.end()) pa.push_back(s), pb.push_back(it->second);
  std::map<std::string, PairedDelta> out;
  if (pa.size() < 2) return out;
  const Summary sa = summarize(pa), sb = summarize(pb);
  std::map<std::string, std::vector<double>> draws;
  for_each_resample(pa.size(), cfg, [&](const std::vector<size_t>& idx) {
    const Summary ra = summarize(gather(pa, idx)), rb = summarize(gather(pb, idx));
    for (const auto& m : summary_metric_names()) {
      const auto va = summary_value(ra, m), vb = summary_value(rb, m);
      if (va && vb) draws[m].push_back(*vb - *va);
    }
  });
  for (auto& [m, d] : draws) {
    const auto va = summary_value(sa, m), vb = summary_value(sb, m);
    if (!va || !vb || d.empty()) continue;
    PairedDelta p;
    p.pairs = static_cast<int>(pa.size());
    p.delta = *vb - *va;
    p.interval = percentile_interval(d, cfg.level);
    out[m] = p;
  }
  return out;
}

}  // namespace pushview
