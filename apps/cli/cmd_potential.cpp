// sbcorla potential: CA's first step, the potential solutions (dissertation Figure 3.3).

#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "file_plan.hpp"
#include "rounded.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/search/potential_solution.hpp"

namespace sbcorla::cli {

namespace {

struct PotentialOptionsCli {
  std::string team, task;
  bool json = false;
  int maxLocalNodes = PotentialOptions{}.maxLocalNodes;
};

int runPotential(const PotentialOptionsCli& o) {
  FilePlan files;
  files.input("--team", o.team).input("--task", o.task);
  const Problem p = readProblem(o.team, o.task.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.task));
  PotentialOptions po;
  po.maxLocalNodes = o.maxLocalNodes;
  const auto all = enumeratePotentialSolutions(p, po);
  const Team& t = p.team;
  if (o.json) {
    nlohmann::ordered_json j;
    j["potential_solutions"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < all.size(); ++i) {
      const auto& ps = all[i];
      nlohmann::ordered_json e;
      e["index"] = i;
      e["description"] = ps.describe(t);
      e["helpers"] = ps.roles - 1;
      e["local_cost"] = ps.localCost;
      e["estimated_cost"] = ps.estimatedCost;
      e["local_schemas"] = nlohmann::ordered_json::array();
      for (SchemaId s : ps.localSchemas) e["local_schemas"].push_back(t.schema(s).name);
      j["potential_solutions"].push_back(e);
    }
    j["robots"] = nlohmann::ordered_json::object();
    for (RobotId r = 0; r < t.robotCount(); ++r) j["robots"][t.robot(r).id] = potentialSolutionsFor(t, r, all);
    fmt::print("{}\n", j.dump(1));
    return kOk;
  }
  fmt::print("solutions: {}\n", all.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    fmt::print("{}, {}   (helpers {}, local cost {}, estimated {})\n", i, all[i].describe(t), all[i].roles - 1,
               roundedCost(all[i].localCost), roundedCost(all[i].estimatedCost));
  fmt::print("\nper robot (Algorithm 1, step 2):\n");
  for (RobotId r = 0; r < t.robotCount(); ++r) {
    std::string list;
    for (auto i : potentialSolutionsFor(t, r, all)) list += (list.empty() ? "" : " ") + std::to_string(i);
    fmt::print("  {} (type {}, {} schemas): {}\n", t.robot(r).id, t.robot(r).type, t.schemasOf(r).size(),
               list.empty() ? "none" : list);
  }
  return kOk;
}

}  // namespace

Command addPotentialCommand(CLI::App& root) {
  auto o = std::make_shared<PotentialOptionsCli>();
  CLI::App* app = root.add_subcommand(
      "potential", "List CA's potential solutions: every minimal way for one robot to get the task's types.");
  app->add_option("--team", o->team, "Team YAML file (or team + task)")->required()->check(CLI::ExistingFile);
  app->add_option("--task", o->task, "Task YAML file")->check(CLI::ExistingFile);
  app->add_option("--max-local-nodes", o->maxLocalNodes, "Bound on a robot's own nodes per potential solution")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app->add_flag("--json", o->json, "Print JSON");
  app->footer(
      "Notation: schema(about hN) runs with helper N as partner; cs<-[hN sends f about X] is a receive "
      "node fed by helper N. See docs/search.md for how this list maps to the dissertation's Figure 3.3.");
  return {app, [o] { return runPotential(*o); }};
}

}  // namespace sbcorla::cli
