// The four applications of chapter 5 (docs/applications.md): determinism, round trips,
// schema counts, and hand-built intended solutions judged by the validator.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/problem_writer.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"

namespace sbcorla {
namespace {

constexpr std::array kApps{Application::A, Application::B, Application::C, Application::D};

std::string text(const Problem& p) { return teamToYaml(p.team) + "---\n" + taskToYaml(p.team, p.task); }

double schemasPerRobot(const Problem& p) {
  std::size_t total = 0;
  for (RobotId r = 0; r < p.team.robotCount(); ++r) total += p.team.schemasOf(r).size();
  return static_cast<double>(total) / static_cast<double>(p.team.robotCount());
}

bool has(const Team& t, RobotId r, const char* sensor) {
  const auto s = t.findSensor(sensor);
  const auto& v = t.robot(r).sensors;
  return s && std::find(v.begin(), v.end(), *s) != v.end();
}

/// Whether robot r could obtain every required type from its own schemas alone, without
/// communication. Over-approximates (any partner may be assumed), so "false" is a proof.
bool solvesAlone(const Problem& p, RobotId r) {
  std::set<TypeId> got;
  for (bool grew = true; grew;) {
    grew = false;
    for (SchemaId s : p.team.schemasOf(r)) {
      const Schema& d = p.team.schema(s);
      if (d.isCommunication() || got.count(d.output)) continue;
      if (std::all_of(d.inputs.begin(), d.inputs.end(), [&](TypeId t) { return got.count(t) > 0; }))
        got.insert(d.output), grew = true;
    }
  }
  return std::all_of(p.task.required.begin(), p.task.required.end(), [&](TypeId t) { return got.count(t) > 0; });
}

std::string violations(const ValidationReport& rep) {
  std::string out;
  for (const auto& v : rep.violations) out += std::string(ruleName(v.rule)) + ": " + v.message + "\n";
  return out;
}

/// Hand-built solutions by robot id; node() reuses an equal instance (`fresh` tells).
class Builder {
 public:
  explicit Builder(const Problem& p) : p_(p) {}
  std::uint32_t node(RobotId r, const char* schema, Role role = Role::None, RobotId about = kNoId,
                     bool* fresh = nullptr) {
    const SchemaInstance wanted{r, *p_.team.findSchema(schema), role, about};
    const auto it = std::find(sol_.nodes.begin(), sol_.nodes.end(), wanted);
    if (fresh) *fresh = it == sol_.nodes.end();
    return it != sol_.nodes.end() ? static_cast<std::uint32_t>(it - sol_.nodes.begin()) : sol_.add(wanted);
  }
  void edge(std::uint32_t a, std::uint32_t b, const char* type) {
    sol_.connect(NodeRef::instance(a), NodeRef::instance(b), *p_.team.findInfoType(type));
  }
  void goal(std::uint32_t a, RobotId r, const char* type) {
    sol_.connect(NodeRef::instance(a), NodeRef::goal(r), *p_.team.findInfoType(type));
  }
  /// Send node of `cs` on j (about `sendAbout` when relational), linked to the receive
  /// node on i (about `recvAbout`); `feed` feeds a fresh send node. Returns the receiver.
  std::uint32_t link(const char* cs, RobotId j, RobotId i, std::uint32_t feed, const char* sent, RobotId sendAbout,
                     RobotId recvAbout) {
    bool fresh = false;
    const auto s = node(j, cs, Role::Send, sendAbout, &fresh);
    if (fresh) edge(feed, s, sent);
    const auto v = node(i, cs, Role::Receive, recvAbout);
    edge(s, v, sent);
    return v;
  }
  ValidationReport check() const { return validate(p_, sol_); }
  TeamSolution& solution() { return sol_; }

 private:
  const Problem& p_;
  TeamSolution sol_;
};

bool assigned(const ValidationReport& rep, RobotId r) {
  return std::find(rep.figures.assigned.begin(), rep.figures.assigned.end(), r) != rep.figures.assigned.end();
}

// ---------------------------------------------------------------- all applications

TEST(Applications, SameSeedSameProblemOtherSeedsOtherTeams) {
  for (Application app : kApps)
    for (int n : {5, 25}) {
      EXPECT_EQ(text(generateApplication(app, n, 7)), text(generateApplication(app, n, 7)));
      std::set<std::string> seen;
      for (std::uint64_t seed = 1; seed <= 10; ++seed) seen.insert(teamToYaml(generateApplication(app, n, seed).team));
      EXPECT_GE(seen.size(), 3u) << applicationInfo(app).letter << " " << n;
    }
}

TEST(Applications, YamlRoundTrip) {
  for (Application app : kApps)
    for (int n : {5, 25, 100}) {
      const Problem p = generateApplication(app, n, 3);
      const std::string team = teamToYaml(p.team), task = taskToYaml(p.team, p.task);
      const ParsedTeamFile back = parseTeamText(team, "team.yaml");
      EXPECT_EQ(teamToYaml(back.team), team);
      EXPECT_EQ(taskToYaml(back.team, parseTaskText(task, "task.yaml", back.team)), task);
    }
}

TEST(Applications, NamesIdsCommAndLargeTeams) {
  const std::array<std::string, 4> names{"A-transport-", "B-box-pushing-", "C-formation-", "D-limited-resource-"};
  for (Application app : kApps)
    for (int n : {5, 1000}) {
      const Problem p = generateApplication(app, n, 1);
      ASSERT_EQ(p.team.robotCount(), static_cast<std::size_t>(n));
      EXPECT_EQ(p.team.name(), names[static_cast<std::size_t>(app)] + std::to_string(n));
      for (RobotId r = 0; r < p.team.robotCount(); r += 1 + r / 10) {
        EXPECT_EQ(p.team.robot(r).id, "r" + std::to_string(r + 1));
        EXPECT_TRUE(has(p.team, r, "comm"));
      }
    }
}

TEST(Applications, SizesBelowTheMinimumAreRejected) {
  EXPECT_NO_THROW(generateApplication(Application::A, 1, 1));
  EXPECT_NO_THROW(generateApplication(Application::B, 2, 1));
  EXPECT_NO_THROW(generateApplication(Application::C, 2, 1));
  EXPECT_NO_THROW(generateApplication(Application::D, 3, 1));
  const std::array<std::pair<Application, int>, 4> tooSmall{
      {{Application::B, 1}, {Application::C, 1}, {Application::D, 2}, {Application::A, 0}}};
  for (auto [app, n] : tooSmall) EXPECT_THROW(generateApplication(app, n, 1), std::invalid_argument);
  try {
    generateApplication(Application::D, 2, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3 robots"), std::string::npos) << e.what();
  }
}

TEST(Applications, SchemaCountsPerRobotInTheDocumentedRange) {
  // Range of the mean over seeds 1..20 at 25 robots (docs/applications.md).
  const std::array<std::pair<double, double>, 4> range{{{8.0, 9.2}, {16.0, 17.5}, {4.6, 5.4}, {7.8, 8.8}}};
  for (Application app : kApps) {
    double sum = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) sum += schemasPerRobot(generateApplication(app, 25, seed));
    const auto [lo, hi] = range[static_cast<std::size_t>(app)];
    EXPECT_GE(sum / 20, lo) << applicationInfo(app).letter;
    EXPECT_LE(sum / 20, hi) << applicationInfo(app).letter;
  }
}

// ---------------------------------------------------------------- A: transportation

struct TransportBuilder : Builder {
  const Problem& p;
  explicit TransportBuilder(const Problem& pr) : Builder(pr), p(pr) {}
  std::uint32_t ownF1(RobotId r) { return node(r, has(p.team, r, "gps") ? "ps1_gps" : "ps1_laser"); }
  void drive(RobotId r, std::uint32_t f1) {
    const auto ms = node(r, "ms_goto");
    edge(f1, ms, "f1");
    edge(node(r, "ps2"), ms, "f4");
    goal(ms, r, "f5");
  }
  // Helper h watches r, computes r's global position and sends it: r's own f1. The
  // helper's own f1 comes from `helperF1` when given, else from its gps or laser.
  std::uint32_t computedFor(RobotId h, RobotId r, std::optional<std::uint32_t> helperF1 = std::nullopt) {
    const auto w = node(h, has(p.team, h, "camera") ? "ps5_camera" : "ps5_laser", Role::None, r);
    const auto g = node(h, "ps3", Role::None, r);
    edge(helperF1 ? *helperF1 : ownF1(h), g, "f1");
    edge(w, g, "f3");
    return link("cs_other", h, r, g, "f2", r, kNoId);
  }
  // r (camera) receives t's own position as f2 about t, watches t, derives its own f1.
  std::uint32_t derivedFrom(RobotId t, RobotId r) {
    const auto v = link("cs_own", t, r, ownF1(t), "f1", kNoId, t);
    const auto d = node(r, "ps4", Role::None, t);
    edge(v, d, "f2");
    edge(node(r, "ps5_camera", Role::None, t), d, "f3");
    return d;
  }
};

RobotId findRobot(const Team& t, bool gps, bool laser, bool camera) {
  for (RobotId r = 0; r < t.robotCount(); ++r)
    if (has(t, r, "gps") == gps && has(t, r, "laser") == laser && has(t, r, "camera") == camera) return r;
  return kNoId;
}

TEST(ApplicationA, TheThreeIntendedFlowsValidate) {
  const Problem p = generateApplication(Application::A, 100, 1);
  const RobotId g = findRobot(p.team, true, false, false), l = findRobot(p.team, false, true, false);
  const RobotId blind = findRobot(p.team, false, false, false), watcher = findRobot(p.team, false, false, true);
  ASSERT_TRUE(g != kNoId && l != kNoId && blind != kNoId && watcher != kNoId);
  EXPECT_FALSE(solvesAlone(p, blind));
  EXPECT_FALSE(solvesAlone(p, watcher));
  EXPECT_TRUE(solvesAlone(p, g));
  TransportBuilder b(p);
  b.drive(g, b.ownF1(g));                       // by gps
  b.drive(l, b.ownF1(l));                       // by laser on a map
  b.drive(blind, b.computedFor(l, blind));      // l measures blind by laser, sends its f1
  b.drive(watcher, b.derivedFrom(g, watcher));  // g sends its own f1, watcher derives its own
  const auto rep = b.check();
  ASSERT_TRUE(rep.valid()) << violations(rep);
  for (RobotId r : {g, l, blind, watcher}) EXPECT_TRUE(assigned(rep, r)) << p.team.robot(r).id;
  EXPECT_EQ(rep.figures.assigned.size(), 4u);

  // Laundering: watcher passes g's position (f2 about g) on to blind as blind's own f1.
  TransportBuilder bad(p);
  const auto v = bad.link("cs_own", g, watcher, bad.ownF1(g), "f1", kNoId, g);
  bad.drive(blind, bad.link("cs_other", watcher, blind, v, "f2", blind, kNoId));
  bad.drive(g, bad.ownF1(g));
  const auto badRep = bad.check();
  EXPECT_TRUE(badRep.has(Rule::Subject)) << violations(badRep);
}

TEST(ApplicationA, EveryTeamHasACompleteSolutionAndAFairShareNeedsHelp) {
  int needy = 0, total = 0;
  for (int n : {1, 5, 25}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const Problem p = generateApplication(Application::A, n, seed);
      TransportBuilder b(p);
      std::vector<RobotId> helpers;
      for (RobotId r = 0; r < p.team.robotCount(); ++r) {
        if (has(p.team, r, "laser") || (has(p.team, r, "gps") && has(p.team, r, "camera"))) helpers.push_back(r);
        if (has(p.team, r, "gps") || has(p.team, r, "laser")) b.drive(r, b.ownF1(r));
      }
      std::size_t served = 0;
      for (RobotId r = 0; r < p.team.robotCount(); ++r) {
        if (has(p.team, r, "gps") || has(p.team, r, "laser")) continue;
        ++needy;
        ASSERT_LT(served / 3, helpers.size()) << "seed " << seed;
        const RobotId h = helpers[served++ / 3];
        b.drive(r, has(p.team, r, "camera") ? b.derivedFrom(h, r) : b.computedFor(h, r));
      }
      total += n;
      const auto rep = b.check();
      ASSERT_TRUE(rep.valid()) << "n " << n << " seed " << seed << "\n" << violations(rep);
      EXPECT_TRUE(rep.figures.complete) << "n " << n << " seed " << seed;
    }
  }
  EXPECT_GE(needy, total * 15 / 100);
  EXPECT_LE(needy, total * 30 / 100);
}

// The best solutions known for the benchmark's teams (seed 100 + size), built by hand
// (docs/exact.md, "Application A by hand"): robots with gps localise themselves; the
// others are served by hubs, robots with a camera and no gps that derive their own f1 from
// a gps partner's (ps4) and then compute it for up to three others (ps3). Each robot costs
// 4 (ms_goto and ps2 1, gps 3, or a hub's help 3); a hub adds its camera (2) less what
// ps4 saves against help (0.5); a partner's send (0.5) serves up to three hubs. So a team
// with n robots, h hubs and q partners costs 4n + 1.5h + 0.5q.
TEST(ApplicationA, HubSolutionsOfTheBenchmarkTeams) {
  struct Case {
    int robots;
    double cost;  // 4n + 1.5h + 0.5q, worked out by hand
  };
  for (const Case c : {Case{5, 22}, Case{10, 42}, Case{15, 63.5}, Case{20, 85}, Case{25, 105}}) {
    const Problem p = generateApplication(Application::A, c.robots, 100 + static_cast<std::uint64_t>(c.robots));
    const Team& t = p.team;
    const std::size_t maxHelp = t.limits().maxHelp;
    std::vector<RobotId> gps, needy;
    for (RobotId r = 0; r < t.robotCount(); ++r) (has(t, r, "gps") ? gps : needy).push_back(r);
    // As few hubs as can serve every needy robot (each serves itself and maxHelp others).
    const std::size_t hubCount = (needy.size() + maxHelp) / (maxHelp + 1);
    std::stable_partition(needy.begin(), needy.end(), [&](RobotId r) { return has(t, r, "camera"); });
    ASSERT_FALSE(gps.empty());
    ASSERT_GE(std::count_if(needy.begin(), needy.end(), [&](RobotId r) { return has(t, r, "camera"); }),
              static_cast<std::ptrdiff_t>(hubCount));
    TransportBuilder b(p);
    for (RobotId r : gps) b.drive(r, b.ownF1(r));
    std::vector<std::uint32_t> hubF1;
    for (std::size_t h = 0; h < hubCount; ++h) {
      hubF1.push_back(b.derivedFrom(gps[h / maxHelp], needy[h]));  // a partner serves maxHelp hubs
      b.drive(needy[h], hubF1.back());
    }
    for (std::size_t i = hubCount; i < needy.size(); ++i) {
      const std::size_t h = (i - hubCount) / maxHelp;
      b.drive(needy[i], b.computedFor(needy[h], needy[i], hubF1[h]));
    }
    const auto rep = b.check();
    ASSERT_TRUE(rep.valid()) << t.name() << "\n" << violations(rep);
    EXPECT_TRUE(rep.figures.complete) << t.name();
    const double partners = std::ceil(static_cast<double>(hubCount) / static_cast<double>(maxHelp));
    EXPECT_DOUBLE_EQ(rep.figures.cost, 4.0 * c.robots + 1.5 * static_cast<double>(hubCount) + 0.5 * partners);
    EXPECT_DOUBLE_EQ(rep.figures.cost, c.cost) << t.name();
    if (c.robots != 15) continue;
    // No bound the exact solver proves may exceed a known solution's cost (here its own
    // incumbent is worse: 66 after 60 s).
    const SolveResult r = WarmStartedExactSolver().solve(p, Termination{}.timeLimit(8));
    ASSERT_TRUE(validate(p, r.solution).valid());
    ASSERT_EQ(r.figures.assigned.size(), t.robotCount());
    EXPECT_LE(r.stats.extra.at("cost_lower_bound").get<double>(), c.cost);
    EXPECT_LE(r.stats.extra.at("charged_cost_bound").get<double>(), c.cost);
    if (r.stats.extra.contains("lagrangian_cost_bound")) {
      EXPECT_LE(r.stats.extra.at("lagrangian_cost_bound").get<double>(), c.cost);
    }
  }
}

// ---------------------------------------------------------------- B: box pushing

struct BoxBuilder : Builder {
  const Problem& p;
  explicit BoxBuilder(const Problem& pr) : Builder(pr), p(pr) {}
  bool l(RobotId r) const { return has(p.team, r, "laser"); }
  std::uint32_t box(RobotId r) { return node(r, l(r) ? "ps_box_laser" : "ps_box_sonar"); }
  std::uint32_t status(RobotId r) {  // from contact when r senses the box, else from its push
    bool fresh = false;
    if (!l(r) && !has(p.team, r, "sonar")) {
      const auto s = node(r, "ps_status", Role::None, kNoId, &fresh);
      if (fresh) edge(node(r, "ms_push"), s, "push");
      return s;
    }
    const auto c = node(r, l(r) ? "ps_contact_laser" : "ps_contact_sonar", Role::None, kNoId, &fresh);
    if (fresh) edge(box(r), c, "box_rel");
    const auto s = node(r, "ps_status_contact", Role::None, kNoId, &fresh);
    if (fresh) edge(c, s, "contact");
    return s;
  }
  std::uint32_t dir(RobotId r) {
    bool fresh = false;
    const auto d = node(r, "ps_dir_camera", Role::None, kNoId, &fresh);
    if (fresh) edge(node(r, "ps_goal_camera"), d, "goal_rel"), edge(box(r), d, "box_rel");
    return d;
  }
  std::uint32_t mate(RobotId h, RobotId r) { return node(h, "ps_mate_camera", Role::None, r); }
  std::uint32_t boxFor(RobotId h, RobotId r) {  // h tells r where the box is relative to r
    const auto m = node(h, "ps_mate_box", Role::None, r);
    edge(box(h), m, "box_rel");
    edge(mate(h, r), m, "mate_rel");
    return link("cs_box", h, r, m, "mate_box_rel", r, kNoId);
  }
  std::uint32_t dirFor(RobotId h, RobotId r) {  // h tells r its push direction
    const auto m = node(h, "ps_mate_dir", Role::None, r);
    edge(dir(h), m, "goal_dir");
    edge(mate(h, r), m, "mate_rel");
    return link("cs_dir", h, r, m, "mate_goal_dir", r, kNoId);
  }
  std::uint32_t statusFrom(RobotId j, RobotId r) { return link("cs_status", j, r, status(j), "status", kNoId, j); }
  void finish(RobotId r, std::uint32_t boxNode, std::uint32_t dirNode, std::uint32_t statusNode) {
    const auto push = node(r, "ms_push"), align = node(r, "ms_align");
    edge(dirNode, push, "goal_dir");
    edge(boxNode, push, "box_rel");
    edge(boxNode, align, "box_rel");
    goal(push, r, "push");
    goal(align, r, "align");
    goal(statusNode, r, "mate_status");
  }
  bool selfSufficient(RobotId r) const { return has(p.team, r, "camera") && (l(r) || has(p.team, r, "sonar")); }
};

TEST(ApplicationB, ARobotWithoutSensorsIsServedByOneTeammate) {
  const Problem p = generateApplication(Application::B, 1000, 1);
  RobotId bare = kNoId;
  std::vector<RobotId> helpers;
  for (RobotId r = 0; r < p.team.robotCount(); ++r) {
    if (p.team.robot(r).sensors.size() == 1 && bare == kNoId) bare = r;
    if (has(p.team, r, "laser") && has(p.team, r, "camera") && helpers.size() < 3) helpers.push_back(r);
  }
  ASSERT_TRUE(bare != kNoId && helpers.size() == 3);
  EXPECT_FALSE(solvesAlone(p, bare));
  const RobotId h = helpers[0];
  BoxBuilder b(p);  // h serves bare entirely; h learns bare's status (from bare's push)
  b.finish(h, b.box(h), b.dir(h), b.statusFrom(bare, h));
  b.finish(bare, b.boxFor(h, bare), b.dirFor(h, bare), b.statusFrom(h, bare));
  const auto rep = b.check();
  ASSERT_TRUE(rep.valid()) << violations(rep);
  EXPECT_TRUE(assigned(rep, bare));
  EXPECT_TRUE(assigned(rep, h));

  // Box position, direction and status from three different teammates: 4 robots > MSS 3.
  BoxBuilder wide(p);
  for (RobotId x : helpers) wide.finish(x, wide.box(x), wide.dir(x), wide.statusFrom(x == h ? helpers[1] : h, x));
  wide.finish(bare, wide.boxFor(helpers[0], bare), wide.dirFor(helpers[1], bare), wide.statusFrom(helpers[2], bare));
  const auto wideRep = wide.check();
  EXPECT_TRUE(wideRep.has(Rule::Mss)) << violations(wideRep);
  EXPECT_EQ(wideRep.violations.size(), 1u) << violations(wideRep);
}

TEST(ApplicationB, EveryTeamHasACompleteSolution) {
  for (int n : {2, 5, 25}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const Problem p = generateApplication(Application::B, n, seed);
      BoxBuilder b(p);
      std::vector<RobotId> self;
      for (RobotId r = 0; r < p.team.robotCount(); ++r)
        if (b.selfSufficient(r)) self.push_back(r);
      ASSERT_GE(self.size(), 2u);
      for (std::size_t i = 0; i < self.size(); ++i)  // status passed round a ring
        b.finish(self[i], b.box(self[i]), b.dir(self[i]), b.statusFrom(self[(i + 1) % self.size()], self[i]));
      std::size_t served = 0;
      for (RobotId r = 0; r < p.team.robotCount(); ++r) {
        if (b.selfSufficient(r)) continue;
        EXPECT_FALSE(solvesAlone(p, r));
        ASSERT_LT(served / 2, self.size());
        const RobotId h = self[served++ / 2];
        const bool seesBox = b.l(r) || has(p.team, r, "sonar");
        b.finish(r, seesBox ? b.box(r) : b.boxFor(h, r), b.dirFor(h, r), b.statusFrom(h, r));
      }
      const auto rep = b.check();
      ASSERT_TRUE(rep.valid()) << "n " << n << " seed " << seed << "\n" << violations(rep);
      EXPECT_TRUE(rep.figures.complete);
    }
  }
}

// ---------------------------------------------------------------- C: formation

/// The chain: r1 leads; r(i-1) sends its odometry position to ri, which follows it.
void chain(Builder& b, int n, int skipFollower = 0) {
  b.goal(b.node(0, "ms_lead"), 0, "setpoint");
  b.edge(b.node(0, "ps_odometry"), b.node(0, "ms_lead"), "pos");
  for (int i = 2; i <= n; ++i) {
    if (i == skipFollower) continue;
    const auto r = static_cast<RobotId>(i - 1), ahead = r - 1;
    const std::string cs = "cs_r" + std::to_string(i - 1) + "_r" + std::to_string(i);
    const std::string follow = "ms_follow_r" + std::to_string(i), aheadType = "pos_of_r" + std::to_string(i - 1);
    const auto v = b.link(cs.c_str(), ahead, r, b.node(ahead, "ps_odometry"), "pos", kNoId, ahead);
    const auto f = b.node(r, follow.c_str(), Role::None, ahead);
    b.edge(v, f, aheadType.c_str());
    b.edge(b.node(r, "ps_odometry"), f, "pos");
    b.goal(f, r, "setpoint");
  }
}

TEST(ApplicationC, TheFullChainIsValidAndComplete) {
  for (int n : {2, 5, 25}) {
    const Problem p = generateApplication(Application::C, n, 4);
    Builder b(p);
    chain(b, n);
    const auto rep = b.check();
    ASSERT_TRUE(rep.valid()) << violations(rep);
    EXPECT_TRUE(rep.figures.complete);
    EXPECT_TRUE(solvesAlone(p, 0));
    for (RobotId r = 1; r < p.team.robotCount(); ++r) EXPECT_FALSE(solvesAlone(p, r));
  }
}

TEST(ApplicationC, OnlyTheRobotAheadCanProvideThePosition) {
  const Problem p = generateApplication(Application::C, 5, 4);
  const RobotId r1 = 0, r3 = 2, r4 = 3;
  // r3 follows r1 instead of r2, over r1's channel to r2 or over r2's channel to r3.
  for (const char* cs : {"cs_r1_r2", "cs_r2_r3"}) {
    Builder b(p);
    chain(b, 5, 3);
    const auto v = b.link(cs, r1, r3, b.node(r1, "ps_odometry"), "pos", kNoId, r1);
    const auto f = b.node(r3, "ms_follow_r3", Role::None, r1);
    b.edge(v, f, "pos_of_r2");
    b.edge(b.node(r3, "ps_odometry"), f, "pos");
    b.goal(f, r3, "setpoint");
    const auto rep = b.check();
    EXPECT_TRUE(rep.has(Rule::Sensor)) << cs << "\n" << violations(rep);
    EXPECT_FALSE(rep.has(Rule::About)) << violations(rep);
  }
  {  // r3 follows r4 (the robot behind) over their channel: r3 lacks r4's follow sensor
    Builder b(p);
    chain(b, 5, 3);
    const auto v = b.link("cs_r3_r4", r4, r3, b.node(r4, "ps_odometry"), "pos", kNoId, r4);
    const auto f = b.node(r3, "ms_follow_r4", Role::None, r4);
    b.edge(v, f, "pos_of_r3");
    b.edge(b.node(r3, "ps_odometry"), f, "pos");
    b.goal(f, r3, "setpoint");
    const auto rep = b.check();
    EXPECT_TRUE(rep.has(Rule::Sensor)) << violations(rep);
    EXPECT_FALSE(rep.has(Rule::About)) << violations(rep);
  }
  // Structure: ms_follow_ri is on ri alone; cs_r(i-1)_ri on r(i-1) and ri alone.
  for (int i = 2; i <= 5; ++i) {
    const auto follow = *p.team.findSchema("ms_follow_r" + std::to_string(i));
    const auto cs = *p.team.findSchema("cs_r" + std::to_string(i - 1) + "_r" + std::to_string(i));
    for (RobotId r = 0; r < 5; ++r) {
      EXPECT_EQ(p.team.hasSchema(r, follow), r + 1 == static_cast<RobotId>(i));
      EXPECT_EQ(p.team.hasSchema(r, cs), r + 1 == static_cast<RobotId>(i) || r + 2 == static_cast<RobotId>(i));
    }
  }
}

// ---------------------------------------------------------------- D: limited resource

struct Shape {
  std::vector<RobotId> helpers, middle, needy;
};
Shape shapeOf(const Problem& p) {
  Shape s;
  for (RobotId r = 0; r < p.team.robotCount(); ++r)
    (has(p.team, r, "ref") ? s.helpers : has(p.team, r, "own") ? s.middle : s.needy).push_back(r);
  return s;
}
void solo(Builder& b, RobotId r) {
  const auto est = b.node(r, "ps_estimate"), act = b.node(r, "ms_act");
  b.edge(b.node(r, "ps_observe"), est, "obs");
  b.edge(est, act, "est");
  b.goal(act, r, "out");
}
void helped(Builder& b, RobotId h, RobotId r) {
  const auto ref = b.node(h, "ps_reference", Role::None, r);
  b.edge(b.node(h, "ps_estimate"), ref, "est");  // h runs solo() too
  const auto act = b.node(r, "ms_act");
  b.edge(b.link("cs_help", h, r, ref, "ref", r, kNoId), act, "est");
  b.goal(act, r, "out");
}

TEST(ApplicationD, ShapeHelpersTimesMaxHelpIsTheNeedyCount) {
  const std::array<std::array<int, 3>, 8> expected{
      // n, h, m
      {{3, 1, 1}, {4, 1, 2}, {5, 1, 2}, {14, 1, 2}, {15, 2, 4}, {25, 3, 6}, {100, 10, 20}, {1000, 100, 200}}};
  for (auto [n, h, m] : expected) {
    const Problem p = generateApplication(Application::D, n, 2);
    const Shape s = shapeOf(p);
    EXPECT_EQ(static_cast<int>(s.helpers.size()), h) << n;
    EXPECT_EQ(static_cast<int>(s.needy.size()), m) << n;
    EXPECT_EQ(static_cast<int>(s.helpers.size()) * p.team.limits().maxHelp, static_cast<int>(s.needy.size()));
    ASSERT_FALSE(s.middle.empty());
    EXPECT_EQ(s.helpers.back() + 1, s.middle.front());  // r1..rh help, the last m are needy
    EXPECT_EQ(s.middle.back() + 1, s.needy.front());
    for (RobotId r : s.needy) EXPECT_FALSE(solvesAlone(p, r));
    for (RobotId r : s.middle) EXPECT_TRUE(solvesAlone(p, r));
  }
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {  // needy robots are considered last by CA
    const Problem p = generateApplication(Application::D, 25, seed);
    const Shape s = shapeOf(p);
    std::size_t most = 0;
    for (RobotId r : s.middle) most = std::max(most, p.team.schemasOf(r).size());
    for (RobotId r : s.needy) EXPECT_GT(p.team.schemasOf(r).size(), most);
  }
}

TEST(ApplicationD, HelpIsEnoughForTheNeedyButNotForEveryone) {
  const Problem p = generateApplication(Application::D, 25, 5);
  const Shape s = shapeOf(p);
  const int mth = p.team.limits().maxHelp;
  {  // a needy robot's best solo attempt: it has no `own` sensor
    Builder b(p);
    solo(b, s.needy[0]);
    const auto rep = b.check();
    EXPECT_TRUE(rep.has(Rule::Sensor)) << violations(rep);
  }
  Builder b(p);
  for (RobotId r : s.helpers) solo(b, r);
  for (RobotId r : s.middle) solo(b, r);
  for (std::size_t k = 0; k < s.needy.size(); ++k) helped(b, s.helpers[k / static_cast<std::size_t>(mth)], s.needy[k]);
  const auto rep = b.check();
  ASSERT_TRUE(rep.valid()) << violations(rep);
  EXPECT_TRUE(rep.figures.complete);

  // A middle robot is cheaper with help than alone ...
  Builder alone(p), withHelp(p);
  solo(alone, s.helpers[0]), solo(alone, s.middle[0]);
  solo(withHelp, s.helpers[0]), helped(withHelp, s.helpers[0], s.middle[0]);
  const auto a = alone.check(), w = withHelp.check();
  ASSERT_TRUE(a.valid() && w.valid()) << violations(a) << violations(w);
  EXPECT_LT(w.figures.cost, a.figures.cost);
  // ... but helping it as well exceeds some helper's max_help.
  Builder more(p);
  for (RobotId r : s.helpers) solo(more, r);
  for (std::size_t k = 1; k < s.middle.size(); ++k) solo(more, s.middle[k]);
  for (std::size_t k = 0; k < s.needy.size(); ++k)
    helped(more, s.helpers[k / static_cast<std::size_t>(mth)], s.needy[k]);
  helped(more, s.helpers[0], s.middle[0]);
  EXPECT_TRUE(more.check().has(Rule::Mth));
}

}  // namespace
}  // namespace sbcorla
