// sbcorla check: validate a solution file against a problem (spec sections 3, 4 and 6).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "draw_solution.hpp"
#include "file_plan.hpp"
#include "rounded.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"

namespace sbcorla::cli {

namespace {

struct CheckOptions {
  std::string team, task, solution;
  DrawOptions draw;
  bool json = false;
};

int runCheck(const CheckOptions& o) {
  FilePlan files;
  files.input("--team", o.team).input("--task", o.task).input("--solution", o.solution);
  if (!o.draw.dot.empty()) files.output("--dot", o.draw.dot).output("--dot's SVG", svgBeside(o.draw.dot));
  const Problem problem =
      readProblem(o.team, o.task.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.task));
  const SolutionDocument doc = readSolutionFile(o.solution);
  const ValidationReport report = checkSolution(problem, doc);
  const Team& team = problem.team;
  const auto& f = report.figures;
  std::string assigned;
  for (RobotId r : f.assigned) assigned += (assigned.empty() ? "" : " ") + team.robot(r).id;

  if (o.json) {
    nlohmann::ordered_json j;
    j["valid"] = report.valid();
    j["violations"] = nlohmann::ordered_json::array();
    for (const auto& v : report.violations)
      j["violations"].push_back({{"rule", std::string(ruleName(v.rule))}, {"message", v.message}});
    j["assigned"] = nlohmann::ordered_json::array();
    for (RobotId r : f.assigned) j["assigned"].push_back(team.robot(r).id);
    j["complete"] = report.valid() && f.complete;  // an invalid solution completes nothing
    j["cost"] = f.cost;
    j["success_probability"] = f.successProbability;
    fmt::print("{}\n", j.dump(1));
  } else {
    if (report.valid()) {
      fmt::print("valid\n");
    } else {
      fmt::print("invalid: {} problem{}\n", report.violations.size(), report.violations.size() == 1 ? "" : "s");
      for (const auto& v : report.violations) fmt::print("  [{}] {}\n", ruleName(v.rule), v.message);
    }
    if (report.valid()) {  // the figures of an invalid solution describe no plan
      fmt::print("assigned: {} ({} of {} robots)\n", assigned.empty() ? "none" : assigned, f.assigned.size(),
                 team.robotCount());
      fmt::print("complete: {}\n", f.complete ? "yes" : "no");
      fmt::print("cost: {}\n", roundedCost(f.cost));
      fmt::print("success probability: {:.6g}\n", f.successProbability);
    }
  }
  std::fflush(stdout);  // keep the verdict before the messages about the drawing
  if (!o.draw.dot.empty() && !report.has(Rule::Reference))
    drawSolution(problem, resolveSolution(problem, doc).solution, o.draw);
  return report.valid() ? kOk : kInvalid;
}

}  // namespace

Command addCheckCommand(CLI::App& root) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* app = root.add_subcommand("check", "Validate a solution file: verdict, every broken rule, figures.");
  app->add_option("--team", o->team, "Team YAML file (or a file holding team: and task:)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--task", o->task, "Task YAML file (omit when the team file holds the task)")
      ->check(CLI::ExistingFile);
  app->add_option("--solution", o->solution, "Solution JSON file (spec section 4)")
      ->required()
      ->check(CLI::ExistingFile);
  addDrawOptions(app, o->draw);
  app->add_flag("--json", o->json, "Print the verdict as JSON");
  app->footer("Exit status: 0 valid, 1 invalid (every broken rule listed), 2 unreadable or malformed input.");
  return {app, [o] { return runCheck(*o); }};
}

}  // namespace sbcorla::cli
