#include "sbcorla/experiment/tune_report.hpp"

#include <fmt/format.h>

#include "sbcorla/evolve/el_params.hpp"

namespace sbcorla {

namespace {

std::string letter(Application app) { return std::string(applicationInfo(app).letter); }

std::string valueText(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

/// `params` with the value of every searched key the candidate leaves at its default spelled
/// out, so that a reader sees the defaults' values beside the tuned ones.
nlohmann::json spelledOut(const TuneSpec& spec, const nlohmann::json& params) {
  const nlohmann::json defaults = toJson(elParamTable().defaults());
  nlohmann::json p = params;
  for (const ParamDomain& d : spec.space)
    if (!p.contains(d.key) && defaults.contains(d.key)) p[d.key] = defaults[d.key];
  return p;
}

nlohmann::json scoreJson(const CandidateScore& s) {
  return {{"candidate", s.candidate}, {"mean_rank", s.meanRank},       {"mean_unserved", s.meanUnserved},
          {"mean_cost", s.meanCost},  {"mean_seconds", s.meanSeconds}, {"teams", s.teams},
          {"complete", s.complete}};
}

nlohmann::json comparisonJson(const TuneComparison& c) {
  return {{"teams", c.teams},
          {"both_complete", c.bothComplete},
          {"cost_ratio", c.costRatio ? nlohmann::json(*c.costRatio) : nlohmann::json()},
          {"default_cost", c.defaultCost},
          {"tuned_cost", c.tunedCost},
          {"default_served", c.defaultServed},
          {"tuned_served", c.tunedServed},
          {"default_complete", c.defaultComplete},
          {"tuned_complete", c.tunedComplete},
          {"default_seconds", c.defaultSeconds},
          {"tuned_seconds", c.tunedSeconds}};
}

/// "0.953 (9), 100%/97%, 0.01/0.46 s": cost ratio (teams both complete), served, time.
std::string comparisonText(const TuneComparison& c) {
  return fmt::format("{} ({}), {:.0f}%/{:.0f}%, {:.2f}/{:.2f} s",
                     c.costRatio ? fmt::format("{:.3f}", *c.costRatio) : "-", c.bothComplete, 100 * c.tunedServed,
                     100 * c.defaultServed, c.tunedSeconds, c.defaultSeconds);
}

std::string yamlList(const auto& values) {
  std::string out;
  for (const auto& v : values) out += (out.empty() ? "" : ", ") + fmt::format("{}", v);
  return "[" + out + "]";
}

/// A flat JSON object as a YAML flow mapping ({population: 120, fitness_proportionate: false}).
std::string yamlFlow(const nlohmann::json& params) {
  std::string out;
  for (const auto& item : params.items()) out += (out.empty() ? "" : ", ") + item.key() + ": " + item.value().dump();
  return "{" + out + "}";
}

}  // namespace

std::string setFlags(const nlohmann::json& params) {
  std::string out;
  for (const auto& item : params.items())
    out += (out.empty() ? "" : " ") + fmt::format("--set {}={}", item.key(), valueText(item.value()));
  return out;
}

std::string bestSettingsYaml(const TuneSpec& spec, const TuneResult& result) {
  std::string out = fmt::format(
      "# EL's best settings per application, found by `sbcorla tune` (tune {}, variant {}, tune seed {}).\n"
      "# `params` goes into a study block's params; `set` is the same for `sbcorla solve --algo el`.\n"
      "# Keys not listed keep Table A.3's defaults. Candidate 0 is the defaults themselves.\n"
      "tune: {}\nvariant: {}\napps:\n",
      spec.name, spec.variant, spec.tuneSeed, spec.name, spec.variant);
  for (const TuneAppResult& a : result.apps) {
    const nlohmann::json& p = result.candidates[static_cast<std::size_t>(a.best)].params;
    out += fmt::format("  {}:\n    candidate: {}\n    params: {}\n    set: \"{}\"\n", letter(a.app), a.best,
                       yamlFlow(p), setFlags(p));
    out += fmt::format("    train_mean_rank: {:.4g}  # the defaults: {:.4g}\n", a.bestScore.meanRank,
                       a.defaultScore.meanRank);
  }
  return out;
}

nlohmann::json tuneReportJson(const TuneSpec& spec, const TuneResult& result) {
  nlohmann::json j;
  j["tune"] = spec.name;
  j["variant"] = spec.variant;
  j["tune_seed"] = spec.tuneSeed;
  j["eta"] = spec.eta;
  j["train"] = {{"robots", spec.train.robots}, {"seeds", spec.train.seeds}, {"time_limit", spec.train.timeLimit}};
  j["test"] = {{"robots", spec.test.robots}, {"seeds", spec.test.seeds}, {"time_limit", spec.test.timeLimit}};
  j["defaults"] = spelledOut(spec, nlohmann::json::object());
  nlohmann::json space = nlohmann::json::array();
  for (const ParamDomain& d : spec.space) {
    nlohmann::json s = {{"key", d.key}};
    if (d.kind == ParamDomain::Kind::Choice)
      s["choices"] = d.choices;
    else
      s.update({{"min", d.low}, {"max", d.high}, {"log", d.log}, {"integer", d.integer}});
    space.push_back(s);
  }
  j["space"] = space;
  j["schedule"] = nlohmann::json::array();
  for (const TuneRound& r : result.schedule)
    j["schedule"].push_back({{"candidates", r.candidates}, {"seeds", r.seeds}});
  j["candidates"] = nlohmann::json::array();
  for (const TuneCandidate& c : result.candidates) j["candidates"].push_back({{"id", c.id}, {"params", c.params}});
  j["apps"] = nlohmann::json::object();
  for (const TuneAppResult& a : result.apps) {
    nlohmann::json app;
    app["best"] = a.best;
    app["params"] = result.candidates[static_cast<std::size_t>(a.best)].params;
    app["params_spelled_out"] = spelledOut(spec, app["params"]);
    app["set"] = setFlags(app["params"]);
    app["train"] = {{"best", scoreJson(a.bestScore)}, {"defaults", scoreJson(a.defaultScore)}};
    app["rounds"] = nlohmann::json::array();
    for (const TuneRoundResult& r : a.rounds) {
      nlohmann::json round = {{"seeds", r.seeds}, {"kept", r.kept}, {"scores", nlohmann::json::array()}};
      for (const CandidateScore& s : r.scores) round["scores"].push_back(scoreJson(s));
      app["rounds"].push_back(round);
    }
    app["importance"] = nlohmann::json::array();
    for (const ParamImportance& p : a.importance) {
      nlohmann::json imp = {{"key", p.key}, {"spread", p.spread}, {"bins", nlohmann::json::array()}};
      imp["spearman"] = p.spearman ? nlohmann::json(*p.spearman) : nlohmann::json();
      for (const auto& [label, mean] : p.bins) imp["bins"].push_back({{"values", label}, {"mean_rank", mean}});
      app["importance"].push_back(imp);
    }
    app["train"]["comparison"] = comparisonJson(a.train);
    if (a.test) app["test"] = comparisonJson(*a.test);
    j["apps"][letter(a.app)] = app;
  }
  return j;
}

std::string tuneSummaryText(const TuneSpec& spec, const TuneResult& result) {
  std::string out =
      fmt::format("tune {} ({}): {} candidates, rounds", spec.name, spec.variant, result.candidates.size());
  for (const TuneRound& r : result.schedule) out += fmt::format(" {}x{}", r.candidates, r.seeds);
  out += fmt::format(" (candidates x seeds, {} sizes each)\n\n", spec.train.robots.size());
  out += fmt::format("{:<4}{:>5}  {:>11}  {:<36}  {}\n", "app", "best", "train rank", "training teams",
                     "unseen test teams");
  for (const TuneAppResult& a : result.apps)
    out += fmt::format("{:<4}{:>5}  {:>11}  {:<36}  {}\n", letter(a.app), a.best,
                       fmt::format("{:.2f}/{:.2f}", a.bestScore.meanRank, a.defaultScore.meanRank),
                       comparisonText(a.train), a.test ? comparisonText(*a.test) : "-");
  out +=
      "\n(tuned/defaults. Teams: mean tuned/default cost ratio over the teams both served completely (how many), "
      "robots served, EL's mean time)\n";
  for (const TuneAppResult& a : result.apps) {
    out += fmt::format("\n{}: {}\n", letter(a.app),
                       a.best == 0 ? std::string("the defaults (Table A.3) stay best")
                                   : setFlags(result.candidates[static_cast<std::size_t>(a.best)].params));
    out += "   importance (spread of the binned mean rank; Spearman rho):";
    for (const ParamImportance& p : a.importance)
      out += fmt::format(" {} {:.2f}{}", p.key, p.spread, p.spearman ? fmt::format(" ({:+.2f})", *p.spearman) : "");
    out += "\n";
  }
  return out;
}

std::string comparisonStudyYaml(const TuneSpec& spec, const TuneResult& result, const std::string& command) {
  std::string blocks;
  for (const TuneAppResult& a : result.apps)
    for (bool tuned : {false, true}) {
      nlohmann::json p = result.candidates[static_cast<std::size_t>(tuned ? a.best : 0)].params;
      p["threads"] = 1;  // as tuneRun: the same run keys as the tune's own test runs
      blocks += fmt::format(
          "  - {{kind: solve, series: {}, apps: [{}], robots: {}, seeds: {}, algorithms: [el], time_limit: {},\n"
          "     params: {}}}\n",
          tuned ? kTestTunedSeries : kTestDefaultSeries, letter(a.app), yamlList(spec.test.robots),
          yamlList(spec.test.seeds), formatSeconds(spec.test.timeLimit), yamlFlow(p));
    }
  return fmt::format(
      "# EL with the settings `sbcorla tune` chose per application against Table A.3's defaults, on teams the\n"
      "# tuning never saw (seeds {}). Generated by\n#   {}\n"
      "# (tune {}, variant {}); docs/tuning.md. Both variants are the same runs.\n"
      "study: tuned_vs_default\n"
      "description: EL tuned (sbcorla tune) against Table A.3's defaults on unseen teams\n"
      "figures: [\"Table A.3\"]  # the parameters tuned (the dissertation's future work; no figure of its own)\n"
      "quick:\n{}full:\n{}",
      yamlList(spec.test.seeds), command, spec.name, spec.variant, blocks, blocks);
}

}  // namespace sbcorla
