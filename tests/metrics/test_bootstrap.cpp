// Bootstrap intervals of the summary metrics: identical runs differ by
// exactly nothing, a change on every scene is found and its size recovered,
// a change on one scene of many is within the spread, pooled line metrics
// stay pooled, results repeat for a seed, and bad settings are refused.
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "metrics/bootstrap.hpp"

using namespace pushview;

namespace {

SceneScore scene(const std::string& id, double iou, int branches, int recalled, bool hit = true) {
  SceneScore s;
  s.id = id;
  s.scored = true;
  s.completion_iou = iou;
  s.hidden_iou = 0.5 * iou;
  s.target_hit = hit;
  if (hit) s.size_error = 0.05;
  s.lines.branches = branches;
  s.lines.recalled = recalled;
  s.lines.lines = branches;
  s.lines.lines_matched = recalled;
  return s;
}

// 40 scenes with varied scores (a deterministic spread, no randomness).
std::vector<SceneScore> run_a() {
  std::vector<SceneScore> v;
  for (int i = 0; i < 40; ++i)
    v.push_back(scene("s" + std::to_string(i), 0.3 + 0.015 * (i % 37), 4 + i % 5, (i * 7) % (4 + i % 5 + 1)));
  return v;
}

}  // namespace

TEST_CASE("bootstrap: a run compared with itself differs by exactly zero", "[bootstrap]") {
  const auto a = run_a();
  const auto d = paired_deltas(a, a);
  REQUIRE(d.count("completion_iou"));
  REQUIRE(d.count("line_recall"));
  for (const auto& [m, p] : d) {
    INFO(m);
    CHECK(p.pairs == 40);
    CHECK(p.delta == 0.0);
    CHECK(p.interval.lo == 0.0);
    CHECK(p.interval.hi == 0.0);
    CHECK_FALSE(p.differs());
  }
}

TEST_CASE("bootstrap: the same gain on every scene is found, with its size", "[bootstrap]") {
  const auto a = run_a();
  auto b = a;
  for (auto& s : b) s.completion_iou += 0.1;
  const auto d = paired_deltas(a, b);
  const PairedDelta& iou = d.at("completion_iou");
  CHECK(iou.delta == Approx(0.1));
  // Paired: every resample holds the same +0.1, so the interval is the point.
  CHECK(iou.interval.lo == Approx(0.1));
  CHECK(iou.interval.hi == Approx(0.1));
  CHECK(iou.differs());
  CHECK_FALSE(d.at("line_recall").differs());  // untouched metrics stay at zero
}

TEST_CASE("bootstrap: one changed scene among forty is within the spread", "[bootstrap]") {
  const auto a = run_a();
  auto b = a;
  b[3].completion_iou += 0.4;  // +0.01 on the mean
  const PairedDelta iou = paired_deltas(a, b).at("completion_iou");
  CHECK(iou.delta == Approx(0.01));
  CHECK(iou.interval.lo <= 0.0);  // about a third of the resamples miss scene 3: 0 is inside
  CHECK(iou.interval.hi > 0.0);
  CHECK_FALSE(iou.differs());
}

TEST_CASE("bootstrap: the interval of one run holds its summary and pooled metrics stay in [0, 1]", "[bootstrap]") {
  const auto a = run_a();
  const Summary s = summarize(a);
  const auto iv = summary_intervals(a);
  for (const auto& m : {"completion_iou", "line_recall", "line_precision", "target_hit_rate", "size_mape"}) {
    INFO(m);
    REQUIRE(iv.count(m));
    const double v = *summary_value(s, m);
    CHECK(iv.at(m).contains(v));
    CHECK(iv.at(m).lo >= 0.0);
    CHECK(iv.at(m).hi <= 1.0);
  }
  // Spread scores give a real width; a constant metric gives none.
  CHECK(iv.at("completion_iou").hi - iv.at("completion_iou").lo > 0.02);
  CHECK(iv.at("size_mape").lo == Approx(0.05));
  CHECK(iv.at("size_mape").hi == Approx(0.05));
  // No scene has a push model: no interval, as the summary has no value.
  CHECK_FALSE(iv.count("push_outcome"));
}

TEST_CASE("bootstrap: pooled line recall is resampled by scene, not averaged per scene", "[bootstrap]") {
  // 20 scenes with 9 branches all recalled, 20 with one branch not recalled:
  // pooled recall 180/200 = 0.9, the mean of per-scene recalls 0.5.
  std::vector<SceneScore> v;
  for (int i = 0; i < 20; ++i) v.push_back(scene("big" + std::to_string(i), 0.5, 9, 9));
  for (int i = 0; i < 20; ++i) v.push_back(scene("small" + std::to_string(i), 0.5, 1, 0));
  const auto iv = summary_intervals(v);
  CHECK(iv.at("line_recall").contains(0.9));
  CHECK(iv.at("line_recall").lo > 0.75);  // a resample of 14 big scenes of 40: 126/152 = 0.83
  CHECK_FALSE(iv.at("line_recall").contains(0.5));
}

TEST_CASE("bootstrap: the same seed gives the same interval, pairs are matched by id", "[bootstrap]") {
  const auto a = run_a();
  auto b = a;
  for (size_t i = 0; i < b.size(); i += 3) b[i].completion_iou += 0.05;
  const auto d1 = paired_deltas(a, b), d2 = paired_deltas(a, b);
  CHECK(d1.at("completion_iou").interval.lo == d2.at("completion_iou").interval.lo);
  CHECK(d1.at("completion_iou").interval.hi == d2.at("completion_iou").interval.hi);
  // B in another order, with one scene A does not have and one unscored.
  auto shuffled = b;
  std::swap(shuffled[0], shuffled[39]);
  shuffled.push_back(scene("only_in_b", 1.0, 1, 1));
  shuffled[5].scored = false;
  const auto d3 = paired_deltas(a, shuffled);
  CHECK(d3.at("completion_iou").pairs == 39);
}

TEST_CASE("bootstrap: too few scenes give no interval; bad settings are refused", "[bootstrap]") {
  CHECK(summary_intervals({scene("one", 0.5, 1, 1)}).empty());
  CHECK(paired_deltas({scene("x", 0.5, 1, 1)}, {scene("y", 0.5, 1, 1)}).empty());
  BootstrapConfig bad;
  bad.resamples = 0;
  CHECK_THROWS_AS(summary_intervals(run_a(), bad), std::invalid_argument);
  bad = BootstrapConfig{};
  bad.level = 1.0;
  CHECK_THROWS_AS(paired_deltas(run_a(), run_a(), bad), std::invalid_argument);
}
