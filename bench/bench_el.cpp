// EL time per generation on applications A-D (the dissertation's Figures 5.13-5.14): for
// each size, the default parameters of Table A.3 with --keep-going, the initial
// population plus G evolved generations; one CSV row per run. Not a test: timings are noisy.
//   bench_el [--sizes 5,10,15,20,25,50,100] [--apps ABCD] [--seeds K] [--generations G]
//            [--threads T] [--out FILE.csv]

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench_options.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"

int main(int argc, char** argv) {
  using namespace sbcorla;
  const bench::Options o(argc, argv, {"--sizes", "--apps", "--seeds", "--generations", "--threads", "--out"});
  const std::vector<int> sizes = o.list("--sizes", {5, 10, 15, 20, 25, 50, 100});
  const std::string apps = o.text("--apps", "ABCD");
  const int seeds = static_cast<int>(o.number("--seeds", 1));
  const int generations = static_cast<int>(o.number("--generations", 3));
  const int threads = static_cast<int>(o.number("--threads", 0));
  std::ofstream csv = bench::openCsv(o.text("--out", "out/bench/el.csv"),
                                     "app,robots,seed,threads,genome_nodes,genome_connections,population,generations,"
                                     "init_s,per_generation_s,best_assigned,best_cost,best_fitness");
  for (char letter : apps) {
    const auto app = parseApplication(std::string(1, letter));
    if (!app) {
      std::cerr << "unknown application " << letter << "\n";
      return 2;
    }
    for (int robots : sizes) {
      for (int seed = 1; seed <= seeds; ++seed) {
        const Problem p = generateApplication(*app, robots, static_cast<std::uint64_t>(seed));
        ElParams params;
        params.seed = static_cast<std::uint64_t>(seed);
        params.stopWhenComplete = false;
        params.noImprovement = generations + 1;
        params.threads = threads;
        ElSolver el(params);
        Termination t;
        t.iterationLimit(static_cast<std::uint64_t>(generations) + 1);
        const SolveResult r = el.solve(p, t);
        if (!validate(p, r.solution).valid()) {
          std::cerr << "invalid EL solution for " << letter << robots << "\n";
          return 1;
        }
        const auto& trace = el.trace();
        const double init = trace.front().elapsedSeconds;
        const double perGeneration =
            trace.size() > 1 ? (trace.back().elapsedSeconds - init) / static_cast<double>(trace.size() - 1) : init;
        const GenomeSpace space(p);
        const std::string row =
            fmt::format("{},{},{},{},{},{},{},{},{:.4f},{:.4f},{},{:.10g},{:.4f}", letter, robots, seed,
                        r.stats.extra.value("threads", 0), space.nodeCount(), space.connectionCount(),
                        params.population, trace.size() - 1, init, perGeneration, r.figures.assigned.size(),
                        r.figures.cost, r.stats.extra.value("best_fitness", 0.0));
        csv << row << "\n" << std::flush;
        std::cerr << row << "\n";
      }
    }
  }
  return 0;
}
