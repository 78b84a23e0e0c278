// Names of the enums of config.hpp and result.hpp, as the data contract spells them.
#include "pipeline/config.hpp"
#include "pipeline/result.hpp"

namespace pushview {

const char* to_string(FruitType t) {
  switch (t) {
    case FruitType::Apple: return "apple";
    case FruitType::Lemon: return "lemon";
    case FruitType::Orange: return "orange";
  }
  return "orange";
}

bool parse_fruit_type(const std::string& name, FruitType* out) {
  for (FruitType t : {FruitType::Apple, FruitType::Lemon, FruitType::Orange}) {
    if (name == to_string(t)) {
      *out = t;
      return true;
    }
  }
  return false;
}

const char* to_string(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::NoFruit: return "no_fruit";
    case Status::NotOccluded: return "not_occluded";
    case Status::NoBranch: return "no_branch";
  }
  return "no_fruit";
}

}  // namespace pushview
