// CA and RA on applications A-D at 5-25 robots under a fixed time limit: time to first
// solution and best cost, one CSV row per run (validated). Not a test: timings are noisy.
//   bench_asymtre [--time-limit S] [--seeds K] [--sizes 5,10,...] [--out FILE.csv]

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench_options.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"

int main(int argc, char** argv) {
  using namespace sbcorla;
  const bench::Options o(argc, argv, {"--time-limit", "--seeds", "--sizes", "--out"});
  const double timeLimit = o.number("--time-limit", 5);
  const int seeds = static_cast<int>(o.number("--seeds", 1));
  const std::vector<int> sizes = o.list("--sizes", {5, 10, 15, 20, 25});
  std::ofstream csv = bench::openCsv(o.text("--out", "out/bench/asymtre.csv"),
                                     "app,robots,seed,algo,time_limit_s,status,first_solution_s,elapsed_s,orderings,"
                                     "potential_solutions,assigned,complete,cost,valid");
  for (const auto& info : applications())
    for (int n : sizes)
      for (int seed = 1; seed <= seeds; ++seed) {
        const Problem p = generateApplication(info.app, n, static_cast<std::uint64_t>(seed));
        for (const char* algo : {"ca", "ra"}) {
          nlohmann::json params = nlohmann::json::object();
          if (std::string(algo) == "ra") params["trials"] = 1'000'000'000;  // run to the time limit
          auto solver = makeSolver(algo, params);
          const auto r = solver->solve(p, Termination().timeLimit(timeLimit));
          const bool valid = validate(p, r.solution).valid();
          const std::string row =
              fmt::format("{},{},{},{},{},{},{},{:.6f},{},{},{},{},{:.10g},{}", info.letter, n, seed, algo, timeLimit,
                          statusName(r.status),
                          r.stats.firstSolutionSeconds >= 0 ? fmt::format("{:.6f}", r.stats.firstSolutionSeconds) : "",
                          r.stats.elapsedSeconds, r.stats.iterations, r.stats.extra.value("potential_solutions", 0),
                          r.figures.assigned.size(), r.figures.complete ? 1 : 0, r.figures.cost, valid ? 1 : 0);
          csv << row << "\n" << std::flush;
          std::cerr << row << "\n";
          if (!valid) return 1;
        }
      }
  std::cerr << "wrote " << o.text("--out", "out/bench/asymtre.csv") << "\n";
  return 0;
}
