#include "sbcorla/experiment/run_record.hpp"

#include <fmt/format.h>

namespace sbcorla {

namespace {

std::string seconds(double s) { return fmt::format("{:.6g}", s); }
std::string seconds(const std::optional<double>& s) { return s ? seconds(*s) : std::string(); }
std::string number(double v) { return fmt::format("{:.10g}", v); }
std::string boolean(bool b) { return b ? "true" : "false"; }

}  // namespace

const std::vector<std::string>& recordColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = identityColumns();
    for (const char* name : {"status",
                             "stopped_by",
                             "parse_s",
                             "preprocess_s",
                             "first_solution_s",
                             "first_online_s",
                             "total_s",
                             "cost",
                             "success_probability",
                             "assigned",
                             "complete",
                             "valid",
                             "iterations",
                             "el_preprocess_s",
                             "generations",
                             "max_no_improvement",
                             "per_generation_s",
                             "el_total_s",
                             "harvest_s",
                             "second_level_s",
                             "chunks",
                             "el_assigned",
                             "el_cost",
                             "el_edges",
                             "el_complete",
                             "el_stop",
                             "test_seed",
                             "trace_file",
                             "note"})
      c.emplace_back(name);
    return c;
  }();
  return columns;
}

std::vector<std::string> RunRecord::cells() const {
  std::vector<std::string> c = spec.identityCells();
  std::optional<double> online;
  if (firstSolutionSeconds && preprocessSeconds) online = std::max(0.0, *firstSolutionSeconds - *preprocessSeconds);
  for (std::string v :
       {status, stoppedBy, seconds(parseSeconds), seconds(preprocessSeconds), seconds(firstSolutionSeconds),
        seconds(online), seconds(totalSeconds), number(cost), number(successProbability), std::to_string(assigned),
        boolean(complete), boolean(valid), std::to_string(iterations)})
    c.push_back(std::move(v));
  if (learn) {
    const LearnFigures& l = *learn;
    for (std::string v :
         {seconds(l.preprocessSeconds), std::to_string(l.generations), std::to_string(l.maxNoImprovement),
          seconds(l.perGenerationSeconds), seconds(l.totalSeconds), seconds(l.harvestSeconds),
          seconds(l.secondLevelSeconds), std::to_string(l.chunks), std::to_string(l.assigned), number(l.cost),
          std::to_string(l.edges), boolean(l.complete), l.stop})
      c.push_back(std::move(v));
  } else {
    c.insert(c.end(), 13, std::string());
  }
  c.push_back(testSeed ? std::to_string(*testSeed) : std::string());
  c.push_back(traceFile);
  c.push_back(note);
  return c;
}

}  // namespace sbcorla
