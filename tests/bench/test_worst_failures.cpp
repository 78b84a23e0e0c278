// Tests of WorstFailures (src/bench/worst_failures.hpp): offered in any
// order, it keeps exactly the first N of the report's failure order
// (badness descending, then id ascending), and says whom it evicted.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <set>

#include "bench/worst_failures.hpp"

using pushview::WorstFailures;

TEST_CASE("worst failures: any offer order keeps the first N of the sorted order", "[report-cards]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + int(rng() % 60), cap = int(rng() % 12);
    std::vector<std::pair<double, std::string>> all;
    for (int i = 0; i < n; ++i)  // few distinct badness values: ties are common
      all.emplace_back(double(rng() % 5) * 0.5, "s" + std::to_string(1000 + i));
    std::vector<std::pair<double, std::string>> sorted = all;  // ids ascending, then stable by badness
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::set<std::string> expected;
    for (int i = 0; i < std::min(n, cap); ++i) expected.insert(sorted[i].second);

    std::shuffle(all.begin(), all.end(), rng);
    WorstFailures w(cap);
    std::set<std::string> held;
    for (const auto& [bad, id] : all) {
      const auto o = w.offer(bad, id);
      if (o.evicted) {
        REQUIRE(held.count(*o.evicted) == 1);
        held.erase(*o.evicted);
      }
      if (o.kept) held.insert(id);
      REQUIRE(held.size() == w.size());
      REQUIRE(int(held.size()) <= cap);
    }
    CHECK(held == expected);
  }
}

TEST_CASE("worst failures: capacity 0 keeps nothing", "[report-cards]") {
  WorstFailures w(0);
  const auto o = w.offer(10.0, "a");
  CHECK_FALSE(o.kept);
  CHECK_FALSE(o.evicted);
  CHECK(w.size() == 0);
}
