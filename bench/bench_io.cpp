// Parsing, writing, generating and validating at scale: the parser must stay linear
// (1000 robots well under a second). Run through scripts/bench.sh for CSV output.

#include <benchmark/benchmark.h>

#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/problem_writer.hpp"
#include "sbcorla/model/validator.hpp"

namespace {

using namespace sbcorla;

Application appOf(const benchmark::State& state) { return static_cast<Application>(state.range(0)); }

void label(benchmark::State& state) {
  state.SetLabel(std::string(applicationInfo(appOf(state)).letter) + "/" + std::to_string(state.range(1)));
}

void BM_ParseTeam(benchmark::State& state) {
  const Problem p = generateApplication(appOf(state), static_cast<int>(state.range(1)), 1);
  const std::string text = teamToYaml(p.team);
  for (auto _ : state) {
    auto parsed = parseTeamText(text, "team.yaml");
    benchmark::DoNotOptimize(parsed);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  label(state);
}

void BM_WriteTeam(benchmark::State& state) {
  const Problem p = generateApplication(appOf(state), static_cast<int>(state.range(1)), 1);
  for (auto _ : state) benchmark::DoNotOptimize(teamToYaml(p.team));
  label(state);
}

void BM_Generate(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(generateApplication(appOf(state), static_cast<int>(state.range(1)), 1));
  label(state);
}

/// Application A with every self-localising robot served alone (ps1 -> ms_goto <- ps2).
TeamSolution selfServed(const Problem& p) {
  const Team& t = p.team;
  TeamSolution s;
  const auto f1 = *t.findInfoType("f1"), f4 = *t.findInfoType("f4"), f5 = *t.findInfoType("f5");
  for (RobotId r = 0; r < t.robotCount(); ++r) {
    std::optional<SchemaId> loc;
    for (const char* name : {"ps1_gps", "ps1_laser"})
      if (!loc && t.hasSchema(r, *t.findSchema(name))) loc = t.findSchema(name);
    if (!loc) continue;
    const auto a = s.add({r, *loc, Role::None, kNoId});
    const auto g = s.add({r, *t.findSchema("ps2"), Role::None, kNoId});
    const auto m = s.add({r, *t.findSchema("ms_goto"), Role::None, kNoId});
    s.connect(NodeRef::instance(a), NodeRef::instance(m), f1);
    s.connect(NodeRef::instance(g), NodeRef::instance(m), f4);
    s.connect(NodeRef::instance(m), NodeRef::goal(r), f5);
  }
  return s;
}

void BM_ValidateA(benchmark::State& state) {
  const Problem p = generateApplication(Application::A, static_cast<int>(state.range(0)), 1);
  const TeamSolution s = selfServed(p);
  if (!validate(p, s).valid()) state.SkipWithError("benchmark solution is not valid");
  for (auto _ : state) benchmark::DoNotOptimize(validate(p, s));
  state.SetLabel(std::to_string(s.nodes.size()) + " nodes");
  state.SetComplexityN(state.range(0));
}

void appsBySize(benchmark::internal::Benchmark* b) {
  for (int app = 0; app < 4; ++app)
    for (int n : {100, 1000, 5000}) b->Args({app, n});
}

BENCHMARK(BM_ParseTeam)->Apply(appsBySize)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteTeam)->Apply(appsBySize)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Generate)->Apply(appsBySize)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ValidateA)->RangeMultiplier(10)->Range(100, 10000)->Unit(benchmark::kMillisecond)->Complexity();

}  // namespace

BENCHMARK_MAIN();
