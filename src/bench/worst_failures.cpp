// Implements WorstFailures (worst_failures.hpp): a bounded ordered set.
#include "bench/worst_failures.hpp"

#include <iterator>

namespace pushview {

WorstFailures::Offer WorstFailures::offer(double badness, const std::string& id) {
  Offer o;
  if (capacity_ == 0) return o;
  std::pair<double, std::string> entry{badness, id};
  if (set_.size() == capacity_) {
    auto least = std::prev(set_.end());
    if (!WorseFirst{}(entry, *least)) return o;
    o.evicted = least->second;
    set_.erase(least);
  }
  set_.insert(std::move(entry));
  o.kept = true;
  return o;
}

}  // namespace pushview
