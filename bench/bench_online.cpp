// The online repair of issue 19: random events (robots leave and join, sensors fail and
// are repaired) on teams of 25 and 100 robots of applications A-D. Per event: the repair's
// latency, robots served, cost, robots changed and links added/removed; every plan is
// validated and checked for robots that left. On a few sampled events the portfolio
// ("hybrid", from scratch on the same problem) runs for a fixed time, for the cost of the
// repaired plan against it. One CSV row per event; a Markdown summary per (app, size) on
// stdout. Not a test: timings are noisy.
//   bench_online [--robots 25,100] [--apps A,B,C,D] [--events 1000] [--seed S]
//                [--portfolio-seconds 5] [--portfolio-samples 10] [--out FILE.csv]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench_options.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/online/online_session.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/util/random.hpp"

namespace {

using namespace sbcorla;

struct Summary {
  std::string app;
  int robots = 0;
  std::vector<double> latency, wall;  // seconds
  double changed = 0, servedFraction = 0;
  std::vector<double> ratios;  // repaired / portfolio cost, at equal served
  int portfolioRuns = 0, portfolioMoreServed = 0, portfolioFewerServed = 0;
  int invalid = 0, leaverViolations = 0;
  std::size_t minTeam = 0, maxTeam = 0;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[std::min(i, v.size() - 1)];
}

OnlineEvent randomEvent(Rng& rng, const OnlineSession& s, std::vector<OnlineRobot>& gone, int size, int& nextId) {
  const auto& robots = s.state().robots();
  const auto pick = [&]() -> const OnlineRobot& { return robots[rng.below(robots.size())]; };
  OnlineEvent e;
  auto roll = rng.below(10);
  const std::size_t low = static_cast<std::size_t>(size) / 2, high = static_cast<std::size_t>(size) * 3 / 2;
  if (roll < 3 && robots.size() <= low) roll = 3;                // too few: join instead
  if (roll >= 3 && roll < 6 && robots.size() >= high) roll = 0;  // too many: leave instead
  if (roll < 3) {
    const OnlineRobot& r = pick();
    e.kind = OnlineEvent::Kind::Leave;
    e.robotId = r.id;
    gone.push_back(r);
  } else if (roll < 6) {
    // Like a robot that left or one still in the team, with a fresh id and nothing failed.
    const std::size_t k = rng.below(gone.size() + robots.size());
    const OnlineRobot& like = k < gone.size() ? gone[k] : robots[k - gone.size()];
    e.kind = OnlineEvent::Kind::Join;
    e.robot = {"x" + std::to_string(nextId++), like.sensors, like.typeLabel, {}};
  } else {
    const OnlineRobot& r = pick();
    const std::string name = r.sensors[rng.below(r.sensors.size())];
    e.kind = r.failed.contains(name) ? OnlineEvent::Kind::SensorRepaired : OnlineEvent::Kind::SensorFailed;
    e.robotId = r.id;
    e.sensor = name;
  }
  return e;
}

int leaversIn(const Problem& p, const TeamSolution& s, const std::set<std::string>& absent) {
  int bad = 0;
  for (const auto& n : s.nodes) {
    if (absent.contains(p.team.robot(n.robot).id)) ++bad;
    if (n.about != kNoId && absent.contains(p.team.robot(n.about).id)) ++bad;
  }
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  const bench::Options o(argc, argv,
                         {"--robots", "--apps", "--events", "--seed", "--portfolio-seconds", "--portfolio-samples",
                          "--portfolio", "--out"});
  const std::vector<int> sizes = o.list("--robots", {25, 100});
  const std::string appsText = o.text("--apps", "A,B,C,D");
  const int events = static_cast<int>(o.number("--events", 1000));
  const auto seed = static_cast<std::uint64_t>(o.number("--seed", 1));
  const double portfolioSeconds = o.number("--portfolio-seconds", 5);
  const int samples = static_cast<int>(o.number("--portfolio-samples", 10));
  const std::string portfolioAlgo = o.text("--portfolio", "hybrid");
  const std::string out = o.text("--out", "out/bench/online.csv");
  std::vector<Application> apps;
  {
    std::stringstream ss(appsText);
    for (std::string x; std::getline(ss, x, ',');) {
      const auto a = parseApplication(x);
      if (!a) {
        std::cerr << "unknown application: " << x << "\n";
        return 2;
      }
      apps.push_back(*a);
    }
  }
  std::ofstream csv = bench::openCsv(
      out,
      "app,robots,seed,event,kind,team,served,cost,latency_ms,wall_ms,kept,changed,links_added,links_removed,valid,"
      "leaver_nodes,portfolio_served,portfolio_cost,portfolio_valid");
  std::vector<Summary> summaries;
  for (Application app : apps)
    for (int size : sizes) {
      const std::string letter(applicationInfo(app).letter);
      Summary sum;
      sum.app = letter;
      sum.robots = size;
      const Problem start = generateApplication(app, size, seed);
      OnlineSession session(start);
      Rng rng(seed * 1000003 + static_cast<std::uint64_t>(app) * 1009 + static_cast<std::uint64_t>(size));
      std::vector<OnlineRobot> gone;
      std::set<std::string> absent;
      int nextId = 1;
      sum.minTeam = sum.maxTeam = start.team.robotCount();
      const int every = samples > 0 ? std::max(1, events / samples) : 0;
      for (int i = 0; i < events; ++i) {
        const OnlineEvent e = randomEvent(rng, session, gone, size, nextId);
        if (e.kind == OnlineEvent::Kind::Leave) absent.insert(e.robotId);
        const auto t0 = std::chrono::steady_clock::now();
        const PlanVersion& v = session.apply(e);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const Problem& p = session.problem();
        const bool valid = validate(p, v.solution).valid();
        const int leavers = leaversIn(p, v.solution, absent);
        const std::size_t team = p.team.robotCount();
        sum.latency.push_back(v.latencySeconds);
        sum.wall.push_back(wall);
        sum.changed += static_cast<double>(v.change.robotsChanged.size());
        sum.servedFraction += team ? static_cast<double>(v.figures.assigned.size()) / static_cast<double>(team) : 1;
        sum.invalid += valid ? 0 : 1;
        sum.leaverViolations += leavers;
        sum.minTeam = std::min(sum.minTeam, team);
        sum.maxTeam = std::max(sum.maxTeam, team);
        std::string portfolio = ",,";
        if (every > 0 && (i + 1) % every == 0 && sum.portfolioRuns < samples) {
          auto solver = makeSolver(portfolioAlgo);
          const auto r = solver->solve(p, Termination().timeLimit(portfolioSeconds));
          const bool pv = validate(p, r.solution).valid();
          ++sum.portfolioRuns;
          if (r.figures.assigned.size() == v.figures.assigned.size()) {
            if (r.figures.cost > 0) sum.ratios.push_back(v.figures.cost / r.figures.cost);  // none served: no ratio
          } else if (r.figures.assigned.size() > v.figures.assigned.size())
            ++sum.portfolioMoreServed;
          else
            ++sum.portfolioFewerServed;
          portfolio = fmt::format("{},{:.10g},{}", r.figures.assigned.size(), r.figures.cost, pv ? 1 : 0);
        }
        csv << fmt::format("{},{},{},{},{},{},{},{:.10g},{:.4f},{:.4f},{},{},{},{},{},{},{}\n", letter, size, seed,
                           i + 1, eventKindName(e.kind), team, v.figures.assigned.size(), v.figures.cost,
                           v.latencySeconds * 1e3, wall * 1e3, v.robotsKept, v.change.robotsChanged.size(),
                           v.change.linksAdded.size(), v.change.linksRemoved.size(), valid ? 1 : 0, leavers, portfolio);
      }
      csv << std::flush;
      std::cerr << fmt::format("{} {}: p50 {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms, invalid {}, leaver nodes {}\n",
                               letter, size, quantile(sum.latency, 0.5) * 1e3, quantile(sum.latency, 0.99) * 1e3,
                               quantile(sum.latency, 1.0) * 1e3, sum.invalid, sum.leaverViolations);
      summaries.push_back(std::move(sum));
    }

  std::cout << "| app | robots | team (min-max) | p50 ms | p99 ms | max ms | p99 target | robots changed (mean) | "
               "served | cost / portfolio (median, min-max) | portfolio serves more / fewer | invalid plans | "
               "leaver violations |\n";
  std::cout << "|---|---:|---:|---:|---:|---:|---|---:|---:|---|---:|---:|---:|\n";
  int bad = 0;
  for (const auto& s : summaries) {
    const auto n = static_cast<double>(s.latency.size());
    const double p99 = quantile(s.latency, 0.99) * 1e3;
    const double target = s.robots <= 25 ? 10 : 50;
    const std::string ratio =
        s.ratios.empty() ? std::string("-")
                         : fmt::format("{:.3f} ({:.3f}-{:.3f}, {} of {})", quantile(s.ratios, 0.5),
                                       quantile(s.ratios, 0), quantile(s.ratios, 1), s.ratios.size(), s.portfolioRuns);
    std::cout << fmt::format(
        "| {} | {} | {}-{} | {:.2f} | {:.2f} | {:.2f} | < {:.0f}: {} | {:.2f} | {:.1f}% | {} | {} / "
        "{} | {} | {} |\n",
        s.app, s.robots, s.minTeam, s.maxTeam, quantile(s.latency, 0.5) * 1e3, p99, quantile(s.latency, 1.0) * 1e3,
        target, p99 < target ? "met" : "missed", s.changed / n, 100 * s.servedFraction / n, ratio,
        s.portfolioMoreServed, s.portfolioFewerServed, s.invalid, s.leaverViolations);
    bad += s.invalid + s.leaverViolations;
  }
  std::cerr << "wrote " << out << "\n";
  return bad == 0 ? 0 : 1;
}
