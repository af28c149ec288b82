#include "sbcorla/evolve/el_trace.hpp"

#include <fmt/format.h>

namespace sbcorla {

std::string elTraceCsv(const std::vector<ElGeneration>& trace) {
  std::string csv = "generation,best_fitness,cost,complexity,assigned,fulfilled_types,elapsed_s,mean_fitness\n";
  for (const ElGeneration& g : trace)
    csv += fmt::format("{},{:.6f},{:.10g},{},{},{},{:.4f},{:.6f}\n", g.generation, g.bestFitness, g.cost, g.complexity,
                       g.assigned, g.fulfilledTypes, g.elapsedSeconds, g.meanFitness);
  return csv;
}

}  // namespace sbcorla
