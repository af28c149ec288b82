#pragma once
/// @file el_trace.hpp
/// @brief EL's per-generation trace as CSV (`sbcorla learn --trace`, study traces), the
/// input of scripts/plot_el.py and of the trace figures (5.16-5.17).

#include <string>
#include <vector>

#include "sbcorla/evolve/el_solver.hpp"

namespace sbcorla {

/// @brief Header `generation,best_fitness,cost,complexity,assigned,fulfilled_types,
/// elapsed_s,mean_fitness`, then one row per generation.
std::string elTraceCsv(const std::vector<ElGeneration>& trace);

}  // namespace sbcorla
