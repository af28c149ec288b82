#pragma once
// The memory budget every long command passes to the search (--memory-limit).

#include <optional>

#include <CLI/CLI.hpp>

#include "sbcorla/service/solve_request.hpp"

namespace sbcorla::cli {

/// Adds --memory-limit MB (default: service::kDefaultMemoryShare of the machine's memory) to `app`.
void addMemoryLimitOption(CLI::App* app, std::optional<double>& megabytes);

using service::memoryLimitBytes;

}  // namespace sbcorla::cli
