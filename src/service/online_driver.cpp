#include "sbcorla/service/online_driver.hpp"

#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/json_text.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/online/evidence_store.hpp"

namespace sbcorla::service {

nlohmann::ordered_json planJson(const OnlineSession& s, const PlanVersion& v, bool brief) {
  const Problem& p = s.problem();
  nlohmann::ordered_json j;
  j["type"] = "plan";
  j["version"] = v.version;
  j["cause"] = v.cause;
  j["source"] = v.source;
  j["robots"] = p.team.robotCount();
  j["served"] = v.figures.assigned.size();
  auto assigned = nlohmann::ordered_json::array();
  for (RobotId r : v.figures.assigned) assigned.push_back(p.team.robot(r).id);
  j["assigned"] = std::move(assigned);
  j["cost"] = v.figures.cost;
  j["success_probability"] = v.figures.successProbability;
  j["latency_ms"] = v.latencySeconds * 1000.0;
  j["robots_kept"] = v.robotsKept;
  const auto links = [](const std::vector<PlanLink>& list) {
    auto a = nlohmann::ordered_json::array();
    for (const auto& l : list) a.push_back({{"from", l.from}, {"to", l.to}, {"info", l.info}});
    return a;
  };
  j["change"] = {{"robots", v.change.robotsChanged},
                 {"links_added", links(v.change.linksAdded)},
                 {"links_removed", links(v.change.linksRemoved)}};
  if (!brief) j["solution"] = solutionToJson(p, v.solution, v.source);
  return j;
}

OnlineDriver::OnlineDriver(const Problem& problem, OnlineParams params, OnlineDriverOptions options, Sink sink)
    : options_(options), sink_(std::move(sink)), store_(params.store) {
  session_ = std::make_unique<OnlineSession>(problem, std::move(params));
  send(planJson(*session_, session_->plan(), options_.brief));
  if (store_) {
    loadEvidence(*store_, session_->accommodation());
    const std::uint64_t before = session_->plan().version;
    if (!session_->accommodation().evidence().empty())
      session_->refreshEstimates("evidence from " + store_->location());
    if (session_->plan().version != before) send(planJson(*session_, session_->plan(), options_.brief));
  }
  startImprover();
}

OnlineDriver::~OnlineDriver() { stopImprover(); }

void OnlineDriver::send(const nlohmann::ordered_json& j) {
  const std::lock_guard lock(sinkMutex_);
  if (sink_) sink_(j);
}

void OnlineDriver::stopImprover() {
  if (!improver_.joinable()) return;
  stopImproving_.store(true);
  improver_.join();
}

void OnlineDriver::startImprover() {
  if (options_.improveSeconds <= 0) return;
  stopImproving_.store(false);
  improver_ = std::jthread([this] {
    Termination t;
    t.timeLimit(options_.improveSeconds).cancelOn(&stopImproving_);
    if (options_.cancel) t.cancelOn(options_.cancel);
    try {
      session_->improve(t, [&](const PlanVersion& v) { send(planJson(*session_, v, options_.brief)); });
    } catch (const std::exception& e) {
      send({{"type", "error"}, {"message", std::string("improvement failed: ") + e.what()}});
    }
  });
}

std::optional<std::string> OnlineDriver::submit(std::string_view text, std::size_t line, std::string_view source) {
  stopImprover();
  std::string why;
  try {
    // Checked first: UTF-8 (a message may quote the line) and nesting (the parser recurses).
    const OnlineEvent event = eventFromJson(parseJsonText(text, std::string(source)));
    const std::uint64_t before = session_->plan().version;
    const PlanVersion& v = session_->apply(event);
    // Saved before the improvement starts, so that its chunk searches rank by it.
    if (store_ && event.kind == OnlineEvent::Kind::Outcomes) saveLearned(*store_, session_->accommodation());
    if (v.version != before) {
      send(planJson(*session_, v, options_.brief));
      startImprover();
    } else {
      send({{"type", "unchanged"}, {"version", v.version}, {"cause", describe(event)}});
    }
    return std::nullopt;
  } catch (const InputError& e) {  // not UTF-8, too deep, not JSON
    why = fmt::format("{}:{}: {}", source, line, e.message());
  } catch (const std::invalid_argument& e) {
    why = fmt::format("{}:{}: {}", source, line, e.what());
  }
  ++refused_;
  send({{"type", "error"}, {"line", line}, {"message", why}});
  return why;
}

void OnlineDriver::finish() {
  if (improver_.joinable()) improver_.join();
  if (store_) saveLearned(*store_, session_->accommodation());
}

}  // namespace sbcorla::service
