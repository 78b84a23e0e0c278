// Names of the enums of result.hpp, as the data contract spells them.
#include "pipeline/config.hpp"
#include "pipeline/result.hpp"

namespace pushview {

const char* to_string(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::NoFruit: return "no_fruit";
    case Status::NotOccluded: return "not_occluded";
    case Status::NoBranch: return "no_branch";
  }
  return "no_fruit";
}

const char* to_string(TargetSource s) { return s == TargetSource::Request ? "request" : "auto"; }

const char* to_string(NoBranchReason r) {
  switch (r) {
    case NoBranchReason::None: return "none";
    case NoBranchReason::NoLines: return "no_lines";
    case NoBranchReason::NoneInFront: return "none_in_front";
    case NoBranchReason::OccluderWithoutDepth: return "occluder_without_depth";
    case NoBranchReason::FruitWithoutDepth: return "fruit_without_depth";
  }
  return "none";
}

}  // namespace pushview
