#pragma once
// Checks of option values, with messages that print ranges as the docs write them:
// "--mss: must be > 0, got 0".

#include <CLI/CLI.hpp>

namespace sbcorla::cli {

/// A finite number >= 0 (seconds, megabytes): refuses nan and inf.
[[nodiscard]] CLI::Validator nonNegativeFinite();
/// A finite number > 0.
[[nodiscard]] CLI::Validator positiveFinite();
/// A non-negative integer in decimal (seeds): refuses "-1" rather than wrapping it.
[[nodiscard]] CLI::Validator nonNegativeInteger();

}  // namespace sbcorla::cli
