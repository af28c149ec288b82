#pragma once
/// @file roles.hpp
/// @brief Roles of robots in robot-independent structures (potential solutions, chunks):
/// role 0 is the robot being served ("self"), roles 1, 2, ... the other robots involved.

#include <cstdint>

namespace sbcorla {

using RoleIndex = std::uint8_t;
inline constexpr RoleIndex kSelfRole = 0;
inline constexpr RoleIndex kNoRole = 0xFF;  ///< no partner

}  // namespace sbcorla
