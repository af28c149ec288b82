// The extension `sbcorla._sbcorla`: problems, solutions, the validator, the generators and
// the solve request, bound with pybind11. The package around it (python/sbcorla/__init__.py)
// gives the public API its keyword arguments, its documentation and its flexible inputs;
// here every function takes exact types and calls the library.

#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <nlohmann/json.hpp>

#include "convert.hpp"
#include "learned.hpp"
#include "objects.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/dot_export.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/problem_writer.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "solve.hpp"

namespace py = pybind11;

namespace sbcorla::python {

namespace {

struct PyResult {
  PySolution solution;
  SolutionFigures figures;
  std::string status;
  nlohmann::json stats;
  std::string summary;
  std::optional<SolutionBound> bound;
  bool outOfMemory = false;
  std::vector<std::string> warnings;
};

/// The token `sbcorla.Cancel()`: set from any thread, it ends every search given it.
struct PyCancel {
  std::atomic<bool> flag{false};
};

PyProblem problemOf(Problem p) { return {std::make_shared<const Problem>(std::move(p))}; }

py::list robotNames(const Team& team, const std::vector<RobotId>& robots) {
  py::list out;
  for (RobotId r : robots) out.append(team.robot(r).id);
  return out;
}

py::dict figuresDict(const Team& team, const SolutionFigures& f) {
  py::dict d;
  d["assigned"] = robotNames(team, f.assigned);
  d["complete"] = f.complete;
  d["cost"] = f.cost;
  d["success_probability"] = f.successProbability;
  return d;
}

/// The solution of `doc` for `problem`; InputError naming `source` when a name does not
/// resolve (check() reports those as `reference` violations instead).
PySolution solutionOf(const std::shared_ptr<const Problem>& problem, SolutionDocument doc, const std::string& source) {
  ResolvedSolution resolved = resolveSolution(*problem, doc);
  std::optional<SuccessEstimates> estimates = recordedEstimates(*problem, doc, resolved.problems);
  if (!resolved.problems.empty()) {
    std::string more = resolved.problems.size() > 1 ? fmt::format(" (and {} more)", resolved.problems.size() - 1) : "";
    throw InputError(source, 0, 0,
                     "the solution does not fit the problem: " + resolved.problems.front().message + more);
  }
  PySolution s;
  s.base = problem;
  if (estimates) {
    auto judged = std::make_shared<Problem>(*problem);
    judged->estimates = std::move(*estimates);
    s.problem = std::move(judged);
  } else {
    s.problem = problem;
  }
  s.graph = std::move(resolved.solution);
  s.algorithm = doc.algorithm;
  s.stats = doc.stats;
  s.document = std::make_shared<const SolutionDocument>(std::move(doc));
  return s;
}

}  // namespace

/// `solution` for `problem`: itself when it was made for that problem object, else read
/// again from its JSON against `problem` (names must resolve there).
PySolution forProblem(const PyProblem& problem, const PySolution& solution) {
  if (solution.base == problem.problem) return solution;
  return solutionOf(problem.problem, parseSolutionText(solution.text(), "<solution>"), "<solution>");
}

namespace {

struct PyCheck {
  ValidationReport report;
  std::shared_ptr<const Problem> problem;
};

PyCheck checkDocument(const PyProblem& problem, const SolutionDocument& doc) {
  return {checkSolution(*problem.problem, doc), problem.problem};
}

PyCheck checkSolutionObject(const PyProblem& problem, const PySolution& solution) {
  if (solution.base == problem.problem) {
    if (solution.document) return checkDocument(problem, *solution.document);
    return {validate(*solution.problem, solution.graph), solution.problem};
  }
  // Another problem object: judged as its file would be against this problem.
  return checkDocument(problem, parseSolutionText(solution.text(), "<solution>"));
}

py::object bound(const std::optional<SolutionBound>& b) {
  if (!b) return py::none();
  py::dict d;
  d["assigned_upper"] = b->assignedUpper;
  d["cost_lower"] = b->costLower ? py::object(py::float_(*b->costLower)) : py::object(py::none());
  return d;
}

/// The search runs in a worker thread without the GIL; this (the calling) thread waits for
/// it, hands the progress reports to `progress` with the GIL held, and polls Python's
/// signal handlers (Ctrl-C). An exception from either stops the search: the call returns
/// the result (validated, the best so far) with that exception, which the package raises.
py::tuple solve(const PyProblem& problem, const std::string& algo, const py::object& params,
                std::optional<double> timeLimit, std::optional<std::uint64_t> seed, std::optional<std::uint64_t> trials,
                std::optional<double> memoryLimitMb, const PySolution* start, std::optional<std::string> startFile,
                const py::object& progress, PyCancel* cancel, const py::object& repo) {
  SolveRequest request;
  request.problem = problem.problem;
  request.algorithm = algo;
  if (!params.is_none()) request.params = fromPython(params, "params");
  request.timeLimit = timeLimit;
  request.seed = seed;
  request.trials = trials;
  request.memoryLimitMb = memoryLimitMb;
  request.startFile = std::move(startFile);
  if (start) request.start = forProblem(problem, *start).graph;
  if (py::isinstance<PyRepository>(repo)) {
    request.store = repo.cast<PyRepository&>().store;
    request.repository = repo.cast<PyRepository&>().location;  // where its chunks' uses are counted
  } else if (!repo.is_none()) {
    request.repository = repo.cast<std::string>();
  }

  std::mutex mutex;
  std::condition_variable wake;
  std::vector<ProgressUpdate> reports;  // guarded by mutex
  bool done = false;                    // guarded by mutex
  if (!progress.is_none())
    request.progress = [&](const ProgressUpdate& u) {
      {
        const std::lock_guard lock(mutex);
        reports.push_back(u);
      }
      wake.notify_one();
    };
  std::atomic<bool> stop{false};  // raised by a Python exception (progress, a signal handler)
  request.cancel.push_back(&stop);
  if (cancel) request.cancel.push_back(&cancel->flag);

  SolveReply reply;
  std::exception_ptr failure;
  py::object pythonError = py::none();
  {
    const py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        reply = runSolveRequest(request);
      } catch (...) {
        failure = std::current_exception();
      }
      {
        const std::lock_guard lock(mutex);
        done = true;
      }
      wake.notify_one();
    });
    constexpr auto kSignalPoll = std::chrono::milliseconds(20);
    std::unique_lock lock(mutex);
    for (;;) {
      wake.wait_for(lock, kSignalPoll, [&] { return done || !reports.empty(); });
      std::vector<ProgressUpdate> now;
      now.swap(reports);
      const bool finished = done;
      lock.unlock();
      if (!now.empty() || !finished) {
        const py::gil_scoped_acquire acquire;
        try {
          for (const ProgressUpdate& u : now)
            if (pythonError.is_none())
              progress(u.elapsedSeconds, u.source, u.assigned,
                       u.cost ? py::object(py::float_(*u.cost)) : py::object(py::none()));
          if (pythonError.is_none() && PyErr_CheckSignals() != 0) throw py::error_already_set();
        } catch (py::error_already_set& e) {
          pythonError = e.value();
          stop.store(true);
        }
      }
      lock.lock();
      if (finished && reports.empty()) break;
    }
    lock.unlock();
    worker.join();
  }
  if (failure && pythonError.is_none()) std::rethrow_exception(failure);
  if (failure) return py::make_tuple(py::none(), pythonError);

  PyResult r;
  r.solution.base = problem.problem;
  r.solution.problem = problem.problem;
  r.figures = reply.result.figures;
  r.solution.graph = std::move(reply.result.solution);
  r.solution.algorithm = reply.algorithm;
  r.solution.stats = reply.stats;
  r.status = reply.stats["status"].get<std::string>();
  r.stats = std::move(reply.stats);
  r.summary = std::move(reply.summary);
  r.bound = reply.result.bound;
  r.outOfMemory = reply.outOfMemory;
  r.warnings = std::move(reply.warnings);
  return py::make_tuple(std::move(r), pythonError);
}

py::list algorithms() {
  py::list out;
  for (const SolverEntry& e : solverRegistry()) {
    py::list parameters;
    for (const ParamInfo& p : e.parameters) {
      py::dict d;
      d["key"] = p.key;
      d["type"] = p.type;
      d["range"] = p.range;
      d["default"] = toPython(nlohmann::json::parse(p.defaultValue, nullptr, false));
      d["help"] = p.help;
      parameters.append(d);
    }
    py::dict d;
    d["name"] = std::string(e.name);
    d["summary"] = e.summary;
    d["parameters"] = parameters;
    d["member_parameters"] = toPython(e.asMember);
    d["needs_repository"] = e.store == StoreUse::Requires;
    d["reads_repository"] = e.store != StoreUse::None;
    out.append(d);
  }
  return out;
}

}  // namespace

}  // namespace sbcorla::python

PYBIND11_MODULE(_sbcorla, m) {
  using namespace sbcorla;          // NOLINT(google-build-using-namespace)
  using namespace sbcorla::python;  // NOLINT(google-build-using-namespace)
  m.doc() = "The C++ side of the sbcorla package (import sbcorla, not this).";
  m.attr("__version__") = SBCORLA_VERSION;

  // InputError: a ValueError that also carries the file, line and column.
  // Never destroyed: a static py::object would be released after the interpreter is gone.
  static const auto* inputError = new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  // pybind11 takes a function pointer of exactly this signature.
  py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(inputError->ptr())(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("column") = e.column();
      error.attr("message") = e.message();
      PyErr_SetObject(inputError->ptr(), error.ptr());
    }
  });

  py::class_<PyProblem>(m, "Problem")
      .def_property_readonly("team_name", [](const PyProblem& p) { return p.problem->team.name(); })
      .def_property_readonly("task_name", [](const PyProblem& p) { return p.problem->task.name; })
      .def_property_readonly("robot_count", [](const PyProblem& p) { return p.problem->team.robotCount(); })
      .def("__len__", [](const PyProblem& p) { return p.problem->team.robotCount(); })
      .def_property_readonly("robot_ids",
                             [](const PyProblem& p) {
                               std::vector<std::string> ids;
                               for (const Robot& r : p.problem->team.robots()) ids.push_back(r.id);
                               return ids;
                             })
      .def_property_readonly("robot_types", [](const PyProblem& p) { return p.problem->team.robotTypes(); })
      .def(
          "robot_type",
          [](const PyProblem& p, const std::string& id) {
            const auto r = p.problem->team.findRobot(id);
            if (!r) throw py::key_error("no robot '" + id + "' in the team");
            return p.problem->team.robot(*r).type;
          },
          py::arg("robot_id"))
      .def(
          "robot_sensors",
          [](const PyProblem& p, const std::string& id) {
            const Team& team = p.problem->team;
            const auto r = team.findRobot(id);
            if (!r) throw py::key_error("no robot '" + id + "' in the team");
            std::vector<std::string> names;
            for (SensorId s : team.robot(*r).sensors) names.push_back(team.sensor(s).name);
            return names;
          },
          py::arg("robot_id"))
      .def_property_readonly("task_types",
                             [](const PyProblem& p) {
                               std::vector<std::string> names;
                               for (TypeId t : p.problem->task.required)
                                 names.push_back(p.problem->team.infoType(t).name);
                               return names;
                             })
      .def_property_readonly("min_success", [](const PyProblem& p) { return p.problem->task.minSuccess; })
      .def_property_readonly("max_subteam", [](const PyProblem& p) { return p.problem->team.limits().maxSubteam; })
      .def_property_readonly("max_help", [](const PyProblem& p) { return p.problem->team.limits().maxHelp; })
      .def_property_readonly("sensors",
                             [](const PyProblem& p) {
                               std::vector<std::string> names;
                               for (const Sensor& s : p.problem->team.sensors()) names.push_back(s.name);
                               return names;
                             })
      .def_property_readonly("info_types",
                             [](const PyProblem& p) {
                               std::vector<std::string> names;
                               for (const InfoType& t : p.problem->team.infoTypes()) names.push_back(t.name);
                               return names;
                             })
      .def_property_readonly("schemas",
                             [](const PyProblem& p) {
                               std::vector<std::string> names;
                               for (const Schema& s : p.problem->team.schemas()) names.push_back(s.name);
                               return names;
                             })
      .def(
          "team_yaml",
          [](const PyProblem& p, const std::string& header) { return teamToYaml(p.problem->team, header); },
          py::arg("header") = "")
      .def(
          "task_yaml",
          [](const PyProblem& p, const std::string& header) {
            return taskToYaml(p.problem->team, p.problem->task, header);
          },
          py::arg("header") = "")
      .def(
          "to_yaml",
          [](const PyProblem& p, const std::string& header) {
            return std::pair{teamToYaml(p.problem->team, header), taskToYaml(p.problem->team, p.problem->task, header)};
          },
          py::arg("header") = "")
      .def(
          "write",
          [](const PyProblem& p, const std::filesystem::path& dir, const std::string& header) {
            writeProblemFiles(dir, *p.problem, header);
          },
          py::arg("directory"), py::arg("header") = "")
      .def(
          "with_limits",
          [](const PyProblem& p, std::optional<int> maxSubteam, std::optional<int> maxHelp) {
            return problemOf(withLimits(*p.problem, maxSubteam, maxHelp));
          },
          py::arg("max_subteam") = py::none(), py::arg("max_help") = py::none())
      .def("__repr__", [](const PyProblem& p) {
        const Problem& pr = *p.problem;
        return fmt::format("<sbcorla.Problem {}: {} robots of {} types, task {}>",
                           pr.team.name().empty() ? std::string("(unnamed team)") : pr.team.name(),
                           pr.team.robotCount(), pr.team.robotTypes().size(),
                           pr.task.name.empty() ? std::string("(unnamed)") : pr.task.name);
      });

  m.def(
      "load_problem",
      [](const std::filesystem::path& team, const std::optional<std::filesystem::path>& task) {
        return problemOf(readProblem(team, task));
      },
      py::arg("team"), py::arg("task") = py::none());
  m.def(
      "problem_from_text",
      [](const std::string& teamText, const std::string& teamSource, const std::optional<std::string>& taskText,
         const std::string& taskSource) {
        return problemOf(parseProblemText(teamText, teamSource, taskText, taskSource));
      },
      py::arg("team_text"), py::arg("team_source"), py::arg("task_text"), py::arg("task_source"));
  m.def(
      "generate",
      [](const std::string& app, int robots, std::uint64_t seed) {
        const auto which = parseApplication(app);
        if (!which) throw py::value_error(fmt::format("app must be A, B, C or D, got '{}'", app));
        return problemOf(generateApplication(*which, robots, seed));
      },
      py::arg("app"), py::arg("robots"), py::arg("seed"));
  m.def("applications", [] {
    py::list out;
    for (const ApplicationInfo& a : applications()) {
      py::dict d;
      d["letter"] = std::string(a.letter);
      d["name"] = std::string(a.name);
      d["summary"] = std::string(a.summary);
      out.append(d);
    }
    return out;
  });

  py::class_<PySolution>(m, "Solution")
      .def_static(
          "from_text",
          [](const PyProblem& problem, const std::string& text, const std::string& source) {
            return solutionOf(problem.problem, parseSolutionText(text, source), source);
          },
          py::arg("problem"), py::arg("text"), py::arg("source"))
      .def_static(
          "load",
          [](const PyProblem& problem, const std::filesystem::path& path) {
            return solutionOf(problem.problem, readSolutionFile(path), path.string());
          },
          py::arg("problem"), py::arg("path"))
      .def_static(
          "empty",
          [](const PyProblem& problem) { return PySolution{problem.problem, problem.problem, {}, "hand", {}, {}}; },
          py::arg("problem"))
      .def_static(
          "from_json",
          [](const PyProblem& problem, const std::string& text) {
            return solutionOf(problem.problem, parseSolutionText(text, "<string>"), "<string>");
          },
          py::arg("problem"), py::arg("text"))
      .def_static(
          "from_dict",
          [](const PyProblem& problem, const py::dict& data) {
            // The same reader as for files: the dict as JSON text, one key a line.
            const auto text =
                py::module_::import("json").attr("dumps")(data, py::arg("indent") = 1).cast<std::string>();
            return solutionOf(problem.problem, parseSolutionText(text, "<dict>"), "<dict>");
          },
          py::arg("problem"), py::arg("data"))
      .def("to_json", &PySolution::text)
      .def("to_dict", [](const PySolution& s) { return toPython(s.toJson()); })
      .def(
          "save",
          [](const PySolution& s, const std::filesystem::path& path) {
            writeSolutionFile(path, *s.problem, s.graph, s.algorithm, s.stats);
          },
          py::arg("path"))
      .def("to_dot", [](const PySolution& s) { return solutionToDot(*s.problem, s.graph); })
      .def_property_readonly("problem", [](const PySolution& s) { return PyProblem{s.base}; })
      .def_property_readonly("algorithm", [](const PySolution& s) { return s.algorithm; })
      .def_property_readonly("stats", [](const PySolution& s) { return toPython(s.stats); })
      .def_property_readonly("node_count", [](const PySolution& s) { return s.graph.nodes.size(); })
      .def_property_readonly("edge_count", [](const PySolution& s) { return s.graph.edges.size(); })
      .def_property_readonly(
          "figures",
          [](const PySolution& s) { return figuresDict(s.problem->team, computeFigures(*s.problem, s.graph)); })
      .def("__repr__", [](const PySolution& s) {
        const SolutionFigures f = computeFigures(*s.problem, s.graph);
        return fmt::format("<sbcorla.Solution by {}: {} of {} robots assigned, cost {:.10g}, {} nodes>", s.algorithm,
                           f.assigned.size(), s.problem->team.robotCount(), f.cost, s.graph.nodes.size());
      });

  py::class_<PyCheck>(m, "CheckReport")
      .def_property_readonly("valid", [](const PyCheck& c) { return c.report.valid(); })
      .def_property_readonly("violations",
                             [](const PyCheck& c) {
                               std::vector<std::pair<std::string, std::string>> out;
                               for (const Violation& v : c.report.violations)
                                 out.emplace_back(std::string(ruleName(v.rule)), v.message);
                               return out;
                             })
      .def_property_readonly("messages",
                             [](const PyCheck& c) {
                               std::vector<std::string> out;
                               for (const Violation& v : c.report.violations)
                                 out.push_back(fmt::format("[{}] {}", ruleName(v.rule), v.message));
                               return out;
                             })
      .def_property_readonly("figures", [](const PyCheck& c) { return figuresDict(c.problem->team, c.report.figures); })
      .def("to_dict", [](const PyCheck& c) {
        // As `sbcorla check --json` prints it.
        const Team& team = c.problem->team;
        py::dict d;
        d["valid"] = c.report.valid();
        py::list violations;
        for (const Violation& v : c.report.violations) {
          py::dict one;
          one["rule"] = std::string(ruleName(v.rule));
          one["message"] = v.message;
          violations.append(one);
        }
        d["violations"] = violations;
        d["assigned"] = robotNames(team, c.report.figures.assigned);
        d["complete"] = c.report.valid() && c.report.figures.complete;  // an invalid solution completes nothing
        d["cost"] = c.report.figures.cost;
        d["success_probability"] = c.report.figures.successProbability;
        return d;
      });
  m.def("check_document_text", [](const PyProblem& problem, const std::string& text, const std::string& source) {
    return checkDocument(problem, parseSolutionText(text, source));
  });
  m.def("check_file", [](const PyProblem& problem, const std::filesystem::path& path) {
    return checkDocument(problem, readSolutionFile(path));
  });
  m.def("check_solution", &checkSolutionObject);
  m.def("figures", [](const PyProblem& problem, const PySolution& solution) {
    const PySolution s = forProblem(problem, solution);
    return figuresDict(s.problem->team, computeFigures(*s.problem, s.graph));
  });

  py::class_<PyResult>(m, "Result")
      .def_readonly("solution", &PyResult::solution)
      .def_readonly("status", &PyResult::status)
      .def_readonly("summary", &PyResult::summary)
      .def_readonly("out_of_memory", &PyResult::outOfMemory)
      .def_readonly("warnings", &PyResult::warnings)
      .def_property_readonly("stats", [](const PyResult& r) { return toPython(r.stats); })
      .def_property_readonly("bound", [](const PyResult& r) { return bound(r.bound); })
      .def_property_readonly("algorithm", [](const PyResult& r) { return r.solution.algorithm; })
      .def_property_readonly("stopped_by", [](const PyResult& r) { return r.stats["stopped_by"].get<std::string>(); })
      .def_property_readonly("elapsed", [](const PyResult& r) { return r.stats["elapsed_s"].get<double>(); })
      .def_property_readonly("figures", [](const PyResult& r) { return figuresDict(r.solution.base->team, r.figures); })
      .def_property_readonly("assigned",
                             [](const PyResult& r) { return robotNames(r.solution.base->team, r.figures.assigned); })
      .def_property_readonly("cost", [](const PyResult& r) { return r.figures.cost; })
      .def_property_readonly("success_probability", [](const PyResult& r) { return r.figures.successProbability; })
      .def_property_readonly("complete", [](const PyResult& r) { return r.figures.complete; })
      .def("__repr__", [](const PyResult& r) {
        return fmt::format("<sbcorla.Result {}: {}, {} of {} robots assigned, cost {:.10g}, stopped by {}>",
                           r.solution.algorithm, r.status, r.figures.assigned.size(),
                           r.solution.base->team.robotCount(), r.figures.cost,
                           r.stats["stopped_by"].get<std::string>());
      });

  py::class_<PyCancel>(m, "Cancel")
      .def(py::init<>())
      .def(
          "cancel", [](PyCancel& c) { c.flag.store(true); }, "Ends every search given this token (from any thread).")
      .def_property_readonly("cancelled", [](const PyCancel& c) { return c.flag.load(); });

  m.def("solve", &solve, py::arg("problem"), py::arg("algo"), py::arg("params"), py::arg("time_limit"), py::arg("seed"),
        py::arg("trials"), py::arg("memory_limit_mb"), py::arg("start"), py::arg("start_file"), py::arg("progress"),
        py::arg("cancel"), py::arg("repo"));
  bindLearned(m);
  m.def("algorithms", &algorithms);
}
