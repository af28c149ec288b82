// The repositories the server was started with: counts, chunks, harvest, export.

#include <fmt/format.h>

#include "http_json.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/service/chunk_exchange.hpp"
#include "server_state.hpp"

namespace sbcorla::server {

namespace {

/// The repository of the path, opened to read (404 when it does not exist yet).
std::shared_ptr<LearnedStore> readable(const NamedRepository& r) {
  bool exists = false;
  try {  // a server's repository (PostgreSQL) may not be reachable: a 500 naming it
    exists = storeExists(r.location);
  } catch (const std::exception& e) {
    throw HttpError(500, fmt::format("repository {}: {}", r.name, e.what()));
  }
  if (!exists)
    throw HttpError(404, fmt::format("repository {} is empty: nothing was harvested into it yet", r.name), "name");
  try {
    return openStore(r.location, StoreAccess::ReadOnly);
  } catch (const std::exception& e) {
    throw HttpError(500, fmt::format("repository {}: {}", r.name, e.what()));
  }
}

nlohmann::json chunkLine(std::size_t index, const StoredChunk& s) {
  const FirstLevelChunk& c = s.chunk;
  nlohmann::json helpers = nlohmann::json::array();
  for (std::size_t i = 1; i < c.robotTypes.size(); ++i) helpers.push_back(c.robotTypes[i]);
  return {{"index", index},
          {"output", c.outputType},
          {"receiver_type", c.receiverType()},
          {"cost", c.cost},
          {"schemas", c.schemaCount()},
          {"robots", c.robotCount()},
          {"helper_types", std::move(helpers)},
          {"harvested", s.usage.harvested},
          {"used", s.usage.used},
          {"trials", s.usage.trials},
          {"successes", s.usage.successes}};
}

}  // namespace

void addRepositoryRoutes(ServerState& s) {
  s.add("GET", "/api/repositories", [&s](const httplib::Request&, httplib::Response& res) {
    nlohmann::json all = nlohmann::json::array();
    for (const NamedRepository& r : s.options.repositories) {
      nlohmann::json j = {{"name", r.name}, {"location", redactedLocation(r.location)}};
      try {
        j["exists"] = storeExists(r.location);
        if (j["exists"]) {
          const auto store = openStore(r.location, StoreAccess::ReadOnly);
          j["chunks"] = store->chunkCount();
          j["coalitions"] = store->coalitionCount();
        }
      } catch (const std::exception& e) {
        j["error"] = e.what();
      }
      all.push_back(std::move(j));
    }
    replyJson(res, all);
  });
  s.add("GET", "/api/repositories/{name}/chunks", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto store = readable(s.repository(req.matches[1], "name"));
    std::size_t limit = 1000;
    if (req.has_param("limit")) {
      const std::string text = req.get_param_value("limit");
      try {
        limit = std::stoul(text);
      } catch (const std::exception&) {
        throw HttpError(400, fmt::format("limit must be a whole number, got '{}'", text), "limit");
      }
    }
    const auto stored = store->queryStored(std::nullopt, std::nullopt);
    nlohmann::json chunks = nlohmann::json::array();
    for (std::size_t i = 0; i < stored.size() && i < limit; ++i) chunks.push_back(chunkLine(i, stored[i]));
    replyJson(res, {{"total", stored.size()}, {"chunks", std::move(chunks)}});
  });
  s.add("GET", "/api/repositories/{name}/chunks/{index}", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto store = readable(s.repository(req.matches[1], "name"));
    const std::string text = req.matches[2];
    std::size_t index = 0;
    try {
      index = std::stoul(text);
    } catch (const std::exception&) {
      throw HttpError(400, fmt::format("index must be a whole number, got '{}'", text), "index");
    }
    const auto stored = store->queryStored(std::nullopt, std::nullopt);
    if (index >= stored.size())
      throw HttpError(404, fmt::format("no chunk {} (the repository has {})", index, stored.size()), "index");
    nlohmann::json j = chunkToJson(stored[index].chunk);
    j["usage"] = service::usageToJson(stored[index].usage);
    replyJson(res, j);
  });
  s.add("POST", "/api/repositories/{name}/harvest", [&s](const httplib::Request& req, httplib::Response& res) {
    const NamedRepository& r = s.repository(req.matches[1], "name");
    const CheckedSolution checked = checkedSolutionFrom(s.problems, req.body);
    const HeldProblem& held = checked.problem;
    const SolutionDocument& doc = checked.document;
    const ValidationReport& report = checked.report;
    if (!report.valid())
      throw HttpError(400,
                      fmt::format("the solution is not valid ({} problems; the first: {})", report.violations.size(),
                                  report.violations.front().message),
                      "solution");
    const TeamSolution solution = resolveSolution(*held.problem, doc).solution;
    const auto chunks = harvestChunks(*held.problem, solution);
    const auto templates = harvestCoalitions(*held.problem, solution);
    std::shared_ptr<LearnedStore> store;
    try {
      store = openStore(r.location, StoreAccess::ReadWrite);
    } catch (const std::exception& e) {
      throw HttpError(500, fmt::format("repository {}: {}", r.name, e.what()));
    }
    const LearnedResult stored = store->storeLearned(chunks, {}, templates);
    const StoreResult& c = stored.chunks;
    const StoreResult& t = stored.coalitions;
    replyJson(
        res,
        {{"chunks",
          {{"harvested", chunks.size()}, {"added", c.added}, {"present", c.present}, {"total", store->chunkCount()}}},
         {"coalitions",
          {{"harvested", templates.size()},
           {"added", t.added},
           {"present", t.present},
           {"total", store->coalitionCount()}}}});
  });
  s.add("GET", "/api/repositories/{name}/export", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto store = readable(s.repository(req.matches[1], "name"));
    const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
    if (format != "json" && format != "text")
      throw HttpError(400, fmt::format("format must be json or text, got '{}'", format), "format");
    const auto stored = store->queryStored(std::nullopt, std::nullopt);
    if (format == "text")
      res.set_content(service::chunkExchangeText(stored, store->allCoalitions()), "text/plain; charset=utf-8");
    else
      res.set_content(service::chunkExchangeJson(stored, store->allCoalitions(), store->evidence()), kJsonType);
  });
}

}  // namespace sbcorla::server
