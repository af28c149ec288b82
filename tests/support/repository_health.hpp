#pragma once
// What every test that touches a repository asserts afterwards (issue 36): SQLite's
// integrity check passes and every chunk search runs on it through the command.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sbcorla/util/sqlite.hpp"
#include "support/paths.hpp"

namespace sbcorla::test {

/// The dissertation's example team and task as command arguments.
inline std::vector<std::string> dissertationProblemArgs() {
  const auto ex = sourceDir() / "examples" / "dissertation";
  return {"--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string()};
}

/// `PRAGMA integrity_check` of the file, read-only ("ok" when sound).
inline std::string integrityOf(const std::filesystem::path& file) {
  SqliteDatabase db(file, 30000, SqliteMode::ReadOnly);
  SqliteStatement q(db.handle(), "PRAGMA integrity_check");
  return q.step() ? q.text(0) : std::string("no answer");
}

/// `sbcorla solve --algo ALGO --repo REPO` on the dissertation's problem, a plan to `out`.
inline CliResult solveWith(const std::string& algo, const std::filesystem::path& repo, const std::filesystem::path& out,
                           std::vector<std::string> more = {}) {
  std::vector<std::string> args = {"solve", "--algo",     algo,           "--repo", repo.string(),
                                   "--out", out.string(), "--time-limit", "1"};
  if (algo == "era") more.insert(more.end(), {"--set", "trials=200"});
  if (algo == "eca3") more.insert(more.end(), {"--set", "orderings=64"});
  const auto problem = dissertationProblemArgs();
  args.insert(args.end(), problem.begin(), problem.end());
  args.insert(args.end(), more.begin(), more.end());
  return runCli(args);
}

/// The searches that read a repository.
inline const std::vector<std::string>& chunkSearches() {
  static const std::vector<std::string> all = {"eca", "era", "eca2", "eca3"};
  return all;
}

/// The file passes the integrity check and ECA, ERA, ECA v.2 and ECA3 run on it (exit 0).
inline void expectHealthy(const std::filesystem::path& repo, const std::string& what) {
  EXPECT_EQ(integrityOf(repo), "ok") << what;
  const TempDir out;
  for (const std::string& algo : chunkSearches()) {
    const auto r = solveWith(algo, repo, out.path() / (algo + ".json"));
    EXPECT_EQ(r.exitCode, 0) << what << ", " << algo << ": " << r.err;
  }
}

}  // namespace sbcorla::test
