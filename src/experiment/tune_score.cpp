#include "sbcorla/experiment/tune_score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/experiment/run_record.hpp"
#include "sbcorla/experiment/run_spec.hpp"

namespace sbcorla {

bool betterOutcome(const RunOutcome& a, const RunOutcome& b) {
  if (a.unserved != b.unserved) return a.unserved < b.unserved;
  return a.cost < b.cost - 1e-9 * std::max(1.0, std::abs(b.cost));
}

std::map<std::string, RunOutcome> outcomesByKey(const CsvTable& table) {
  const std::size_t n = identityColumns().size();
  const std::size_t robots = table.column("robots"), assigned = table.column("assigned"), cost = table.column("cost"),
                    complete = table.column("complete"), valid = table.column("valid"), status = table.column("status"),
                    seconds = table.column("total_s");
  const auto number = [](const std::string& s) {
    try {
      return s.empty() ? 0.0 : std::stod(s);
    } catch (const std::exception&) {
      return 0.0;
    }
  };
  std::map<std::string, RunOutcome> out;
  for (const auto& row : table.rows) {
    if (row.size() < table.header.size()) continue;
    RunOutcome o;
    const auto team = static_cast<std::size_t>(number(row[robots]));
    o.seconds = number(row[seconds]);
    if (row[status] == "error" || row[valid] != "true") {
      // A run that failed tells nothing good of its settings: it ranks last.
      o.unserved = team;
      o.cost = std::numeric_limits<double>::infinity();
    } else {
      const auto served = static_cast<std::size_t>(number(row[assigned]));
      o.unserved = team > served ? team - served : 0;
      o.cost = number(row[cost]);
      o.complete = row[complete] == "true";
    }
    out.emplace(joinKey(std::vector<std::string>(row.begin(), row.begin() + static_cast<long>(n))), o);
  }
  return out;
}

std::vector<CandidateScore> rankCandidates(const std::vector<int>& ids,
                                           const std::vector<std::vector<RunOutcome>>& outcomes) {
  std::vector<CandidateScore> out(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) out[i].candidate = ids[i];
  const std::size_t teams = outcomes.empty() ? 0 : outcomes.front().size();
  std::vector<double> costSum(ids.size(), 0);
  for (std::size_t t = 0; t < teams; ++t) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      // Rank 1 + the candidates strictly better + half of those tied: ties share their ranks.
      double rank = 1;
      for (std::size_t j = 0; j < ids.size(); ++j) {
        if (j == i) continue;
        if (betterOutcome(outcomes[j][t], outcomes[i][t]))
          rank += 1;
        else if (!betterOutcome(outcomes[i][t], outcomes[j][t]))
          rank += 0.5;
      }
      const RunOutcome& o = outcomes[i][t];
      CandidateScore& s = out[i];
      s.meanRank += rank;
      s.meanUnserved += static_cast<double>(o.unserved);
      s.meanSeconds += o.seconds;
      if (o.complete) ++s.complete, costSum[i] += o.cost;
      ++s.teams;
    }
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    CandidateScore& s = out[i];
    if (s.teams == 0) continue;
    const auto n = static_cast<double>(s.teams);
    s.meanRank /= n;
    s.meanUnserved /= n;
    s.meanSeconds /= n;
    s.meanCost = s.complete ? costSum[i] / static_cast<double>(s.complete) : 0;
  }
  return out;
}

bool betterScore(const CandidateScore& a, const CandidateScore& b) {
  if (std::abs(a.meanRank - b.meanRank) > 1e-9) return a.meanRank < b.meanRank;
  if (std::abs(a.meanUnserved - b.meanUnserved) > 1e-9) return a.meanUnserved < b.meanUnserved;
  return a.candidate < b.candidate;
}

TuneComparison compareOutcomes(const std::vector<RunOutcome>& defaults, const std::vector<RunOutcome>& tuned,
                               const std::vector<int>& robots) {
  TuneComparison c;
  c.teams = robots.size();
  double ratio = 0, all = 0;
  std::size_t ratios = 0;
  const auto served = [](const RunOutcome& o, int n) {
    return static_cast<double>(n) - static_cast<double>(std::min<std::size_t>(o.unserved, static_cast<std::size_t>(n)));
  };
  for (std::size_t t = 0; t < robots.size(); ++t) {
    const RunOutcome &d = defaults[t], &u = tuned[t];
    all += robots[t];
    c.defaultServed += served(d, robots[t]);
    c.tunedServed += served(u, robots[t]);
    c.defaultComplete += d.complete ? 1 : 0;
    c.tunedComplete += u.complete ? 1 : 0;
    c.defaultSeconds += d.seconds;
    c.tunedSeconds += u.seconds;
    if (d.complete && u.complete) {
      ++c.bothComplete;
      c.defaultCost += d.cost;
      c.tunedCost += u.cost;
      if (d.cost > 0) ratio += u.cost / d.cost, ++ratios;
    }
  }
  const auto n = static_cast<double>(std::max<std::size_t>(1, robots.size()));
  c.defaultSeconds /= n;
  c.tunedSeconds /= n;
  c.defaultServed /= std::max(1.0, all);
  c.tunedServed /= std::max(1.0, all);
  if (c.bothComplete) {
    c.defaultCost /= static_cast<double>(c.bothComplete);
    c.tunedCost /= static_cast<double>(c.bothComplete);
  }
  if (ratios) c.costRatio = ratio / static_cast<double>(ratios);
  return c;
}

namespace {

/// Ranks of `v` (0-based, ties averaged).
std::vector<double> ranksOf(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = (static_cast<double>(i) + static_cast<double>(j)) / 2;
    i = j + 1;
  }
  return r;
}

std::optional<double> spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> rx = ranksOf(x), ry = ranksOf(y);
  const auto n = static_cast<double>(x.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n, my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return std::nullopt;  // a constant: no correlation to speak of
  return sxy / std::sqrt(sxx * syy);
}

std::string valueText(const nlohmann::json& v) {
  if (v.is_number_float()) return fmt::format("{:.3g}", v.get<double>());
  return v.is_string() ? v.get<std::string>() : v.dump();
}

}  // namespace

std::vector<ParamImportance> parameterImportance(const std::vector<ParamDomain>& space,
                                                 const std::vector<nlohmann::json>& params,
                                                 const std::vector<double>& scores) {
  std::vector<ParamImportance> out;
  if (params.size() != scores.size() || params.size() < 2) return out;
  const auto [lo, hi] = std::minmax_element(scores.begin(), scores.end());
  const double range = *hi - *lo;
  // A candidate that leaves a searched key out (the defaults) has the table's default value.
  std::vector<nlohmann::json> full;
  for (const nlohmann::json& p : params) {
    nlohmann::json f = toJson(elParamTable().fromJson(nlohmann::json::object()));
    for (const auto& item : p.items()) f[item.key()] = item.value();
    full.push_back(std::move(f));
  }
  for (const ParamDomain& d : space) {
    ParamImportance imp;
    imp.key = d.key;
    std::vector<nlohmann::json> values;
    for (const nlohmann::json& f : full) values.push_back(f.value(d.key, nlohmann::json()));
    const bool numeric = std::all_of(values.begin(), values.end(),
                                     [](const nlohmann::json& v) { return v.is_number() || v.is_boolean(); });
    std::vector<double> x;
    if (numeric)
      for (const nlohmann::json& v : values)
        x.push_back(v.is_boolean() ? (v.get<bool>() ? 1.0 : 0.0) : v.get<double>());
    std::vector<std::vector<std::size_t>> bins;
    std::vector<std::string> labels;
    if (d.kind == ParamDomain::Kind::Choice || !numeric) {
      std::map<std::string, std::size_t> binOf;
      for (std::size_t i = 0; i < values.size(); ++i) {
        auto [it, fresh] = binOf.emplace(values[i].dump(), bins.size());
        if (fresh) bins.emplace_back(), labels.push_back(valueText(values[i]));
        bins[it->second].push_back(i);
      }
    } else {
      std::vector<std::size_t> order(x.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
      const std::size_t count = std::clamp<std::size_t>(x.size() / 3, 2, 4);
      for (std::size_t b = 0; b < count; ++b) {
        const std::size_t from = b * x.size() / count, to = (b + 1) * x.size() / count;
        bins.emplace_back(order.begin() + static_cast<long>(from), order.begin() + static_cast<long>(to));
        labels.push_back(valueText(values[order[from]]) + "-" + valueText(values[order[to - 1]]));
      }
    }
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (std::size_t b = 0; b < bins.size(); ++b) {
      double sum = 0;
      for (std::size_t i : bins[b]) sum += scores[i];
      const double m = sum / static_cast<double>(bins[b].size());
      imp.bins.emplace_back(labels[b], m);
      low = std::min(low, m), high = std::max(high, m);
    }
    imp.spread = range > 0 && bins.size() > 1 ? (high - low) / range : 0;
    if (numeric) imp.spearman = spearman(x, scores);
    out.push_back(std::move(imp));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.spread > b.spread; });
  return out;
}

}  // namespace sbcorla
