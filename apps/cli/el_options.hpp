#pragma once
// EL's command-line options (Table A.3): one-letter tags and long names, shared by
// `solve --algo el` and `learn`.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/model/team.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla::cli {

struct ElOptions {
  ElParams params;
  bool needSumSchema = false;              // -f: print the number of schema instances and exit
  std::optional<int> maxSubteam, maxHelp;  // -a, -b: override the team's limits (every solver)
  std::vector<CLI::Option*> elOnly;        // options that only EL reads
};

/// Adds -p -g -j -k -o -r -m -v -w -c -x -q -u -d -y -t -e -a -b -f and
/// --delete-alternate-ways, --threads. Seeds are the command's own --seed.
void addElOptions(CLI::App* app, ElOptions& o);

/// EL warnings to stderr always; per-generation progress lines when `showProgress`.
/// Does nothing for other solvers.
void attachElReporting(Solver& solver, const Team& team, bool showProgress);

/// The first EL-only option given on the command line, or nullptr.
CLI::Option* firstElOptionGiven(const ElOptions& o);

}  // namespace sbcorla::cli
