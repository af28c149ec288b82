#pragma once
/// @file team_assembler.hpp
/// @brief Grows a team solution robot by robot (CA/RA step 5): binds a potential
/// solution's helper roles to real robots, lets helpers produce what they must send from
/// their own schemas and what they already hold, reuses every instance that exists (a
/// helper's schemas serve its own goal and those it helps and are paid once), checks MTH
/// and MSS, and undoes a failed attempt exactly.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/search/potential_solution.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla {

class TeamAssembler {
 public:
  explicit TeamAssembler(const Problem& problem);

  /// @brief A point to roll back to.
  struct Mark {
    std::size_t log = 0;
    std::uint64_t version = 0;
  };
  [[nodiscard]] Mark mark() const { return {log_.size(), version_}; }
  void rollback(Mark m);

  /// @brief Polls `termination` (time and cancellation) while assigning: once it says
  /// stop, assign() fails at once and interrupted() is true. Null: never interrupted.
  void watch(const Termination* termination) { watch_ = termination; }
  [[nodiscard]] bool interrupted() const { return interrupted_; }

  /// @brief Serves `robot` with `ps`, trying helpers in `helperOrder` (earlier first).
  /// On success the graph holds the new nodes and edges and true is returned; on failure
  /// nothing changed.
  bool assign(RobotId robot, const PotentialSolution& ps, const std::vector<RobotId>& helperOrder);

  /// @brief Starts from `base` (a valid solution, e.g. assembled from chunks) on an empty
  /// assembler: its instances, edges and links become the graph, `served` its served
  /// robots; later assignments reuse them. Goal edges of robots not in `served` are left out.
  void adopt(const TeamSolution& base, const std::vector<RobotId>& served);

  /// @brief A lower bound of what assign(robot, ps) would add to the cost: the served
  /// robot's nodes that cannot be reused (no instance of their schema there yet) and the
  /// sensors they would switch on.
  [[nodiscard]] double lowerBound(RobotId robot, const PotentialSolution& ps) const;

  [[nodiscard]] const TeamSolution& solution() const { return solution_; }
  /// @brief Cost of the graph so far (section 3).
  [[nodiscard]] double cost() const { return cost_; }
  [[nodiscard]] bool served(RobotId r) const { return served_[r]; }

 private:
  enum class Op : std::uint8_t { Node, Edge, Target, Served };
  struct LogEntry {
    Op op;
    std::uint32_t a = 0, b = 0;
  };

  std::uint32_t addNode(const SchemaInstance& n);
  void addEdge(NodeRef from, NodeRef to, TypeId info);
  bool addTarget(RobotId sender, RobotId receiver);                      ///< false when MTH would break
  [[nodiscard]] bool canTarget(RobotId sender, RobotId receiver) const;  ///< addTarget would succeed
  std::optional<std::uint32_t> find(const SchemaInstance& n) const;
  [[nodiscard]] bool sensorActive(RobotId robot, SensorId sensor) const {
    const std::size_t slot = sensorSlot(robot, sensor);
    return slot != kNoSlot && sensorUse_[slot] > 0;
  }
  static constexpr std::size_t kNoSlot = ~std::size_t{0};
  /// Where (robot, sensor) is counted in sensorUse_; kNoSlot when the robot lacks the sensor.
  [[nodiscard]] std::size_t sensorSlot(RobotId robot, SensorId sensor) const {
    const auto& mine = team_.robot(robot).sensors;
    for (std::size_t i = 0; i < mine.size(); ++i)
      if (mine[i] == sensor) return sensorOffset_[robot] + i;
    return kNoSlot;
  }
  /// sensorSlot for a sensor a node uses: its robot must have it.
  [[nodiscard]] std::size_t usedSensorSlot(RobotId robot, SensorId sensor) const;

  // Materialising a potential solution on robot `self_` under `binding_`.
  std::optional<std::uint32_t> materialize(std::uint16_t templateNode);
  std::optional<std::uint32_t> ensureSend(RobotId sender, SchemaId channel, RobotId subject);
  /// Cheapest way for `robot` to hold `type` about `subject` from its own schemas and
  /// what it holds already (no further help): cost, or +inf.
  double planCost(RobotId robot, TypeId type, RobotId subject, int depth) const;
  double planCostMemo(RobotId robot, TypeId type, RobotId subject, int depth) const;
  void newPlan(RobotId robot, RobotId subject) const;
  std::optional<std::uint32_t> produce(RobotId robot, TypeId type, RobotId subject, int depth);
  std::optional<std::uint32_t> build(RobotId robot, TypeId type, RobotId subject, int depth);
  std::size_t memoSlot(TypeId type, RobotId subject, int depth) const;
  std::optional<std::uint32_t> existingProducer(RobotId robot, TypeId type, RobotId subject) const;
  bool withinSubteam(RobotId robot, const std::vector<std::uint32_t>& goalFeeders) const;
  /// The task's min_success holds for the closure of these goal feeders.
  [[nodiscard]] bool reliableEnough(const std::vector<std::uint32_t>& goalFeeders) const;
  bool bindRoles(std::size_t role, const std::vector<RobotId>& helperOrder);
  /// Adds the robots the demands completed by binding `role` certainly bring into the
  /// subteam; false when it would pass MSS (no binding of the later roles can succeed).
  bool subteamStaysWithin(std::size_t role);
  /// Calls `visit` once on every instance `from` draw on, themselves included, until it
  /// returns false.
  template <class Visit>
  void visitUpstream(const std::vector<std::uint32_t>& from, Visit&& visit) const;
  /// Owners of the nodes that `from` draw on, themselves included; only the first
  /// max_subteam + 1 found when there are more (every subteam check then fails).
  [[nodiscard]] std::vector<RobotId> closureOwners(const std::vector<std::uint32_t>& from) const;
  /// Owners of what `sender`'s sends for `demands` (indices into the potential solution's,
  /// in this order) draw on, from the current state, or nullptr when it cannot send them.
  const std::vector<RobotId>* sendOwners(RobotId sender, const std::vector<std::uint16_t>& demands);
  void orderDemands();

  const Team& team_;
  TeamSolution solution_;
  std::vector<std::vector<std::uint32_t>> byRobot_;  ///< instances per robot (few: searched linearly)
  // Incoming edges per node as intrusive lists (no allocation per node): inHead_[node] is
  // its last incoming edge, inNext_[edge] the one before.
  std::vector<std::uint32_t> inHead_, inNext_;
  /// Per node, what it makes available to its robot's other nodes: its output type (kNoId
  /// for a send) and whom that is about.
  struct NodeOutput {
    TypeId type;
    RobotId subject;
  };
  std::vector<NodeOutput> nodeOutput_;
  std::vector<std::uint32_t> buildFeeds_;  ///< build()'s feeders, a stack shared by its recursion
  mutable std::vector<std::uint32_t> visitStamp_, visitStack_;
  mutable std::uint32_t visitGeneration_ = 0;
  std::vector<std::set<RobotId>> targets_;
  // Nodes using each sensor of each robot: robot r's sensors from sensorOffset_[r] on, in
  // the order the robot lists them (by team it was robots x sensors, 800 MB at 10,000
  // robots of application C, where every robot has sensors of its own).
  std::vector<std::size_t> sensorOffset_;
  std::vector<int> sensorUse_;
  std::vector<bool> served_;
  std::vector<std::uint32_t> sensorClass_;  ///< robots with the same sensors share a class
  std::vector<std::uint32_t> aboutCount_;   ///< per robot, the instances about it
  std::vector<double> cheapestProducer_;    ///< per type, the cheapest schema (not a channel) making it
  std::vector<LogEntry> log_;
  double cost_ = 0;
  // Memo of planCost within one planning step, reset by bumping the generation. A step's
  // subjects are its robot, its subject or none, so the memo is types x 3 x depths (by
  // robot it was types x robots x depths: 6 GB at 10,000 robots of application C).
  mutable RobotId planRobot_ = kNoId, planSubject_ = kNoId;
  mutable std::vector<double> memoValue_;
  mutable std::vector<std::uint32_t> memoStamp_;
  mutable std::vector<SchemaId> memoChoice_;
  mutable std::uint32_t memoGeneration_ = 0;
  // Every state of the graph has its own version (a rollback returns to the version it had),
  // so what a helper can send is computed once per state, not once per candidate.
  std::uint64_t version_ = 0, versions_ = 0;
  // What a helper can send, kept while its instances stay as they are: each robot's stamp
  // changes when an instance or an input is added to it (a rollback restores it).
  std::vector<std::uint64_t> robotStamp_, stampLog_;
  std::uint64_t stamps_ = 0;
  void touch(RobotId r);    ///< robot r changes: a new stamp (the old one logged)
  void untouch(RobotId r);  ///< undoes the last touch of r
  /// A send's subject as a memo key (see the definition).
  std::uint32_t subjectKey(RobotId sender, SchemaId channel, RobotId subject, std::vector<RobotId>& fresh) const;
  mutable std::vector<RobotId> freshSubjects_;
  mutable std::unordered_map<std::uint64_t, std::pair<double, std::uint64_t>> sendCost_;  ///< cost, sender's stamp
  double sendCost(RobotId sender, SchemaId channel, RobotId subject) const;
  struct KeyHash {
    std::size_t operator()(const std::vector<std::uint32_t>& k) const noexcept {
      std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a over the words
      for (auto w : k) h = (h ^ w) * 0x100000001b3ULL;
      return static_cast<std::size_t>(h);
    }
  };
  struct SendTrial {
    std::uint64_t stamp = 0;                     ///< the sender's when tried
    std::optional<std::vector<RobotId>> owners;  ///< none: it cannot send them
  };
  std::unordered_map<std::vector<std::uint32_t>, SendTrial, KeyHash> sendOwners_;
  std::vector<std::uint32_t> ownersKey_;
  // What each robot brings to a helper role whose checks involve no other helper role, per
  // state, served robot and what the role asks (its demands and the sends they need): many
  // potential solutions, and every binding of the roles before it, ask the same of it.
  struct RoleVerdict {
    std::uint8_t state =
        0;  ///< 0 not yet known; 1 fits; 2 fails (does not fit, or passes MSS with the served robot alone)
    const std::vector<RobotId>* owners = nullptr;  ///< whom its sends draw on (null: not tried)
  };
  std::unordered_map<std::vector<std::uint32_t>, std::vector<RoleVerdict>, KeyHash> verdicts_;
  std::vector<std::uint32_t> verdictsKey_;
  std::uint64_t verdictsVersion_ = ~std::uint64_t{0};
  RobotId verdictsSelf_ = kNoId;
  std::vector<std::vector<RoleVerdict>*> roleVerdicts_;  ///< per role of the assign in progress; null: not kept
  /// nullptr when the role's checks involve another helper role
  std::vector<RoleVerdict>* verdictsFor(RoleIndex role);
  /// Whether robot `r` fits `role` (channels, MTH, what it can send); the demands it checks
  /// are those completed by binding `role`.
  bool fitsRole(std::size_t role);
  void joinSubteam(RobotId r);
  /// Fills `verdict` for the robot bound to `role` (`sends`: the role sends something).
  void judge(std::size_t role, bool sends, RoleVerdict& verdict);

  std::optional<double> minSuccess_;
  SuccessEstimates estimates_;
  const Termination* watch_ = nullptr;
  std::uint32_t polls_ = 0;
  bool interrupted_ = false;
  bool poll();  ///< true when the watched termination says stop (checked every few calls)

  // State of the assign() in progress.
  RobotId self_ = kNoId;
  const PotentialSolution* ps_ = nullptr;
  std::vector<RobotId> binding_;
  std::vector<std::vector<std::uint16_t>> demandOrder_;  ///< per helper role: its demands, in build order
  std::vector<RoleIndex> demandsReady_;  ///< per helper role: the role after which its demands are bound
  bool trialsExact_ = false;
  std::vector<RobotId> subteam_;             ///< robots certainly in the subteam of the binding so far
  std::vector<std::size_t> orderPositions_;  ///< each robot's place in the helper order of this assign()
  std::vector<RobotId> orderPositionsOf_;    ///< the helper order orderPositions_ holds
  bool orderPositionsValid_ = false;
  const std::vector<std::size_t>& orderPositions(const std::vector<RobotId>& helperOrder);
  std::vector<std::vector<RobotId>> schemaHolders_;  ///< per schema: the robots that have it
  std::vector<std::vector<RobotId>> roleHolders_;    ///< per helper role: channelHolders' answer
  /// The robots that have every channel `role` sends on, in the helper order: nullptr when
  /// a large share of the team has them (then the whole order is walked).
  const std::vector<RobotId>* channelHolders(RoleIndex role, const std::vector<RobotId>& helperOrder);
  std::vector<std::optional<std::uint32_t>> memo_;
};

}  // namespace sbcorla
