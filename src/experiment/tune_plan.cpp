#include "sbcorla/experiment/tune_plan.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {

std::vector<TuneRound> halvingSchedule(int candidates, int eta, int rounds, std::size_t seeds) {
  if (candidates < 1 || eta < 2 || rounds < 0 || seeds < 1)
    throw std::invalid_argument("halvingSchedule: needs candidates >= 1, eta >= 2, rounds >= 0, seeds >= 1");
  const auto next = [eta](int n) { return std::max(1, (n + eta - 1) / eta); };
  if (rounds == 0) {
    rounds = 1;
    for (int n = candidates; n > eta; n = next(n)) ++rounds;
  }
  std::vector<TuneRound> out;
  int n = candidates;
  for (int r = 0; r < rounds; ++r, n = next(n)) {
    // The last round runs on every seed; each earlier one on 1/eta of the next one's.
    double share = 1;
    for (int k = r; k < rounds - 1; ++k) share /= eta;
    const auto s = static_cast<std::size_t>(std::ceil(static_cast<double>(seeds) * share - 1e-9));
    out.push_back({n, std::clamp<std::size_t>(s, 1, seeds)});
  }
  return out;
}

std::vector<TuneRound> halvingSchedule(const TuneSpec& spec) {
  return halvingSchedule(spec.candidates, spec.eta, spec.rounds, spec.train.seeds.size());
}

namespace {

/// One value drawn from a domain. Numbers keep 3 significant digits, so that the CSV's
/// params cells and the best settings read like settings a person would write.
nlohmann::json draw(const ParamDomain& d, Rng& rng) {
  if (d.kind == ParamDomain::Kind::Choice) return d.choices[rng.below(d.choices.size())];
  const double u = rng.uniform();
  double v = d.log ? d.low * std::pow(d.high / d.low, u) : d.low + u * (d.high - d.low);
  if (d.integer) return static_cast<long long>(std::clamp(std::round(v), d.low, d.high));
  v = std::stod(fmt::format("{:.3g}", v));
  return std::clamp(v, d.low, d.high);
}

}  // namespace

std::vector<TuneCandidate> sampleCandidates(const TuneSpec& spec) {
  std::vector<TuneCandidate> out;
  out.push_back({0, spec.fixed});
  std::set<std::string> seen{spec.fixed.dump()};
  const Rng root(spec.tuneSeed);
  for (int id = 1; id < spec.candidates; ++id) {
    Rng rng = root.split(static_cast<std::uint64_t>(id));
    for (int attempt = 0; attempt < 100; ++attempt) {
      nlohmann::json p = spec.fixed;
      for (const ParamDomain& d : spec.space) p[d.key] = draw(d, rng);
      try {
        (void)elParamsFromJson(p);
      } catch (const std::invalid_argument&) {
        continue;  // a combination the table's rules reject (e.g. selected > population)
      }
      if (!seen.insert(p.dump()).second) continue;
      out.push_back({static_cast<int>(out.size()), std::move(p)});
      break;
    }
  }
  return out;
}

RunSpec tuneRun(std::string_view series, Application app, int robots, std::uint64_t seed, const nlohmann::json& params,
                double timeLimit) {
  RunSpec r;
  r.kind = RunKind::Solve;
  r.series = std::string(series);
  r.app = app;
  r.robots = robots;
  r.seed = seed;
  r.algorithm = "el";
  r.params = params;
  // A solve run keeps the solver's default threads (all cores); tuning runs are compared on
  // time too, so each runs on one thread like a learn run, whatever runs beside it.
  r.params["threads"] = 1;
  r.timeLimit = timeLimit;
  return r;
}

}  // namespace sbcorla
