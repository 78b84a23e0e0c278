// The running set of a bench's worst failures, the scenes whose cards the
// report shows (README, "Scaling out"): kept while the scenes finish, so that only
// those scenes get a 3D view and image files, not every failure.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <utility>

namespace pushview {

// Holds at most `capacity` (badness, id) pairs, worst first: larger badness,
// then the smaller id, the order of failure_list (report_html.hpp) over
// scenes sorted by id. After any sequence of offers it holds exactly the
// first `capacity` entries of that order over everything offered.
class WorstFailures {
 public:
  explicit WorstFailures(int capacity) : capacity_(capacity > 0 ? size_t(capacity) : 0) {}

  struct Offer {
    bool kept = false;                  // the scene is now among the worst
    std::optional<std::string> evicted;  // a scene that no longer is
  };
  // Precondition: each id offered once.
  Offer offer(double badness, const std::string& id);

  size_t size() const { return set_.size(); }

 private:
  struct WorseFirst {
    bool operator()(const std::pair<double, std::string>& a, const std::pair<double, std::string>& b) const {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    }
  };
  size_t capacity_;
  std::set<std::pair<double, std::string>, WorseFirst> set_;
};

}  // namespace pushview
