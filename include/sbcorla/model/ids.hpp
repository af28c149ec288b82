#pragma once
/// @file ids.hpp
/// @brief Dense integer handles for the entities of a team (indices into the Team's lists).

#include <cstdint>
#include <limits>

namespace sbcorla {

using SensorId = std::uint32_t;  ///< index into Team::sensors()
using TypeId = std::uint32_t;    ///< index into Team::infoTypes()
using SchemaId = std::uint32_t;  ///< index into Team::schemas()
using RobotId = std::uint32_t;   ///< index into Team::robots()

/// @brief "No entity": an absent output type, a non-relational instance's partner, ...
inline constexpr std::uint32_t kNoId = std::numeric_limits<std::uint32_t>::max();

}  // namespace sbcorla
