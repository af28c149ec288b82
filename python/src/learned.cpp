#include "learned.hpp"

#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "convert.hpp"
#include "objects.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/online/scenario.hpp"
#include "sbcorla/service/chunk_exchange.hpp"
#include "sbcorla/service/learn_request.hpp"
#include "sbcorla/service/online_driver.hpp"

namespace py = pybind11;

namespace sbcorla::python {

namespace {

std::optional<std::string> given(const std::string& s) { return s.empty() ? std::nullopt : std::optional(s); }

/// A valid solution of `problem` (harvesting takes nothing else).
TeamSolution validSolution(const PyProblem& problem, const PySolution& solution) {
  const PySolution s = forProblem(problem, solution);
  if (const ValidationReport r = validate(*problem.problem, s.graph); !r.valid())
    throw std::invalid_argument("harvest: the solution is not valid: " + r.violations.front().message);
  return s.graph;
}

py::dict stored(const StoreResult& r) {
  py::dict d;
  d["added"] = r.added;
  d["present"] = r.present;
  return d;
}

/// Collects what an online driver sends, from its threads.
struct Outbox {
  std::mutex mutex;
  std::vector<nlohmann::ordered_json> sent;
  std::vector<nlohmann::ordered_json> take() {
    const std::lock_guard lock(mutex);
    return std::exchange(sent, {});
  }
};

/// An online session driven from Python: events in, the objects the protocol sends out.
class PyOnlineSession {
 public:
  PyOnlineSession(const PyProblem& problem, OnlineParams params, service::OnlineDriverOptions options)
      : outbox_(std::make_shared<Outbox>()) {
    auto box = outbox_;
    const py::gil_scoped_release release;
    driver_ = std::make_unique<service::OnlineDriver>(*problem.problem, std::move(params), options,
                                                      [box](const nlohmann::ordered_json& j) {
                                                        const std::lock_guard lock(box->mutex);
                                                        box->sent.push_back(j);
                                                      });
  }
  /// Applies one event (JSON text) and returns everything sent since the last call.
  py::list submit(const std::string& text) {
    std::optional<std::string> refused;
    {
      const py::gil_scoped_release release;
      refused = driver_->submit(text, ++line_, "<event>");
    }
    if (refused) {  // raised, not also queued
      const std::lock_guard lock(outbox_->mutex);
      std::erase_if(outbox_->sent, [&](const nlohmann::ordered_json& j) {
        return j.value("type", "") == "error" && j.value("line", std::size_t{0}) == line_;
      });
      throw std::invalid_argument(*refused);
    }
    return pending();
  }
  /// What was sent since the last call (the improver's plans).
  py::list pending() {
    py::list out;
    for (const auto& j : outbox_->take()) out.append(toPython(j));
    return out;
  }
  py::list finish() {
    {
      const py::gil_scoped_release release;
      driver_->finish();
    }
    return pending();
  }
  [[nodiscard]] py::object plan() const {
    return toPython(service::planJson(driver_->session(), driver_->session().plan(), false));
  }
  [[nodiscard]] PyProblem problem() const { return {std::make_shared<const Problem>(driver_->session().problem())}; }

 private:
  std::shared_ptr<Outbox> outbox_;
  std::unique_ptr<service::OnlineDriver> driver_;
  std::size_t line_ = 0;
};

py::dict episodeDict(const EpisodeRow& r) {
  py::dict d;
  d["mode"] = std::string(modeName(r.mode));
  d["episode"] = r.episode;
  d["robots"] = r.robots;
  d["served"] = r.served;
  d["missions_succeeded"] = r.missionsSucceeded;
  d["success_rate"] = r.successRate;
  d["plan_cost"] = r.planCost;
  d["replan_latency_ms"] = r.replanLatencyMs;
  d["robots_changed"] = r.robotsChanged;
  d["plan_version"] = r.planVersion;
  return d;
}

}  // namespace

void bindLearned(py::module_& m) {
  py::class_<PyRepository>(m, "Repository")
      .def(py::init([](const std::string& location, bool writable, double lockTimeout) {
             StoreOptions options;
             options.lockTimeoutSeconds = lockTimeout;
             return PyRepository{
                 openStore(location, writable ? StoreAccess::ReadWrite : StoreAccess::ReadOnly, options), options,
                 location};
           }),
           py::arg("location"), py::arg("writable"), py::arg("lock_timeout") = kDefaultLockTimeoutSeconds)
      .def_property_readonly("location", [](const PyRepository& r) { return r.store->location(); })
      .def_property_readonly("writable",
                             [](const PyRepository& r) { return r.store->access() == StoreAccess::ReadWrite; })
      .def_property_readonly("schema_version", [](const PyRepository& r) { return r.store->schemaVersion(); })
      .def_property_readonly("chunk_count", [](const PyRepository& r) { return r.store->chunkCount(); })
      .def_property_readonly("coalition_count", [](const PyRepository& r) { return r.store->coalitionCount(); })
      .def("harvest",
           [](PyRepository& r, const PyProblem& problem, const PySolution& solution) {
             const TeamSolution s = validSolution(problem, solution);
             py::dict d;
             const LearnedResult done =
                 r.store->storeLearned(harvestChunks(*problem.problem, s), {}, harvestCoalitions(*problem.problem, s));
             d["chunks"] = stored(done.chunks);
             d["coalitions"] = stored(done.coalitions);
             return d;
           })
      .def("chunks",
           [](const PyRepository& r, const std::string& output, const std::string& robotType) {
             py::list out;
             for (const StoredChunk& c : r.store->queryStored(given(output), given(robotType))) {
               nlohmann::ordered_json j = chunkToJson(c.chunk);
               j["usage"] = service::usageToJson(c.usage);
               out.append(toPython(j));
             }
             return out;
           })
      .def("relevant",
           [](const PyRepository& r, const PyProblem& problem) {
             py::list out;
             for (const FirstLevelChunk& c : r.store->relevantTo(*problem.problem))
               out.append(toPython(chunkToJson(c)));
             return out;
           })
      .def("prune",
           [](PyRepository& r, std::optional<std::size_t> capacity, bool dryRun) {
             const PruneResult p = r.store->prune(capacity, dryRun);
             py::dict d;
             d["dominated"] = p.dominated;
             d["overflow"] = p.overflow;
             d["kept"] = p.kept;
             d["protected_kept"] = p.protectedKept;
             d["coalitions_removed"] = r.store->pruneSameShape(dryRun);
             return d;
           })
      .def("export_text",
           [](const PyRepository& r, const std::string& format) {
             const auto chunks = r.store->queryStored();
             const auto coalitions = r.store->allCoalitions();
             return format == "text" ? service::chunkExchangeText(chunks, coalitions)
                                     : service::chunkExchangeJson(chunks, coalitions, r.store->evidence());
           })
      .def("import_text", [](PyRepository& r, const std::string& text, const std::string& source) {
        const service::ChunkExchange x = service::parseChunkExchange(text, source);
        py::dict d;
        const LearnedResult done = service::importChunkExchange(*r.store, x);
        d["chunks"] = stored(done.chunks);
        d["coalitions"] = stored(done.coalitions);
        return d;
      });

  m.def("learn", [](const PyProblem& problem, PyRepository& repo, const std::string& algo, const py::object& params,
                    std::optional<double> timeLimit) {
    service::LearnRequest request;
    request.repository = repo.location;
    request.storeOptions = repo.options;
    request.teacher.problem = *problem.problem;
    request.teacher.algorithm = algo;
    if (!params.is_none()) request.teacher.parameters = fromPython(params, "params");
    request.teacher.timeLimitSeconds = timeLimit;
    service::LearnOutcome out;
    {
      const py::gil_scoped_release release;
      service::LearnJob job(std::move(request));
      out = job.run();
    }
    py::dict d;
    d["stats"] = toPython(out.teacher.stats);
    d["summary"] = out.teacher.summary;
    d["assigned"] = out.teacher.result.figures.assigned.size();
    d["cost"] = out.teacher.result.figures.cost;
    d["chunks_harvested"] = out.chunksHarvested;
    d["coalitions_harvested"] = out.coalitionsHarvested;
    d["chunks"] = stored(out.chunks);
    d["coalitions"] = stored(out.coalitions);
    d["solution"] = toPython(solutionToJson(*problem.problem, out.teacher.result.solution, algo, out.teacher.stats));
    return d;
  });

  py::class_<PyOnlineSession>(m, "OnlineSession")
      .def(py::init([](const PyProblem& problem, const std::string& algo, const py::object& params,
                       const py::object& session, double improveSeconds, PyRepository* repo) {
             nlohmann::json given = session.is_none() ? nlohmann::json::object() : fromPython(session, "session");
             given["improve_algo"] = algo;
             OnlineParams p = onlineParamTable().fromJson(given);
             if (!params.is_none()) p.improveParams = fromPython(params, "params");
             if (repo) p.store = repo->store;
             service::OnlineDriverOptions options;
             options.improveSeconds = improveSeconds;
             return std::make_unique<PyOnlineSession>(problem, std::move(p), options);
           }),
           py::arg("problem"), py::arg("algo"), py::arg("params"), py::arg("session"), py::arg("improve_seconds"),
           py::arg("repo"))
      .def("submit", &PyOnlineSession::submit)
      .def("pending", &PyOnlineSession::pending)
      .def("finish", &PyOnlineSession::finish)
      .def_property_readonly("plan", &PyOnlineSession::plan)
      .def_property_readonly("problem", &PyOnlineSession::problem);

  m.def("simulate", [](const std::filesystem::path& scenario, const std::string& mode, int episodes) {
    const std::optional<SimulationMode> how = parseMode(mode);
    if (!how) throw std::invalid_argument("mode must be accommodation, none or oracle, got '" + mode + "'");
    const Scenario s = readScenario(scenario);
    std::vector<EpisodeRow> rows;
    {
      const py::gil_scoped_release release;
      rows = simulate(s, *how, episodes);
    }
    py::list out;
    for (const EpisodeRow& r : rows) out.append(episodeDict(r));
    return out;
  });
}

}  // namespace sbcorla::python
