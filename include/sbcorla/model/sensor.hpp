#pragma once
/// @file sensor.hpp
/// @brief Environmental sensors (communication counts as one).

#include <string>

namespace sbcorla {

/// @brief A sensor; its cost is paid once per robot on which it is active.
struct Sensor {
  std::string name;
  double cost = 0.0;
};

}  // namespace sbcorla
