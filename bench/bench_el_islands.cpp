// EL on islands against one population for the same evaluations (docs/evolve.md, "Islands"):
// for each seed, one island of P individuals and K islands of P/K each, the same generations
// (so the same number of individuals evaluated, less the copies of identical genomes), with
// --keep-going; the best solution (robots served, then cost) after them; and the K-island run
// again on each thread count, for its wall time. One CSV row per run. Not a test: timings
// are noisy, and one machine's.
//   bench_el_islands [--app A] [--robots 50] [--seeds 1,2,3] [--population 400] [--islands 4]
//                    [--generations 40] [--interval 10] [--migrants 2] [--threads 1,2]
//                    [--out FILE.csv]

#include <chrono>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench_options.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"

int main(int argc, char** argv) {
  using namespace sbcorla;
  const bench::Options o(argc, argv,
                         {"--app", "--robots", "--seeds", "--population", "--islands", "--generations", "--interval",
                          "--migrants", "--threads", "--out"});
  const auto app = parseApplication(o.text("--app", "A"));
  if (!app) {
    std::cerr << "unknown application\n";
    return 2;
  }
  const int robots = static_cast<int>(o.number("--robots", 50));
  const std::vector<int> seeds = o.list("--seeds", {1, 2, 3});
  const int population = static_cast<int>(o.number("--population", 400));
  const int islands = static_cast<int>(o.number("--islands", 4));
  const std::vector<int> threadCounts = o.list("--threads", {1, 2});
  std::ofstream csv = bench::openCsv(o.text("--out", "out/bench/el_islands.csv"),
                                     "app,robots,seed,islands,population_per_island,generations,threads,evaluations,"
                                     "best_assigned,best_cost,best_fitness,wall_s");
  for (int seed : seeds) {
    const Problem p = generateApplication(*app, robots, static_cast<std::uint64_t>(seed));
    for (int k : {1, islands})
      for (int threads : threadCounts) {
        if (k == 1 && threads != threadCounts.front()) continue;  // the single population once
        ElParams params;
        params.seed = static_cast<std::uint64_t>(seed);
        params.islands = k;
        params.population = population / k;
        params.generations = static_cast<int>(o.number("--generations", 40));
        params.noImprovement = params.generations + 1;
        params.stopWhenComplete = false;
        params.migrationInterval = static_cast<int>(o.number("--interval", 10));
        params.migrants = static_cast<int>(o.number("--migrants", 2));
        params.threads = threads;
        ElSolver el(params);
        const auto start = std::chrono::steady_clock::now();
        const SolveResult r = el.solve(p, Termination{});
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!validate(p, r.solution).valid()) {
          std::cerr << "invalid EL solution, seed " << seed << "\n";
          return 1;
        }
        const std::string row = fmt::format(
            "{},{},{},{},{},{},{},{},{},{:.10g},{:.4f},{:.3f}", o.text("--app", "A"), robots, seed, k,
            params.population, params.generations, threads, r.stats.extra.value("evaluations", std::uint64_t{0}),
            r.figures.assigned.size(), r.figures.cost, r.stats.extra.value("best_fitness", 0.0), wall);
        csv << row << "\n" << std::flush;
        std::cerr << row << "\n";
      }
  }
  return 0;
}
