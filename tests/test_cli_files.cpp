// What the sbcorla command does to the user's files: outputs written atomically into
// regular files, through links and with their mode; special files written directly; any
// output that names an input (or another output) refused before the work, leaving every
// file byte-identical; inputs and repositories checked before the work.

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/paths.hpp"
#include "support/spec_example_files.hpp"

namespace sbcorla {
namespace {

namespace fs = std::filesystem;

struct Files : test::SpecExampleFiles {
  [[nodiscard]] std::vector<std::string> solve(const fs::path& out, std::vector<std::string> more = {}) const {
    more.insert(more.begin(), {"--algo", "ca"});
    return solveArgs(out, more);
  }
  /// A repository with the spec example's chunks in it.
  [[nodiscard]] fs::path repository() const {
    fs::path repo = at("r.db");
    const auto r = test::runCli({"chunks", "harvest", "--repo", repo.string(), "--team", team.string(), "--task",
                                 task.string(), "--solution", solution.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return repo;
  }
};

std::string bytes(const fs::path& p) { return test::readText(p); }

bool isSolution(const std::string& text) { return text.find("\"format\"") != std::string::npos; }

TEST(CliFiles, OutThroughASymlinkWritesItsTargetAndKeepsTheLink) {
  Files f;
  const fs::path target = f.dir.write("target.json", "old\n"), link = f.at("link.json");
  fs::create_symlink(target, link);
  const auto r = test::runCli(f.solve(link));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(isSolution(bytes(target))) << bytes(target);
}

TEST(CliFiles, OutKeepsTheModeOfTheFileItReplaces) {
  Files f;
  const fs::path out = f.dir.write("out.json", "old\n");
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_EQ(test::runCli(f.solve(out)).exitCode, 0);
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_TRUE(isSolution(bytes(out)));
}

TEST(CliFiles, OutWithAHardLinkWritesInPlaceSoBothNamesShowIt) {
  Files f;
  const fs::path out = f.dir.write("out.json", "old\n"), other = f.at("other.json");
  fs::create_hard_link(out, other);
  ASSERT_EQ(test::runCli(f.solve(out)).exitCode, 0);
  EXPECT_EQ(fs::hard_link_count(out), 2U);
  EXPECT_TRUE(fs::equivalent(out, other));
  EXPECT_TRUE(isSolution(bytes(other)));
}

TEST(CliFiles, OutToAFifoFeedsItsReader) {
  Files f;
  const fs::path fifo = f.at("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto reader = std::async(std::launch::async, [&] { return bytes(fifo); });
  ASSERT_EQ(test::runCli(f.solve(fifo)).exitCode, 0);
  EXPECT_TRUE(isSolution(reader.get()));
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(CliFiles, OutToDevStdoutPrintsTheSolution) {
  Files f;
  const auto r = test::runCli(f.solve("/dev/stdout"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(isSolution(r.out)) << r.out;
}

TEST(CliFiles, OutNamingAnInputIsRefusedBeforeTheSearch) {
  Files f;
  const std::string team = bytes(f.team);
  const fs::path link = f.at("team-link.yaml");
  fs::create_symlink(f.team, link);
  for (const fs::path& out : {f.team, f.dir.path() / "." / "team.yaml", link}) {
    const auto r = test::runCli(f.solve(out));
    EXPECT_EQ(r.exitCode, 2) << out;
    EXPECT_NE(r.err.find("error: "), std::string::npos);
    EXPECT_NE(r.err.find("--out is the --team file"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(bytes(f.team), team);
  }
}

TEST(CliFiles, TwoOutputsToOneFileAreRefused) {
  Files f;
  const auto r = test::runCli(f.solve(f.at("x.json"), {"--dot", f.at("x.json").string()}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out and --dot name the same file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(f.at("x.json")));
}

TEST(CliFiles, LearnOutOverItsRepositoryIsRefusedAndTheRepositoryKept) {
  Files f;
  const fs::path repo = f.repository();
  const std::string before = bytes(repo);
  const auto r = test::runCli({"learn", "--team", f.team.string(), "--task", f.task.string(), "--repo", repo.string(),
                               "--out", repo.string(), "-g", "2"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--repo and --out name the same file"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("el:"), std::string::npos) << r.out;
  EXPECT_EQ(bytes(repo), before);
}

TEST(CliFiles, ChunksExportOverItsRepositoryIsRefusedAndTheRepositoryKept) {
  Files f;
  const fs::path repo = f.repository();
  const std::string before = bytes(repo);
  const auto r = test::runCli({"chunks", "export", "--repo", repo.string(), "--out", repo.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out is the --repo file"), std::string::npos) << r.err;
  EXPECT_EQ(bytes(repo), before);
}

TEST(CliFiles, ReadCommandsNeverCreateARepository) {
  Files f;
  const fs::path typo = f.at("typo.db");
  for (const char* cmd : {"list", "export"}) {
    const auto r = test::runCli({"chunks", cmd, "--repo", typo.string()});
    EXPECT_EQ(r.exitCode, 2) << cmd;
    EXPECT_NE(r.err.find(typo.string() + ": --repo: no such repository"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(typo));
  }
}

TEST(CliFiles, ABadRepositoryIsNamedBeforeEvolutionRuns) {
  Files f;
  const fs::path text = f.dir.write("notes.db", "not a database\n");
  const fs::path folder = f.at("folder.db");
  fs::create_directory(folder);
  const fs::path missing = f.at("missing") / "r.db";
  for (const fs::path& repo : {text, folder, missing}) {
    const auto r = test::runCli(
        {"learn", "--team", f.team.string(), "--task", f.task.string(), "--repo", repo.string(), "-g", "2"});
    EXPECT_EQ(r.exitCode, 2) << repo;
    EXPECT_NE(r.err.find("error: " + repo.string() + ":"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("el:"), std::string::npos) << r.out;
  }
  EXPECT_EQ(bytes(text), "not a database\n");
}

TEST(CliFiles, AReadOnlyRepositoryIsRefusedBeforeEvolutionRuns) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes read-only files";
  Files f;
  const fs::path repo = f.repository();
  fs::permissions(repo, fs::perms::owner_read);
  const auto r = test::runCli({"learn", "--team", f.team.string(), "--task", f.task.string(), "--repo", repo.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("read-only"), std::string::npos) << r.err;
}

TEST(CliFiles, InputsThatAreNotRegularFilesOrTooLargeAreRefused) {
  Files f;
  auto r = test::runCli({"check", "--team", "/dev/zero", "--task", f.task.string(), "--solution", f.solution.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("error: /dev/zero: --team must be a regular file, got a character device"), std::string::npos)
      << r.err;
  r = test::runCli(
      {"check", "--team", f.dir.path().string(), "--task", f.task.string(), "--solution", f.solution.string()});
  EXPECT_EQ(r.exitCode, 2);
  r = test::runCli({"check", "--max-input-mb", "0.0001", "--team", f.team.string(), "--task", f.task.string(),
                    "--solution", f.solution.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--team is larger than --max-input-mb 0.0001"), std::string::npos) << r.err;
}

TEST(CliFiles, GenerateIntoAFileIsRefusedAndTheFileKept) {
  Files f;
  const fs::path file = f.dir.write("not-a-dir", "keep\n");
  const auto r = test::runCli({"generate", "--app", "A", "--out", file.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out must be a directory"), std::string::npos) << r.err;
  EXPECT_EQ(bytes(file), "keep\n");
}

TEST(CliFiles, ABadImportLeavesNoRepositoryAndNamesItsLine) {
  Files f;
  const fs::path bad = f.dir.write("bad.json", "{\n \"format\": \"sbcorla-chunks/1\",\n \"chunks\": [,]\n}\n");
  const fs::path repo = f.at("new.db");
  const auto r = test::runCli({"chunks", "import", bad.string(), "--repo", repo.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("error: " + bad.string() + ":3: not valid JSON"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(repo));
}

TEST(CliFiles, ACyclicChunkIsRefusedAndTheRepositoryKeepsWhatItHad) {
  // An exported chunk with an edge back into its flow was imported, and then ECA, the
  // portfolio and online sessions on that robot type died with SIGSEGV.
  Files f;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const fs::path repo = f.at("scs.db");
  const std::vector<std::string> problem = {"--team", (ex / "team.yaml").string(), "--task",
                                            (ex / "task.yaml").string()};
  std::vector<std::string> harvest = {"chunks", "harvest",    "--solution", (ex / "solution.json").string(),
                                      "--repo", repo.string()};
  harvest.insert(harvest.end(), problem.begin(), problem.end());
  ASSERT_EQ(test::runCli(harvest).exitCode, 0);
  const fs::path exported = f.at("chunks.json");
  ASSERT_EQ(test::runCli({"chunks", "export", "--repo", repo.string(), "--out", exported.string()}).exitCode, 0);
  nlohmann::json doc = nlohmann::json::parse(bytes(exported));
  for (auto& chunk : doc["chunks"])
    if (chunk["edges"].size() >= 2) {
      const nlohmann::json& e = chunk["edges"][0];
      chunk["edges"].push_back({{"from", e["to"]}, {"to", e["from"]}, {"info", e["info"]}});
      break;
    }
  const fs::path poisoned = f.dir.write("poisoned.json", doc.dump(1));
  const std::string before = bytes(f.at("scs.db"));
  const auto r = test::runCli({"chunks", "import", poisoned.string(), "--repo", repo.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("its edges form a cycle"), std::string::npos) << r.err;
  EXPECT_EQ(bytes(f.at("scs.db")), before);
  std::vector<std::string> eca = {
      "solve", "--algo", "eca", "--repo", repo.string(), "--out", f.at("eca.json").string()};
  eca.insert(eca.end(), problem.begin(), problem.end());
  EXPECT_EQ(test::runCli(eca).exitCode, 0);
}

TEST(CliFiles, AnOutputInAMissingDirectoryOrOnADirectoryIsRefusedBeforeTheSearch) {
  Files f;
  auto r = test::runCli(f.solve(f.at("missing") / "o.json"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out: directory " + f.at("missing").string() + " does not exist"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  r = test::runCli(f.solve(f.dir.path()));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out must name a file, got a directory"), std::string::npos) << r.err;
}

// simulate, experiment and generate check their files as solve does (issue 36).

/// The spec example as a scenario in the same folder, naming its files relatively.
struct Scenario : Files {
  fs::path scenario = dir.write("s.yaml", "team: team.yaml\ntask: task.yaml\nepisodes: 2\n");
  [[nodiscard]] std::vector<std::string> simulate(const fs::path& out) const {
    return {"simulate", "--scenario", scenario.string(), "--out", out.string()};
  }
};

TEST(CliFiles, SimulateOutNamingTheScenarioOrAFileItNamesIsRefusedAndEveryFileKept) {
  // It overwrote the scenario (or its team file) with the CSV and exited 0.
  Scenario f;
  const std::string scenario = bytes(f.scenario), team = bytes(f.team), task = bytes(f.task);
  const fs::path link = f.at("s-link.yaml"), hard = f.at("team-hard.yaml");
  fs::create_symlink(f.scenario, link);
  fs::create_hard_link(f.team, hard);
  for (const auto& [out, message] : std::vector<std::pair<fs::path, std::string>>{
           {f.scenario, "--out is the --scenario file"},
           {link, "--out is the --scenario file"},
           {f.dir.path() / "." / "team.yaml", "--out is the team of s.yaml file"},
           {hard, "--out is the team of s.yaml file"},
           {f.task, "--out is the task of s.yaml file"}}) {
    const auto r = test::runCli(f.simulate(out));
    EXPECT_EQ(r.exitCode, 2) << out;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0U) << r.err;
    EXPECT_NE(r.err.find(message + "; refusing to overwrite an input"), std::string::npos) << out << ": " << r.err;
    EXPECT_EQ(r.out, "") << out;
    EXPECT_EQ(bytes(f.scenario), scenario);
    EXPECT_EQ(bytes(f.team), team);
    EXPECT_EQ(bytes(f.task), task);
    EXPECT_TRUE(fs::is_symlink(link));
  }
  // A scenario in another folder names its files from there: they are still recognised.
  const fs::path sub = f.at("sub");
  fs::create_directory(sub);
  const fs::path other = f.dir.write("sub/s.yaml", "team: ../team.yaml\ntask: ../task.yaml\nepisodes: 2\n");
  const auto r = test::runCli({"simulate", "--scenario", other.string(), "--out", f.team.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out is the team of s.yaml file"), std::string::npos) << r.err;
  EXPECT_EQ(bytes(f.team), team);
}

TEST(CliFiles, SimulateOutInAMissingDirectoryOrOnADirectoryIsRefusedBeforeTheWork) {
  // Exit 4 after the simulation; now 2 before it, nothing printed or written.
  Scenario f;
  auto r = test::runCli(f.simulate(f.at("missing") / "x.csv"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out: directory " + f.at("missing").string() + " does not exist"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(f.at("missing")));
  r = test::runCli(f.simulate(f.dir.path()));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out must name a file, got a directory"), std::string::npos) << r.err;
  // /dev/ outputs are written directly, as for solve.
  r = test::runCli(f.simulate("/dev/stdout"));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.rfind("mode,episode,", 0), 0U) << r.out;
}

TEST(CliFiles, SimulateOutInAReadOnlyDirectoryIsRefusedBeforeTheWork) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only directories";
  Scenario f;
  const fs::path locked = f.at("locked");
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  const auto r = test::runCli(f.simulate(locked / "x.csv"));
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out: cannot create files in directory " + locked.string()), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(fs::is_empty(locked));
}

TEST(CliFiles, ScenarioFilesThatAreNotRegularFilesOrTooLargeAreRefused) {
  // team: /dev/zero read 617 MB in 3 s, a FIFO hung, a directory was "file is empty".
  Scenario f;
  const fs::path fifo = f.at("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path csv = f.at("x.csv");
  for (const auto& [team, kind] : std::vector<std::pair<std::string, std::string>>{
           {"/dev/zero", "a character device"}, {fifo.string(), "a FIFO"}, {f.dir.path().string(), "a directory"}}) {
    const fs::path bad = f.dir.write("bad.yaml", "team: " + team + "\nepisodes: 2\n");
    const auto r = test::runCli({"simulate", "--scenario", bad.string(), "--out", csv.string()});
    EXPECT_EQ(r.exitCode, 2) << team;
    EXPECT_NE(r.err.find("error: " + team + ": team of bad.yaml must be a regular file, got " + kind),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(csv));
  }
  auto r = test::runCli({"--max-input-mb", "0.0001", "simulate", "--scenario", f.scenario.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(f.team.string() + ": team of s.yaml is larger than --max-input-mb 0.0001"), std::string::npos)
      << r.err;
  // The scenario itself.
  const fs::path empty = f.dir.write("empty.yaml", "");
  for (const auto& [scenario, message] : std::vector<std::pair<std::string, std::string>>{
           {"/dev/zero", "--scenario must be a regular file, got a character device"},
           {fifo.string(), "--scenario must be a regular file, got a FIFO"},
           {f.dir.path().string(), "--scenario must be a regular file, got a directory"},
           {empty.string(), "file is empty"},
           {f.at("nowhere.yaml").string(), "--scenario: cannot read: No such file or directory"}}) {
    r = test::runCli({"simulate", "--scenario", scenario, "--out", csv.string()});
    EXPECT_EQ(r.exitCode, 2) << scenario;
    EXPECT_NE(r.err.find("error: " + scenario + ": " + message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(csv));
  }
}

TEST(CliFiles, ExperimentOutNamingTheStudyOrAFileThatIsNotACsvIsRefused) {
  Files f;
  const fs::path study = f.dir.write("study.yaml", test::readText(test::sourceDir() / "experiments" / "costs.yaml"));
  const std::string before = bytes(study);
  const fs::path link = f.at("study-link.yaml"), fifo = f.at("pipe");
  fs::create_symlink(study, link);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto experiment = [&](const fs::path& out, bool dryRun) {
    std::vector<std::string> args{"experiment", "--study", study.string(), "--out", out.string(), "--jobs", "1"};
    if (dryRun) args.emplace_back("--dry-run");
    return test::runCli(args);
  };
  for (const auto& [out, message] : std::vector<std::pair<fs::path, std::string>>{
           {study, "--out is the --study file"},
           {link, "--out is the --study file"},
           {fifo, "--out must be a regular file (the CSV is read back to resume the study), got a FIFO"},
           {"/dev/null",
            "--out must be a regular file (the CSV is read back to resume the study), got a character "
            "device"},
           {study / "x.csv", "--out's directory must be a directory, got a file"},
           {f.dir.path(), "--out must name a file, got a directory"}})
    for (const bool dryRun : {true, false}) {
      const auto r = experiment(out, dryRun);  // the FIFO and /dev/null hung or failed after reading the study
      EXPECT_EQ(r.exitCode, 2) << out;
      EXPECT_NE(r.err.find(message), std::string::npos) << out << ": " << r.err;
      EXPECT_EQ(r.out, "") << out;
      EXPECT_EQ(bytes(study), before);
    }
  // A missing folder is created for a run, never for a dry run.
  const auto r = experiment(f.at("new") / "deeper" / "x.csv", true);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(f.at("new")));
}

TEST(CliFiles, ExperimentAndGenerateIntoAReadOnlyDirectoryAreRefusedBeforeTheWork) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only directories";
  Files f;
  const fs::path study = f.dir.write("study.yaml", test::readText(test::sourceDir() / "experiments" / "costs.yaml"));
  const fs::path locked = f.at("locked");
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  const auto e = test::runCli({"experiment", "--study", study.string(), "--out", (locked / "x.csv").string()});
  const auto eNew =
      test::runCli({"experiment", "--study", study.string(), "--out", (locked / "new" / "x.csv").string()});
  const auto g = test::runCli({"generate", "--app", "A", "--out", locked.string()});
  const auto gNew = test::runCli({"generate", "--app", "A", "--out", (locked / "gen").string()});
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_EQ(e.exitCode, 2);
  EXPECT_NE(e.err.find("cannot create files in directory " + locked.string()), std::string::npos) << e.err;
  EXPECT_EQ(eNew.exitCode, 2);
  EXPECT_NE(eNew.err.find("cannot create directory " + (locked / "new").string()), std::string::npos) << eNew.err;
  EXPECT_EQ(g.exitCode, 2);  // was 4, after generating
  EXPECT_NE(g.err.find("--out: cannot create files in directory " + locked.string()), std::string::npos) << g.err;
  EXPECT_EQ(gNew.exitCode, 2);
  EXPECT_NE(gNew.err.find("--out: cannot create directory " + (locked / "gen").string()), std::string::npos)
      << gNew.err;
  for (const auto& r : {e, eNew, g, gNew}) EXPECT_EQ(r.out, "");
  EXPECT_TRUE(fs::is_empty(locked));
}

TEST(CliFiles, GenerateRefusesAFolderWhoseFilesCannotBeWritten) {
  Files f;
  const fs::path out = f.at("gen");
  fs::create_directories(out / "task.yaml");
  const auto r = test::runCli({"generate", "--app", "A", "--out", out.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find((out / "task.yaml").string() + ": --out's task.yaml must name a file, got a directory"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "team.yaml"));
}

/// While it lives, writes past `bytes` fail with EFBIG (SIGXFSZ ignored) in this process
/// and the commands it starts: a disk that is full for large files.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &previous_);
    previousHandler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = previous_;
    limit.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previousHandler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit previous_{};
  void (*previousHandler_)(int) = nullptr;
};

TEST(CliFiles, AFailedGenerateRemovesOnlyTheFoldersItCreated) {
  // A generate that failed to write (a full disk) left its new, empty folder behind.
  Files f;
  const fs::path fresh = f.at("new") / "gen", existing = f.at("existing");
  fs::create_directory(existing);
  test::CliResult a, b;
  {
    const FileSizeLimit limit(4096);  // 200 robots of A take about 60 KB
    a = test::runCli({"generate", "--app", "A", "--robots", "200", "--out", fresh.string()});
    b = test::runCli({"generate", "--app", "A", "--robots", "200", "--out", existing.string()});
  }
  EXPECT_EQ(a.exitCode, 4);
  EXPECT_NE(a.err.find("File too large"), std::string::npos) << a.err;
  EXPECT_FALSE(fs::exists(f.at("new")));
  EXPECT_EQ(b.exitCode, 4);
  EXPECT_TRUE(fs::is_directory(existing));
  EXPECT_TRUE(fs::is_empty(existing));
}

}  // namespace
}  // namespace sbcorla
