// The chunking loop against CA and RA (the dissertation's Figures 5.8-5.12, 5.15,
// 5.21-5.24): per application, EL learns on a few teams (seeds 1-2, 10 and 25 robots)
// into one repository (harvest time measured), then ECA, CA and RA solve unseen teams
// (seed 100 + size) at 5-25 robots, and ECA alone at 50 and 100. One CSV row per run;
// every solution validated. Not a test: timings are noisy.
//   bench_eca [--apps ABCD] [--sizes 5,10,15,20,25,50,100] [--time-limit S] [--out FILE.csv]

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench_options.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"

int main(int argc, char** argv) {
  using namespace sbcorla;
  const bench::Options o(argc, argv, {"--apps", "--sizes", "--time-limit", "--out"});
  const std::string apps = o.text("--apps", "ABCD");
  const std::vector<int> sizes = o.list("--sizes", {5, 10, 15, 20, 25, 50, 100});
  const double timeLimit = o.number("--time-limit", 5);
  std::ofstream csv = bench::openCsv(o.text("--out", "out/bench/eca.csv"),
                                     "app,robots,phase,algo,seconds,first_solution_s,search_first_s,assigned,complete,"
                                     "cost,chunks");
  const auto row = [&](const std::string& line) {
    csv << line << "\n" << std::flush;
    std::cerr << line << "\n";
  };
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("sbcorla-bench-eca-{}", ::getpid());
  std::filesystem::create_directories(dir);
  for (char letter : apps) {
    const auto app = parseApplication(std::string(1, letter));
    if (!app) return 2;
    const auto repoFile = dir / fmt::format("{}.db", letter);
    std::filesystem::remove(repoFile);
    {
      const auto repo = openStore(repoFile);
      for (int robots : {10, 25})
        for (std::uint64_t seed : {1, 2}) {
          const Problem p = generateApplication(*app, robots, seed);
          ElParams params;
          params.seed = seed;
          ElSolver el(params);
          const SolveResult r = el.solve(p, Termination{});
          const auto t0 = std::chrono::steady_clock::now();
          const auto chunks = harvestChunks(p, r.solution);
          const double harvest = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const auto stored = repo->storeChunks(chunks);
          row(fmt::format("{},{},learn,el,{:.4f},,,{},{},{:.10g},{}", letter, robots, r.stats.elapsedSeconds,
                          r.figures.assigned.size(), r.figures.complete, r.figures.cost, stored.added));
          row(fmt::format("{},{},harvest,harvest,{:.6f},,,,,,{}", letter, robots, harvest, chunks.size()));
        }
    }
    for (int robots : sizes) {
      const Problem p = generateApplication(*app, robots, 100 + static_cast<std::uint64_t>(robots));
      for (const char* algo : {"eca", "ca", "ra"}) {
        if (robots > 25 && std::string(algo) != "eca") continue;
        SolverContext context;
        if (std::string(algo) == "eca") context.store = openStore(repoFile, StoreAccess::ReadOnly);
        auto solver = makeSolver(algo, nlohmann::json::object(), context);
        Termination t;
        t.timeLimit(std::string(algo) == "eca" ? std::min(timeLimit, 1.0) : timeLimit);
        const SolveResult r = solver->solve(p, t);
        if (!validate(p, r.solution).valid()) {
          std::cerr << "invalid " << algo << " solution\n";
          return 1;
        }
        const double first = r.stats.firstSolutionSeconds;
        const double load = r.stats.extra.value("load_s", 0.0);
        row(fmt::format("{},{},solve,{},{:.4f},{},{},{},{},{:.10g},{}", letter, robots, algo, r.stats.elapsedSeconds,
                        first >= 0 ? fmt::format("{:.6f}", first) : "",
                        first >= 0 ? fmt::format("{:.6f}", first - load) : "", r.figures.assigned.size(),
                        r.figures.complete, r.figures.cost, r.stats.extra.value("chunks_relevant", 0)));
      }
    }
  }
  std::filesystem::remove_all(dir);
  return 0;
}
