// The exact optimiser against the heuristics (issue 6's benchmark): per application and
// team size, the exact solver with a short and a long budget (time to proven optimum, gap
// at each), and the cost ratio to the exact solver's best of CA, RA, the sensor-set local
// search, EL+ECA (chunks learned by EL on another team of the same size) and the hybrid
// portfolio. One CSV row per run; every solution validated. Not a test: timings are noisy.
//   bench_exact [--apps ABCD] [--sizes 5,10,15,20,25] [--large 50] [--large-apps CD] [--short S] [--long S]
//               [--heuristic S] [--out FILE.csv]
// --large: sizes added for the applications of --large-apps (where the exact solver gets there).

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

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
  const bench::Options o(argc, argv,
                         {"--apps", "--sizes", "--large", "--large-apps", "--short", "--long", "--heuristic", "--out"});
  const std::string apps = o.text("--apps", "ABCD"), largeApps = o.text("--large-apps", "CD");
  const std::vector<int> baseSizes = o.list("--sizes", {5, 10, 15, 20, 25}), largeSizes = o.list("--large", {50});
  const double shortLimit = o.number("--short", 10), longLimit = o.number("--long", 60);
  const double heuristicLimit = o.number("--heuristic", 10);
  std::ofstream csv = bench::openCsv(o.text("--out", "out/bench/exact.csv"),
                                     "app,robots,algo,budget_s,seconds,first_solution_s,status,assigned,cost,"
                                     "cost_lower_bound,gap,flows,enumeration_complete,ratio_to_exact");
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("sbcorla-bench-exact-{}", ::getpid());
  std::filesystem::create_directories(dir);
  for (char letter : apps) {
    const auto app = parseApplication(std::string(1, letter));
    if (!app) return 2;
    std::vector<int> sizes = baseSizes;
    if (largeApps.find(letter) != std::string::npos) sizes.insert(sizes.end(), largeSizes.begin(), largeSizes.end());
    for (int robots : sizes) {
      const Problem p = generateApplication(*app, robots, 100 + static_cast<std::uint64_t>(robots));
      std::optional<SolutionFigures> exactBest;
      const auto run = [&](const std::string& algo, const nlohmann::json& params, double budget,
                           const SolverContext& context = {}) {
        SolveResult r = makeSolver(algo, params, context)->solve(p, Termination{}.timeLimit(budget));
        if (!validate(p, r.solution).valid()) {
          std::cerr << "invalid " << algo << " solution on " << letter << robots << "\n";
          std::exit(1);
        }
        if (algo == "exact" && (!exactBest || isBetter(r.figures, *exactBest))) exactBest = r.figures;
        const auto& x = r.stats.extra;
        std::string ratio;
        if (exactBest && !r.figures.assigned.empty() && r.figures.assigned.size() == exactBest->assigned.size() &&
            exactBest->cost > 0)
          ratio = fmt::format("{:.4f}", r.figures.cost / exactBest->cost);
        const std::string line = fmt::format(
            "{},{},{},{},{:.3f},{},{},{},{:.10g},{},{},{},{},{}", letter, robots, algo, budget, r.stats.elapsedSeconds,
            r.stats.firstSolutionSeconds >= 0 ? fmt::format("{:.4f}", r.stats.firstSolutionSeconds) : "",
            statusName(r.status), r.figures.assigned.size(), r.figures.cost,
            x.contains("cost_lower_bound") && x["cost_lower_bound"].is_number()
                ? fmt::format("{:.10g}", x["cost_lower_bound"].get<double>())
                : "",
            x.contains("gap") ? fmt::format("{:.6f}", x["gap"].get<double>()) : "",
            x.contains("flows") ? std::to_string(x["flows"].get<std::size_t>()) : "",
            x.contains("enumeration_complete") ? (x["enumeration_complete"].get<bool>() ? "1" : "0") : "", ratio);
        csv << line << "\n" << std::flush;
        std::cerr << line << "\n";
        return r;
      };
      const SolveResult quick = run("exact", nlohmann::json::object(), shortLimit);
      if (quick.status != SolveStatus::Optimal && longLimit > shortLimit)
        run("exact", nlohmann::json::object(), longLimit);
      run("ca", nlohmann::json::object(), heuristicLimit);
      run("ra", {{"seed", 1}}, heuristicLimit);
      run("sensors", {{"seed", 1}}, heuristicLimit);
      // EL learns on another team of the same size; ECA reuses its chunks here.
      const auto repo = dir / fmt::format("{}{}.db", letter, robots);
      {
        const Problem training = generateApplication(*app, robots, 200 + static_cast<std::uint64_t>(robots));
        ElParams params;
        params.seed = 1;
        const SolveResult learned = ElSolver(params).solve(training, Termination{}.timeLimit(60));
        openStore(repo)->storeChunks(harvestChunks(training, learned.solution));
      }
      SolverContext withStore;
      withStore.store = openStore(repo, StoreAccess::ReadOnly);
      run("eca", nlohmann::json::object(), heuristicLimit, withStore);
      run("hybrid", nlohmann::json::object(), heuristicLimit, withStore);
    }
  }
  std::filesystem::remove_all(dir);
  return 0;
}
