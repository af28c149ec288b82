#pragma once
// What the team assembler's files share (not installed).

#include <cstddef>
#include <limits>

#include "sbcorla/model/ids.hpp"

namespace sbcorla::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kHelperDepth = 4;               ///< how deep a helper may derive what it sends
constexpr RobotId kFreshSubject = kNoId - 1;  ///< memo keys: the first subject a sender holds nothing about
constexpr std::size_t kMemoEntries = std::size_t{1} << 18;  ///< what helpers can send: kept up to this many

}  // namespace sbcorla::detail
