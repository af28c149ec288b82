#include "sbcorla/experiment/study.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/yaml_fields.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "yaml_json.hpp"

namespace sbcorla {

namespace {

using detail::scalarJson;
using detail::YamlFields;

bool registered(std::string_view algo) { return findSolver(algo) != nullptr; }

using Point = std::map<std::string, nlohmann::json>;

struct Block {
  YAML::Node node;
  RunKind kind = RunKind::Solve;
  std::string series;
  std::vector<Application> apps;
  std::vector<int> robots;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> algorithms;
  double timeLimit = 10;
  std::optional<double> onlineTimeLimit;
  bool stopAtFirst = false, trace = false;
  EcaTeam ecaTeam = EcaTeam::Same;
  std::vector<Point> points{Point{}};
};

class Parser {
 public:
  explicit Parser(std::string source) : y_(std::move(source)) {}

  Study parse(const std::string& text, const std::string& variant) {
    const YAML::Node root = y_.load(text);
    y_.checkMap(root, "study", {"study", "description", "figures", "quick", "full"});
    Study s;
    s.variant = variant;
    const YAML::Node name = YamlFields::get(root, "study");
    s.name = YamlFields::present(name) ? y_.name(name, "study") : std::filesystem::path(y_.source()).stem().string();
    if (const YAML::Node d = YamlFields::get(root, "description"); YamlFields::present(d))
      s.description = y_.scalar(d, "description");
    for (const YAML::Node& f : y_.sequence(YamlFields::get(root, "figures"), "figures"))
      s.figures.push_back(y_.scalar(f, "figures"));
    if (variant != "quick" && variant != "full")
      throw InputError(y_.source(), 0, 0, "variant must be quick or full, got '" + variant + "'");
    const YAML::Node blocks = YamlFields::get(root, variant);
    if (!YamlFields::present(blocks)) y_.fail(root, "the study has no '" + variant + "' variant");
    const auto list = y_.sequence(blocks, variant);
    if (list.empty()) y_.fail(blocks, "'" + variant + "' must list at least one block of runs");
    std::map<std::string, int> lineOfKey;
    for (const YAML::Node& b : list) {
      const Block block = readBlock(b, s.warnings);
      for (RunSpec& r : expand(block)) {
        const std::string key = r.key();
        const int line = b.Mark().line + 1;
        if (auto [it, fresh] = lineOfKey.emplace(key, line); !fresh)
          y_.fail(b, fmt::format("run '{}' is already listed by the block at line {}", r.label(), it->second));
        s.runs.push_back(std::move(r));
      }
    }
    return s;
  }

 private:
  Block readBlock(const YAML::Node& node, std::vector<std::string>& warnings) {
    y_.checkMap(node, "block",
                {"kind", "series", "apps", "robots", "seeds", "algorithms", "optional_algorithms", "time_limit",
                 "online_time_limit", "params", "grid", "zip", "stop_at_first", "trace", "eca_team"});
    Block b;
    b.node = node;
    const YAML::Node kind = YamlFields::get(node, "kind");
    if (!YamlFields::present(kind)) y_.fail(node, "block: 'kind' is required (solve, learn, learn_then_eca)");
    const auto k = parseRunKind(y_.scalar(kind, "kind"));
    if (!k) y_.fail(kind, "kind must be solve, learn or learn_then_eca, got '" + kind.Scalar() + "'");
    b.kind = *k;
    if (const YAML::Node s = YamlFields::get(node, "series"); YamlFields::present(s)) {
      b.series = y_.name(s, "series");
    }
    for (const YAML::Node& a : required(node, "apps")) {
      const auto app = parseApplication(y_.scalar(a, "apps"));
      if (!app) y_.fail(a, "apps: '" + a.Scalar() + "' is not an application (A, B, C or D)");
      b.apps.push_back(*app);
    }
    for (const YAML::Node& r : required(node, "robots")) {
      const long long n = y_.integer(r, "robots");
      if (n < 1 || n > 100000) y_.fail(r, fmt::format("robots must be between 1 and 100000, got {}", n));
      b.robots.push_back(static_cast<int>(n));
    }
    for (const YAML::Node& sd : required(node, "seeds")) {
      const long long n = y_.integer(sd, "seeds");
      if (n < 0) y_.fail(sd, fmt::format("seeds must be non-negative, got {}", n));
      b.seeds.push_back(static_cast<std::uint64_t>(n));
    }
    for (Application app : b.apps)
      for (std::size_t i = 0; i < b.robots.size(); ++i) {
        try {
          (void)generateApplication(app, b.robots[i], 1);
        } catch (const std::invalid_argument& e) {
          y_.fail(y_.sequence(YamlFields::get(node, "robots"), "robots")[i],
                  fmt::format("application {}: {}", applicationInfo(app).letter, e.what()));
        }
      }
    readAlgorithms(node, b, warnings);
    if (const YAML::Node t = YamlFields::get(node, "time_limit"); YamlFields::present(t)) {
      b.timeLimit = y_.number(t, "time_limit");
      if (b.timeLimit <= 0) y_.fail(t, fmt::format("time_limit must be > 0 seconds, got {}", t.Scalar()));
    }
    if (const YAML::Node t = YamlFields::get(node, "online_time_limit"); YamlFields::present(t)) {
      if (b.kind != RunKind::LearnThenEca) y_.fail(t, "online_time_limit applies to learn_then_eca blocks only");
      b.onlineTimeLimit = y_.number(t, "online_time_limit");
      if (*b.onlineTimeLimit <= 0) y_.fail(t, fmt::format("online_time_limit must be > 0 seconds, got {}", t.Scalar()));
    }
    b.stopAtFirst = flag(node, "stop_at_first");
    b.trace = flag(node, "trace");
    if (b.trace && b.kind == RunKind::Solve) y_.fail(node, "trace applies to learn and learn_then_eca blocks only");
    if (const YAML::Node e = YamlFields::get(node, "eca_team"); YamlFields::present(e)) {
      const std::string v = y_.scalar(e, "eca_team");
      if (b.kind != RunKind::LearnThenEca) y_.fail(e, "eca_team applies to learn_then_eca blocks only");
      if (v != "same" && v != "other") y_.fail(e, "eca_team must be same or other, got '" + v + "'");
      b.ecaTeam = v == "same" ? EcaTeam::Same : EcaTeam::Other;
    }
    readPoints(node, b);
    checkParameters(b);
    return b;
  }

  std::vector<YAML::Node> required(const YAML::Node& node, const char* key) {
    const YAML::Node v = YamlFields::get(node, key);
    if (!YamlFields::present(v)) y_.fail(node, std::string("block: '") + key + "' is required");
    auto list = y_.sequence(v, key);
    if (list.empty()) y_.fail(v, std::string(key) + " must list at least one value");
    return list;
  }

  bool flag(const YAML::Node& node, const char* key) {
    const YAML::Node v = YamlFields::get(node, key);
    if (!YamlFields::present(v)) return false;
    const std::string s = y_.scalar(v, key);
    if (s != "true" && s != "false") y_.fail(v, std::string(key) + " must be true or false, got '" + s + "'");
    return s == "true";
  }

  void readAlgorithms(const YAML::Node& node, Block& b, std::vector<std::string>& warnings) {
    const YAML::Node list = YamlFields::get(node, "algorithms");
    std::vector<std::pair<std::string, YAML::Node>> named;
    for (const YAML::Node& a : y_.sequence(list, "algorithms")) named.emplace_back(y_.name(a, "algorithms"), a);
    for (const YAML::Node& a : y_.sequence(YamlFields::get(node, "optional_algorithms"), "optional_algorithms")) {
      const std::string name = y_.name(a, "optional_algorithms");
      if (registered(name))
        named.emplace_back(name, a);
      else
        warnings.push_back(fmt::format("{}:{}: optional algorithm '{}' is not in this build; its runs are left out",
                                       y_.source(), a.Mark().line + 1, name));
    }
    if (named.empty() && b.kind == RunKind::Solve && !YamlFields::present(YamlFields::get(node, "optional_algorithms")))
      y_.fail(node, "a solve block needs 'algorithms'");
    for (const auto& [name, at] : named) {
      if (!registered(name)) y_.fail(at, "unknown algorithm '" + name + "' (available: " + solverNames() + ")");
      const SolverEntry& entry = *findSolver(name);
      if (b.kind == RunKind::Solve && entry.store == StoreUse::Requires)
        y_.fail(at, name + " needs learned chunks: use a learn_then_eca block");
      if (b.kind == RunKind::Learn && !entry.can.reportsGenerations)
        y_.fail(at, "a learn block runs a solver with generations (" +
                        solversWith(&SolverCapabilities::reportsGenerations) + ") only, got '" + name + "'");
      if (b.kind == RunKind::LearnThenEca && !entry.can.readsChunks)
        y_.fail(at, "a learn_then_eca block runs a solver of first-level chunks (" +
                        solversWith(&SolverCapabilities::readsChunks) + ") after learning, got '" + name + "'");
      if (std::find(b.algorithms.begin(), b.algorithms.end(), name) != b.algorithms.end())
        y_.fail(at, "algorithm '" + name + "' is listed twice");
      b.algorithms.push_back(name);
    }
    if (b.kind == RunKind::Learn && b.algorithms.empty()) b.algorithms.push_back("el");
    if (b.kind == RunKind::LearnThenEca && b.algorithms.empty() && named.empty() &&
        !YamlFields::present(YamlFields::get(node, "optional_algorithms")))
      b.algorithms.push_back("eca");
  }

  /// params (fixed), grid (cartesian product) and zip (lists in lockstep) into points.
  void readPoints(const YAML::Node& node, Block& b) {
    std::set<std::string> used;
    Point fixed;
    if (const YAML::Node p = YamlFields::get(node, "params"); YamlFields::present(p)) {
      y_.checkOpenMap(p, "params");
      for (auto it = p.begin(); it != p.end(); ++it) {
        const std::string k = it->first.Scalar();
        fixed[k] = scalarJson(y_, it->second, "params: " + k);
        used.insert(k);
      }
    }
    std::vector<Point> points{fixed};
    if (const YAML::Node g = YamlFields::get(node, "grid"); YamlFields::present(g)) {
      y_.checkOpenMap(g, "grid");
      for (auto it = g.begin(); it != g.end(); ++it) {
        const std::string k = it->first.Scalar();
        if (!used.insert(k).second) y_.fail(it->first, "parameter '" + k + "' is given twice (params, grid, zip)");
        const auto values = y_.sequence(it->second, "grid: " + k);
        if (values.empty()) y_.fail(it->first, "grid: " + k + " must list at least one value");
        std::vector<Point> next;
        for (const Point& pt : points)
          for (const YAML::Node& v : values) {
            Point q = pt;
            q[k] = scalarJson(y_, v, "grid: " + k);
            next.push_back(std::move(q));
          }
        points = std::move(next);
      }
    }
    if (const YAML::Node z = YamlFields::get(node, "zip"); YamlFields::present(z)) {
      y_.checkOpenMap(z, "zip");
      std::vector<Point> rows;
      std::size_t length = 0;
      for (auto it = z.begin(); it != z.end(); ++it) {
        const std::string k = it->first.Scalar();
        if (!used.insert(k).second) y_.fail(it->first, "parameter '" + k + "' is given twice (params, grid, zip)");
        const auto values = y_.sequence(it->second, "zip: " + k);
        if (rows.empty()) {
          length = values.size();
          rows.resize(length);
        }
        if (values.size() != length || length == 0)
          y_.fail(it->first, fmt::format("zip: every list must have the same non-zero length ({} has {}, the first {})",
                                         k, values.size(), length));
        for (std::size_t i = 0; i < length; ++i) rows[i][k] = scalarJson(y_, values[i], "zip: " + k);
      }
      std::vector<Point> next;
      for (const Point& pt : points)
        for (const Point& row : rows) {
          Point q = pt;
          q.insert(row.begin(), row.end());
          next.push_back(std::move(q));
        }
      points = std::move(next);
    }
    b.points = std::move(points);
  }

  /// Builds each solver once per point so that bad names and values fail at load time.
  void checkParameters(const Block& b) {
    for (const Point& pt : b.points) {
      nlohmann::json params(pt);
      const std::string solver = b.kind == RunKind::Solve ? "" : "el";
      try {
        if (b.kind == RunKind::Solve) {
          for (const std::string& a : b.algorithms) {
            const SolverEntry* e = findSolver(a);
            for (const auto& item : params.items())
              if (!e->accepts(item.key())) throw std::invalid_argument(a + ": unknown parameter '" + item.key() + "'");
            (void)makeSolver(a, params);
          }
        } else {
          if (params.contains("threads")) throw std::invalid_argument("el: threads is set by the runner (1 per run)");
          (void)makeSolver("el", params);
        }
      } catch (const std::invalid_argument& e) {
        const YAML::Node at = YamlFields::present(YamlFields::get(b.node, "grid"))  ? YamlFields::get(b.node, "grid")
                              : YamlFields::present(YamlFields::get(b.node, "zip")) ? YamlFields::get(b.node, "zip")
                              : YamlFields::present(YamlFields::get(b.node, "params"))
                                  ? YamlFields::get(b.node, "params")
                                  : b.node;
        y_.fail(at, std::string("bad parameters: ") + e.what());
      }
    }
  }

  std::vector<RunSpec> expand(const Block& b) {
    std::vector<RunSpec> runs;
    for (Application app : b.apps)
      for (int n : b.robots)
        for (std::uint64_t seed : b.seeds)
          for (const std::string& algo : b.algorithms)
            for (const Point& pt : b.points) {
              RunSpec r;
              r.kind = b.kind;
              r.series = b.series;
              r.app = app;
              r.robots = n;
              r.seed = seed;
              r.algorithm = algo;
              r.params = nlohmann::json(pt);
              if (r.params.is_null()) r.params = nlohmann::json::object();
              r.timeLimit = b.timeLimit;
              r.onlineTimeLimit = b.onlineTimeLimit;
              r.stopAtFirst = b.stopAtFirst;
              r.trace = b.trace;
              r.ecaTeam = b.ecaTeam;
              runs.push_back(std::move(r));
            }
    return runs;
  }

  YamlFields y_;
};

}  // namespace

Study parseStudy(const std::string& text, const std::string& source, const std::string& variant) {
  return Parser(source).parse(text, variant);
}

Study loadStudy(const std::filesystem::path& file, const std::string& variant) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, 0, "cannot read the study file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseStudy(text.str(), file.string(), variant);
}

}  // namespace sbcorla
