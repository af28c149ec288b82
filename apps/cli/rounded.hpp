#pragma once
// Costs as human text shows them: ten significant digits, so that a sum of decimals prints
// as 1176.8 and not 1176.7999999999997 (the JSON keeps every digit).

#include <string>

#include <fmt/format.h>

namespace sbcorla::cli {

[[nodiscard]] inline std::string roundedCost(double cost) { return fmt::format("{:.10g}", cost); }

}  // namespace sbcorla::cli
