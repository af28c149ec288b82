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

#include "sbcorla/apps/application.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/model/validator.hpp"

int main(int argc, char** argv) {
  using namespace sbcorla;
  std::vector<int> sizes{5, 10, 15, 20, 25, 50, 100};
  std::string apps = "ABCD", out = "out/bench/el.csv";
  int seeds = 1, generations = 3, threads = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--sizes") {
      sizes.clear();
      std::stringstream ss(v);
      for (std::string x; std::getline(ss, x, ',');) sizes.push_back(std::stoi(x));
    } else if (k == "--apps") apps = v;
    else if (k == "--seeds") seeds = std::stoi(v);
    else if (k == "--generations") generations = std::stoi(v);
    else if (k == "--threads") threads = std::stoi(v);
    else if (k == "--out") out = v;
    else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  std::ofstream csv(out);
  if (!csv) {
    std::cerr << "cannot write " << out << "\n";
    return 2;
  }
  csv << "app,robots,seed,threads,genome_nodes,genome_connections,population,generations,init_s,"
         "per_generation_s,best_assigned,best_cost,best_fitness\n";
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
                        r.stats.extra.value("threads", 0), space.nodeCount(), space.connectionCount(), params.population,
                        trace.size() - 1, init, perGeneration, r.figures.assigned.size(), r.figures.cost,
                        r.stats.extra.value("best_fitness", 0.0));
        csv << row << "\n" << std::flush;
        std::cerr << row << "\n";
      }
    }
  }
  return 0;
}
