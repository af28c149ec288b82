#include "sbcorla/model/success_estimates.hpp"

#include <stdexcept>
#include <string>

#include "sbcorla/model/team.hpp"

namespace sbcorla {

void SuccessEstimates::set(RobotId robot, SchemaId schema, double p) {
  if (!(p > 0.0 && p <= 1.0))
    throw std::invalid_argument("success estimate must be in (0, 1], got " + std::to_string(p));
  overrides_[{robot, schema}] = p;
}

double SuccessEstimates::of(const Team& team, RobotId robot, SchemaId schema) const {
  if (!overrides_.empty()) {
    const auto it = overrides_.find({robot, schema});
    if (it != overrides_.end()) return it->second;
  }
  return team.schema(schema).success;
}

}  // namespace sbcorla
