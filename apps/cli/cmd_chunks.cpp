// sbcorla chunks: the SCS repository from the command line (harvest, list, show, export, import,
// prune).

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "file_plan.hpp"
#include "open_repository.hpp"
#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/chunk_text.hpp"
#include "sbcorla/chunks/coalition_text.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/service/chunk_exchange.hpp"
#include "sbcorla/util/atomic_file.hpp"

namespace sbcorla::cli {

namespace {

struct ChunksOptions {
  std::string repo = "scs.db";
  std::string output, robotType;  // filters
  std::string robot;              // list: chunks this robot of --team can play
  std::string team, task, solution;
  std::string file;  // export/import
  std::string format = "json";
  std::size_t index = 0;
  std::optional<std::size_t> capacity;  // prune
  bool dryRun = false;
  bool skipUnreadable = false;  // export
};

std::optional<std::string> opt(const std::string& s) { return s.empty() ? std::nullopt : std::optional(s); }

std::string summary(const FirstLevelChunk& c) {
  std::string types;
  for (std::size_t i = 1; i < c.robotTypes.size(); ++i) types += (i > 1 ? "," : "") + c.robotTypes[i];
  return fmt::format("{:<6} for type {:<16} cost {:<7} schemas {:<3} robots {}{}", c.outputType, c.receiverType(),
                     c.cost, c.schemaCount(), c.robotCount(), types.empty() ? "" : " (helpers: " + types + ")");
}

/// "2026-12-17T23:48:54Z", or "never" for 0.
std::string isoTime(std::int64_t unixSeconds) {
  if (unixSeconds == 0) return "never";
  const std::time_t t = static_cast<std::time_t>(unixSeconds);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

int runHarvest(const ChunksOptions& o) {
  FilePlan files;
  files.input("--team", o.team).input("--task", o.task).input("--solution", o.solution);
  planRepository(files, "--repo", o.repo, true);
  const Problem p = readProblem(o.team, opt(o.task) ? std::optional<std::filesystem::path>(o.task) : std::nullopt);
  const auto doc = readSolutionFile(o.solution);
  const auto report = checkSolution(p, doc);
  if (!report.valid()) {
    fmt::print(stderr, "error: {} is not a valid solution ({}); run sbcorla check for every problem\n", o.solution,
               report.violations.front().message);
    return kSolverInput;
  }
  // Opened once the inputs are known good: a bad input leaves no new repository behind.
  const std::shared_ptr<LearnedStore> repo = openRepository(o.repo, true);
  const TeamSolution solution = resolveSolution(p, doc).solution;
  const auto chunks = harvestChunks(p, solution);
  const auto templates = harvestCoalitions(p, solution);
  // One transaction: another writer's lock taken between the levels cannot leave half stored.
  const auto stored = onRepository(o.repo, [&] { return repo->storeLearned(chunks, {}, templates); });
  const StoreResult& r = stored.chunks;
  const StoreResult& c = stored.coalitions;
  fmt::print("harvested {} distinct chunks: {} new, {} already in {} ({} in all)\n", chunks.size(), r.added, r.present,
             o.repo, repo->chunkCount());
  fmt::print("harvested {} coalition templates: {} new, {} already in {} ({} in all)\n", templates.size(), c.added,
             c.present, o.repo, repo->coalitionCount());
  return kOk;
}

/// The repository a read command shows: it must exist, and is never written.
std::shared_ptr<LearnedStore> readRepository(const ChunksOptions& o) {
  FilePlan files;
  planRepository(files, "--repo", o.repo, false);
  return openRepository(o.repo, false);
}

/// The chunks a read command shows, with their usage figures; rows that cannot be read go to
/// `skipped`.
std::vector<StoredChunk> queriedStored(const ChunksOptions& o, const LearnedStore& repo, SkippedRows& skipped) {
  return onRepository(o.repo, [&] { return repo.queryStored(opt(o.output), opt(o.robotType), &skipped); });
}

/// One warning per row a read command left out.
void warnSkipped(const ChunksOptions& o, const SkippedRows& skipped) {
  for (const SkippedRow& row : skipped)
    fmt::print(stderr, "warning: {}: {}; skipped (written by another program?)\n", o.repo, skippedRowText(row));
}

std::vector<FirstLevelChunk> queried(const ChunksOptions& o) {
  std::vector<FirstLevelChunk> out;
  SkippedRows skipped;
  for (StoredChunk& s : queriedStored(o, *readRepository(o), skipped)) out.push_back(std::move(s.chunk));
  warnSkipped(o, skipped);
  return out;
}

std::string roleName(ChunkRole role) { return role == kChunkSelf ? "self" : fmt::format("helper{}", role); }

int runList(const ChunksOptions& o) {
  if (o.robot.empty() != o.team.empty()) {
    fmt::print(stderr, "error: --robot and --team go together (the chunks a robot of a team can play)\n");
    return kBadInput;
  }
  std::optional<ParsedTeamFile> p;
  std::optional<RobotId> robot;
  if (!o.team.empty()) {
    FilePlan files;
    files.input("--team", o.team);
    p = readTeamFile(o.team);
    robot = p->team.findRobot(o.robot);
    if (!robot) {
      fmt::print(stderr, "error: --robot: no robot '{}' in {}\n", o.robot, o.team);
      return kBadInput;
    }
  }
  const std::shared_ptr<LearnedStore> repo = readRepository(o);
  SkippedRows skipped;
  const auto chunks = queriedStored(o, *repo, skipped);
  warnSkipped(o, skipped);
  std::size_t shown = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    std::string roles;
    if (robot) {
      for (ChunkRole role : playableRoles(p->team, *robot, chunks[i].chunk))
        roles += (roles.empty() ? "" : ",") + roleName(role);
      if (roles.empty()) continue;
      roles = "  plays: " + roles;
    }
    ++shown;
    const ChunkUsage& u = chunks[i].usage;
    fmt::print("{:>4}  {}; harvested {}, used {}, last used {}, trials {}, successes {}{}\n", i,
               summary(chunks[i].chunk), u.harvested, u.used, isoTime(u.lastUsed), u.trials, u.successes, roles);
  }
  if (robot)
    fmt::print("{} of {} chunks can use robot {} (type {})\n", shown, chunks.size(), o.robot,
               p->team.robot(*robot).type);
  else
    fmt::print(
        "{} chunks{}\n", chunks.size(),
        skipped.empty() ? std::string() : fmt::format(" ({} stored rows that cannot be read skipped)", skipped.size()));
  if (repo->schemaVersion() < LearnedStore::kSchemaVersion)
    fmt::print(
        "note: {} has schema version {}, without some usage figures (shown as 0); any command that writes it "
        "upgrades it to version {}\n",
        o.repo, repo->schemaVersion(), LearnedStore::kSchemaVersion);
  return kOk;
}

int runPrune(const ChunksOptions& o) {
  FilePlan files;
  planRepository(files, "--repo", o.repo, false);  // it must exist: prune never creates a repository
  if (const auto file = onRepository(o.repo, [&] { return storeFile(o.repo); })) {
    const std::filesystem::path dir = file->has_parent_path() ? file->parent_path() : std::filesystem::path(".");
    // SQLite writes the file and its -wal and -shm files beside it.
    if (!o.dryRun && (::access(file->c_str(), W_OK) != 0 || ::access(dir.c_str(), W_OK | X_OK) != 0))
      throw InputError(o.repo, 0, 0,
                       "--repo: the repository is read-only (prune removes chunks from it; --dry-run only reads it)");
  }
  const std::shared_ptr<LearnedStore> repo = openRepository(o.repo, !o.dryRun);  // a dry run never writes
  const PruneResult r = onRepository(o.repo, [&] { return repo->prune(o.capacity, o.dryRun); });
  const std::string capacity =
      o.capacity ? fmt::format(" beyond the capacity of {}", *o.capacity) : " beyond no capacity";
  fmt::print("{} {} dominated and {}{}, {} {}{}\n", o.dryRun ? "would remove" : "removed", r.dominated.size(),
             r.overflow.size(), capacity, o.dryRun ? "keeping" : "kept", r.kept,
             r.protectedKept ? fmt::format(" ({} over the capacity: each the only chunk left for its output and "
                                           "receiver's signature)",
                                           r.protectedKept)
                             : std::string());
  const std::size_t sameShape = onRepository(o.repo, [&] { return repo->pruneSameShape(o.dryRun); });
  fmt::print("{} {} coalition templates of a shape a cheaper one has, {} {}\n", o.dryRun ? "would remove" : "removed",
             sameShape, o.dryRun ? "keeping" : "kept", repo->coalitionCount() - (o.dryRun ? sameShape : 0));
  return kOk;
}

int runShow(const ChunksOptions& o) {
  const auto chunks = queried(o);
  if (o.index >= chunks.size()) {
    fmt::print(stderr, "error: no chunk {} (the query has {})\n", o.index, chunks.size());
    return kBadInput;
  }
  fmt::print("{}\n", chunkToJson(chunks[o.index]).dump(1));
  return kOk;
}

int runExport(const ChunksOptions& o) {
  if (!o.file.empty() && o.file != "-") {
    FilePlan files;
    planRepository(files, "--repo", o.repo, false);
    files.output("--out", o.file);
  }
  const std::shared_ptr<LearnedStore> repo = readRepository(o);
  SkippedRows skipped;
  const auto stored = queriedStored(o, *repo, skipped);
  const auto coalitions = onRepository(o.repo, [&] { return repo->allCoalitions(&skipped); });
  const auto evidence = onRepository(o.repo, [&] { return repo->evidence(); });
  // An export is a copy: one that leaves rows out says so, and is only written when asked.
  if (!skipped.empty() && !o.skipUnreadable) {
    std::string rows;
    for (const SkippedRow& row : skipped) rows += (rows.empty() ? "" : "; ") + skippedRowText(row);
    throw InputError(o.repo, 0, 0,
                     fmt::format("--repo: {} stored rows cannot be read, nothing exported ({}); --skip-unreadable "
                                 "exports the others",
                                 skipped.size(), rows));
  }
  warnSkipped(o, skipped);
  const std::string text = o.format == "text" ? service::chunkExchangeText(stored, coalitions)
                                              : service::chunkExchangeJson(stored, coalitions, evidence);
  if (o.file.empty() || o.file == "-")
    fmt::print("{}", text);
  else
    writeFileAtomically(o.file, text);
  return kOk;
}

int runImport(const ChunksOptions& o) {
  FilePlan files;
  files.input("FILE", o.file);
  planRepository(files, "--repo", o.repo, true);
  std::ifstream in(o.file);
  if (!in) throw InputError(o.file, 0, 0, "cannot read file");
  std::stringstream ss;
  ss << in.rdbuf();
  const service::ChunkExchange exchange = service::parseChunkExchange(ss.str(), o.file);
  const auto& chunks = exchange.chunks;
  const auto& templates = exchange.coalitions;
  const std::shared_ptr<LearnedStore> repo = openRepository(o.repo, true);
  // One transaction: all of the file or nothing, whatever another writer does meanwhile.
  const auto stored = onRepository(o.repo, [&] { return service::importChunkExchange(*repo, exchange); });
  const StoreResult& r = stored.chunks;
  fmt::print("imported {} chunks: {} new, {} already present ({} in {})\n", chunks.size(), r.added, r.present,
             repo->chunkCount(), o.repo);
  if (!templates.empty()) {
    const StoreResult& c = stored.coalitions;
    fmt::print("imported {} coalition templates: {} new, {} already present ({} in {})\n", templates.size(), c.added,
               c.present, repo->coalitionCount(), o.repo);
  }
  if (!exchange.evidence.empty())
    fmt::print("imported {} rows of accommodation's evidence (added to {})\n", exchange.evidence.size(), o.repo);
  return kOk;
}

}  // namespace

Command addChunksCommand(CLI::App& root) {
  auto o = std::make_shared<ChunksOptions>();
  CLI::App* app = root.add_subcommand("chunks", "Read and write the SCS repository of first-level chunks.");
  app->require_subcommand(1);
  app->fallthrough();  // `chunks list --repo R` as well as `chunks --repo R list`
  app->add_option("--repo", o->repo, "Repository file (SQLite)")->capture_default_str();
  addLockTimeoutOption(app);
  auto filters = [&](CLI::App* sub) {
    sub->add_option("--output", o->output, "Only chunks providing this information type");
    sub->add_option("--robot-type", o->robotType, "Only chunks for this receiving robot type");
  };
  auto* harvest = app->add_subcommand("harvest", "Harvest the chunks of a valid solution into the repository");
  harvest->add_option("--team", o->team, "Team YAML")->required()->check(CLI::ExistingFile);
  harvest->add_option("--task", o->task, "Task YAML")->check(CLI::ExistingFile);
  harvest->add_option("--solution", o->solution, "Solution JSON")->required()->check(CLI::ExistingFile);
  auto* list = app->add_subcommand("list", "One line per chunk");
  filters(list);
  list->add_option("--robot", o->robot,
                   "Only chunks this robot of --team can play, by capability: a role whose schemas the robot has, "
                   "whatever its type name (needs --team)");
  list->add_option("--team", o->team, "Team YAML of --robot")->check(CLI::ExistingFile);
  auto* show = app->add_subcommand("show", "One chunk as JSON");
  filters(show);
  show->add_option("index", o->index, "Position in the (filtered) list")->required();
  auto* exp = app->add_subcommand(
      "export",
      "Chunks as JSON (sbcorla-chunks/2: with usage figures, templates and evidence) or in Figure 4.2's text format");
  filters(exp);
  exp->add_option("--format", o->format, "json or text (Figure 4.2)")
      ->check(CLI::IsMember({"json", "text"}))
      ->capture_default_str();
  exp->add_option("--out", o->file, "File to write (default: standard output)");
  exp->add_flag("--skip-unreadable", o->skipUnreadable,
                "Export the other rows when some stored rows cannot be read (written by another program), each "
                "named in a warning; without it such a repository is not exported (exit 2)");
  auto* imp = app->add_subcommand("import", "Add the chunks of an exported file");
  imp->add_option("file", o->file, "An exported file: JSON (sbcorla-chunks/2 or /1) or text (Figure 4.2), detected")
      ->required()
      ->check(CLI::ExistingFile);
  auto* prune = app->add_subcommand("prune", "Remove dominated chunks, and the least useful beyond a capacity");
  prune->add_option("--capacity", o->capacity, "Keep at most this many chunks (but see below)")
      ->check(CLI::NonNegativeNumber);
  prune->add_flag("--dry-run", o->dryRun, "Report what would be removed; change nothing (the file is only read)");
  prune->footer(
      "In one transaction:\n"
      "1. a chunk is dominated, and removed, when another has the same output type, the same fingerprint (schema "
      "definitions) and the same capability signature role by role (the schemas each role runs), and a cost lower "
      "by more than 1e-9 (relative); chunks of equal cost are all kept;\n"
      "2. with --capacity N, while more than N chunks are left, the least useful goes first: fewer uses in returned "
      "plans, then fewer harvests, then an older last use, then a higher cost, then the newer one. A chunk that is "
      "the only chunk left for its (output type, receiver's capability signature) pair is never removed, so more "
      "than N may be kept;\n"
      "3. a coalition template is removed when a cheaper one (or, at equal cost, an older one) gives the same types "
      "and has the same shape: the same definitions and, role by role, the same schemas and whether the role is "
      "served. ECA3 reads only the cheapest of each shape, so nothing it uses is removed.");
  return {app, [o, harvest, list, show, exp, imp, prune] {
            if (prune->parsed()) return runPrune(*o);
            if (harvest->parsed()) return runHarvest(*o);
            if (list->parsed()) return runList(*o);
            if (show->parsed()) return runShow(*o);
            if (exp->parsed()) return runExport(*o);
            if (imp->parsed()) return runImport(*o);
            return static_cast<int>(kBadInput);
          }};
}

}  // namespace sbcorla::cli
