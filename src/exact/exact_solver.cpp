#include "sbcorla/exact/exact_solver.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "CbcModel.hpp"
#include "CbcSolver.hpp"
#include "CoinPackedMatrix.hpp"
#include "OsiClpSolverInterface.hpp"

namespace sbcorla {

namespace {

/// A sparse row-wise MILP: binaries only, rows `lower <= a.x <= upper`.
struct Milp {
  std::vector<double> objective;
  std::vector<std::vector<std::pair<int, double>>> rows;
  std::vector<double> rowLower, rowUpper;

  int column(double cost) {
    objective.push_back(cost);
    return static_cast<int>(objective.size()) - 1;
  }
  void row(std::vector<std::pair<int, double>> terms, double lower, double upper) {
    rows.push_back(std::move(terms));
    rowLower.push_back(lower);
    rowUpper.push_back(upper);
  }
};

struct MilpResult {
  std::vector<double> values;
  double objective = 0;
  double bound = 0;
  bool proven = false;
  bool found = false;
};

MilpResult solveMilp(const Milp& m, double seconds, double gap) {
  const int n = static_cast<int>(m.objective.size());
  CoinPackedMatrix matrix(false, 0, 0);
  matrix.setDimensions(0, n);
  for (const auto& r : m.rows) {
    std::vector<int> idx;
    std::vector<double> val;
    for (const auto& [c, v] : r) {
      idx.push_back(c);
      val.push_back(v);
    }
    matrix.appendRow(static_cast<int>(idx.size()), idx.data(), val.data());
  }
  std::vector<double> lower(static_cast<std::size_t>(n), 0.0), upper(static_cast<std::size_t>(n), 1.0);
  OsiClpSolverInterface solver;
  solver.loadProblem(matrix, lower.data(), upper.data(), m.objective.data(), m.rowLower.data(), m.rowUpper.data());
  for (int c = 0; c < n; ++c) solver.setInteger(c);
  solver.messageHandler()->setLogLevel(0);
  CbcModel model(solver);
  CbcSolverUsefulData data;
  CbcMain0(model, data);
  model.setLogLevel(0);
  const std::string sec = fmt::format("{:.3f}", std::max(0.01, seconds));
  const std::string ratio = fmt::format("{:.6g}", gap);
  const char* argv[] = {"sbcorla", "-log", "0", "-sec", sec.c_str(), "-ratio", ratio.c_str(), "-solve", "-quit"};
  CbcMain1(9, argv, model, [](CbcModel*, int) { return 0; }, data);
  MilpResult r;
  r.proven = model.isProvenOptimal();
  r.bound = model.getBestPossibleObjValue();
  if (model.bestSolution()) {
    r.found = true;
    r.values.assign(model.bestSolution(), model.bestSolution() + n);
    r.objective = model.getObjValue();
  }
  return r;
}

}  // namespace

void ExactParams::validate() const {
  if (!(gap >= 0 && gap < 1)) throw std::invalid_argument(fmt::format("gap must be in [0, 1), got {}", gap));
  if (limits.perDemand < 1 || limits.total < 1) throw std::invalid_argument("flow limits must be >= 1");
}

ExactSolver::ExactSolver(ExactParams params) : params_(std::move(params)) { params_.validate(); }

SolveResult ExactSolver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  const Team& team = problem.team;
  const std::size_t n = team.robotCount();
  const auto& required = problem.task.required;
  SolveResult result;
  result.figures = computeFigures(problem, result.solution);

  const FlowSet fs = enumerateFlows(problem, params_.limits);
  const double enumerated = termination.elapsed();

  // ---- the model ---------------------------------------------------------------------
  Milp m;
  std::vector<std::vector<std::vector<int>>> flowCol(n, std::vector<std::vector<int>>(required.size()));
  std::vector<int> assignedCol(n);
  std::map<std::uint32_t, int> placedCol;
  std::map<std::pair<RobotId, SensorId>, int> sensorCol;
  std::map<std::pair<RobotId, RobotId>, int> mssCol, mthCol;
  double heaviest = 1;
  for (const SchemaInstance& i : fs.instances) heaviest += team.schema(i.schema).cost;
  for (const SchemaInstance& i : fs.instances)
    for (SensorId s : team.schema(i.schema).sensors) heaviest += team.sensor(s).cost;

  for (RobotId r = 0; r < n; ++r) assignedCol[r] = m.column(-heaviest);
  const auto placedColumn = [&](std::uint32_t p) {
    const auto [it, added] = placedCol.try_emplace(p, 0);
    if (added) {
      const SchemaInstance& inst = fs.instances[fs.placed[p].instance];
      it->second = m.column(team.schema(inst.schema).cost);
      for (SensorId s : team.schema(inst.schema).sensors) {
        const auto [sc, sensorAdded] = sensorCol.try_emplace({inst.robot, s}, 0);
        if (sensorAdded) sc->second = m.column(team.sensor(s).cost);
        m.row({{it->second, 1}, {sc->second, -1}}, -1e30, 0);  // the sensor is paid
      }
      if (inst.role == Role::Receive) {
        const RobotId from = fs.instances[fs.placed[fs.placed[p].feeds.front()].instance].robot;
        const auto [lc, linkAdded] = mthCol.try_emplace({from, inst.robot}, 0);
        if (linkAdded) lc->second = m.column(0);
        m.row({{it->second, 1}, {lc->second, -1}}, -1e30, 0);
      }
    }
    return it->second;
  };
  std::size_t flowCount = 0;
  for (RobotId r = 0; r < n; ++r) {
    for (std::size_t k = 0; k < required.size(); ++k) {
      const auto& flows = fs.flows[r][k];
      std::vector<std::pair<int, double>> one, covers{{assignedCol[r], 1}};
      std::map<std::uint32_t, std::vector<std::pair<int, double>>> uses;
      std::map<RobotId, std::vector<std::pair<int, double>>> members;
      for (const Flow& f : flows) {
        const int c = m.column(0);
        ++flowCount;
        flowCol[r][k].push_back(c);
        one.push_back({c, 1});
        covers.push_back({c, -1});
        for (std::uint32_t p : f.placed) uses[p].push_back({c, 1});
        for (RobotId j : f.robots) members[j].push_back({c, 1});
      }
      if (!one.empty()) m.row(one, -1e30, 1);
      m.row(covers, -1e30, 0);  // assigned only when every type has a flow
      for (auto& [p, terms] : uses) {
        terms.push_back({placedColumn(p), -1});
        m.row(terms, -1e30, 0);
      }
      for (auto& [j, terms] : members) {
        const auto [uc, added] = mssCol.try_emplace({r, j}, 0);
        if (added) uc->second = m.column(0);
        terms.push_back({uc->second, -1});
        m.row(terms, -1e30, 0);
      }
    }
  }
  std::map<std::uint32_t, std::vector<std::pair<int, double>>> perInstance;
  for (const auto& [p, c] : placedCol) perInstance[fs.placed[p].instance].push_back({c, 1});
  for (auto& [i, terms] : perInstance)
    if (terms.size() > 1) m.row(terms, -1e30, 1);  // one feeding per instance
  std::map<RobotId, std::vector<std::pair<int, double>>> mssRows, mthRows;
  for (const auto& [key, c] : mssCol) mssRows[key.first].push_back({c, 1});
  for (const auto& [key, c] : mthCol) mthRows[key.first].push_back({c, 1});
  for (auto& [r, terms] : mssRows) m.row(terms, -1e30, team.limits().maxSubteam);
  for (auto& [j, terms] : mthRows) m.row(terms, -1e30, team.limits().maxHelp);

  const auto secondsLeft = [&] { return termination.remainingSeconds().value_or(1e7); };
  const auto extract = [&](const std::vector<double>& x) {
    TeamSolution sol;
    std::map<std::uint32_t, std::uint32_t> nodeOf;  // placed id -> solution node
    const auto add = [&](const auto& self, std::uint32_t p) -> std::uint32_t {
      if (const auto it = nodeOf.find(p); it != nodeOf.end()) return it->second;
      const PlacedNode& pn = fs.placed[p];
      std::vector<std::uint32_t> feeds;
      for (std::uint32_t f : pn.feeds) feeds.push_back(self(self, f));
      const SchemaInstance& inst = fs.instances[pn.instance];
      const std::uint32_t v = sol.add(inst);
      nodeOf.emplace(p, v);
      const auto inputs = inst.role == Role::Receive ? std::vector<TypeId>{team.schema(inst.schema).send}
                                                      : std::vector<TypeId>(team.inputsOf(inst.schema, inst.role).begin(),
                                                                            team.inputsOf(inst.schema, inst.role).end());
      for (std::size_t i = 0; i < feeds.size(); ++i)
        sol.connect(NodeRef::instance(feeds[i]), NodeRef::instance(v), inputs[i]);
      return v;
    };
    for (RobotId r = 0; r < n; ++r)
      for (std::size_t k = 0; k < required.size(); ++k)
        for (std::size_t f = 0; f < fs.flows[r][k].size(); ++f)
          if (x[static_cast<std::size_t>(flowCol[r][k][f])] > 0.5)
            sol.connect(NodeRef::instance(add(add, fs.flows[r][k][f].root)), NodeRef::goal(r), required[k]);
    return sol;
  };

  // Stage 1: most assigned robots, then least cost (one objective, a weight above every
  // possible cost on each assigned robot).
  const MilpResult costly = solveMilp(m, secondsLeft(), params_.gap);
  bool proven = costly.proven && fs.complete;
  const double bound = costly.bound;
  if (costly.found) {
    result.solution = extract(costly.values);
    result.figures = computeFigures(problem, result.solution);
    result.stats.firstSolutionSeconds = result.stats.bestSolutionSeconds = termination.elapsed();
    if (progress) progress({termination.elapsed(), 1, true, &result.figures});
    // Stage 2: at that number of robots and cost, the most probable solution.
    if (costly.proven && !termination.shouldStop(1)) {
      Milp prob = m;
      std::vector<std::pair<int, double>> assigned, cost;
      for (RobotId r = 0; r < n; ++r) assigned.push_back({assignedCol[r], 1});
      prob.row(assigned, static_cast<double>(result.figures.assigned.size()), 1e30);
      for (std::size_t c = 0; c < m.objective.size(); ++c)
        if (m.objective[c] > 0) cost.push_back({static_cast<int>(c), m.objective[c]});
      prob.row(cost, -1e30, result.figures.cost * (1 + 1e-9) + 1e-9);
      std::fill(prob.objective.begin(), prob.objective.end(), 0.0);
      for (const auto& [p, c] : placedCol) {
        const double s = team.schema(fs.instances[fs.placed[p].instance].schema).success;
        prob.objective[static_cast<std::size_t>(c)] = s > 0 ? -std::log(s) : 1e6;
      }
      const MilpResult likely = solveMilp(prob, secondsLeft(), 0);
      if (likely.found) {
        TeamSolution better = extract(likely.values);
        const SolutionFigures f = computeFigures(problem, better);
        if (!isBetter(result.figures, f)) {
          result.solution = std::move(better);
          result.figures = f;
          result.stats.bestSolutionSeconds = termination.elapsed();
        }
      }
      proven = proven && likely.proven;
    } else {
      proven = false;
    }
  }
  const double objective = result.figures.cost - heaviest * static_cast<double>(result.figures.assigned.size());
  result.status = proven ? SolveStatus::Optimal
                         : (costly.found && !result.figures.assigned.empty() ? SolveStatus::Feasible
                                                                            : (costly.proven && fs.complete
                                                                                   ? SolveStatus::Infeasible
                                                                                   : SolveStatus::Timeout));
  if (proven && result.figures.assigned.empty()) result.status = SolveStatus::Optimal;
  result.stats.elapsedSeconds = termination.elapsed();
  result.stats.iterations = 1;
  result.stats.stoppedBy = termination.check(0).value_or(StopReason::Completed);
  const double gapValue =
      costly.found ? std::abs(objective - bound) / std::max(1.0, std::abs(objective)) : 1.0;
  result.stats.extra = {{"proven_optimal", proven},
                        {"enumeration_complete", fs.complete},
                        {"enumeration_s", enumerated},
                        {"instances", fs.instances.size()},
                        {"placed_nodes", fs.placed.size()},
                        {"flows", flowCount},
                        {"columns", m.objective.size()},
                        {"rows", m.rows.size()},
                        {"bound_objective", bound},
                        {"objective", objective},
                        {"gap", proven ? 0.0 : gapValue}};
  return result;
}

}  // namespace sbcorla
