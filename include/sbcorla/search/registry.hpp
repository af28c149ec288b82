#pragma once
/// @file registry.hpp
/// @brief Maps `--algo` names to solvers. Parameters come as a JSON object whose keys are
/// the algorithm's parameter names; unknown keys and bad values are rejected.

#include <functional>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/search/solver.hpp"

namespace sbcorla {

struct SolverEntry {
  std::string_view name;
  std::string_view summary;
  std::vector<std::string_view> parameters;  ///< the keys `make` accepts
  std::function<std::unique_ptr<Solver>(const nlohmann::json& params)> make;
};

/// @brief Every registered solver, in a fixed order.
std::span<const SolverEntry> solverRegistry();

/// @brief Builds solver `name` with `params` (e.g. {"trials": 100, "seed": 3}); throws
/// std::invalid_argument for an unknown name, an unknown parameter or a bad value.
std::unique_ptr<Solver> makeSolver(std::string_view name, const nlohmann::json& params = nlohmann::json::object());

}  // namespace sbcorla
