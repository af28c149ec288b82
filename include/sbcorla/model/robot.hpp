#pragma once
/// @file robot.hpp
/// @brief Robots: an id, a sensor set and a robot type.

#include <string>
#include <vector>

#include "sbcorla/model/ids.hpp"

namespace sbcorla {

/// @brief A robot of a team. `type` is the explicit label, or else the canonical sensor
/// string (sorted sensor names joined by '+'); robots of one type have the same schemas.
struct Robot {
  std::string id;
  std::vector<SensorId> sensors;  ///< sorted, distinct
  std::string typeLabel;          ///< as given in the file; empty when absent
  std::string type;               ///< resolved robot type (filled by Team::addRobot)
};

}  // namespace sbcorla
