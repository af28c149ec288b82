#pragma once
// Terse construction of hand-built solutions by names: node("r5", "ps3", "", "r1").

#include <string>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla::test {

class SolutionBuilder {
 public:
  explicit SolutionBuilder(const Problem& problem) : problem_(problem) {}

  std::uint32_t node(const std::string& robot, const std::string& schema, const std::string& role = "",
                     const std::string& about = "") {
    const Team& t = problem_.team;
    SchemaInstance n;
    n.robot = *t.findRobot(robot);
    n.schema = *t.findSchema(schema);
    n.role = role == "send" ? Role::Send : role == "receive" ? Role::Receive : Role::None;
    n.about = about.empty() ? kNoId : *t.findRobot(about);
    return solution_.add(n);
  }
  void edge(std::uint32_t from, std::uint32_t to, const std::string& info) {
    solution_.connect(NodeRef::instance(from), NodeRef::instance(to), type(info));
  }
  void goal(std::uint32_t from, const std::string& robot, const std::string& info) {
    solution_.connect(NodeRef::instance(from), NodeRef::goal(*problem_.team.findRobot(robot)), type(info));
  }
  TypeId type(const std::string& name) const { return *problem_.team.findInfoType(name); }
  TeamSolution& solution() { return solution_; }

 private:
  const Problem& problem_;
  TeamSolution solution_;
};

}  // namespace sbcorla::test
