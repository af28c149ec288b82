// The sbcorla command: the subcommands, the parse, and the exit status of every failure.

#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "file_plan.hpp"
#include "sbcorla/cluster/mpi_world.hpp"
#include "sbcorla/io/input_error.hpp"

namespace {

/// --version on the command and on every subcommand, below it too.
void addVersionFlags(CLI::App& app) {
  app.set_version_flag("--version", std::string("sbcorla ") + SBCORLA_VERSION, "Print the version and exit");
  for (CLI::App* sub : app.get_subcommands({}))
    if (!sub->get_name().empty()) addVersionFlags(*sub);  // option groups have no name
}

}  // namespace

namespace sbcorla::cli {

int runCli(int argc, char** argv) {
  CLI::App app{"sbcorla: schema-based coalition planning for heterogeneous robot teams (SB-CoRLA)."};
  app.footer(
      "Exit status: 0 success (check: valid), 1 check: invalid solution, 2 bad input file or "
      "command line, 3 input a solver cannot take, 4 other failure.\n"
      "Run 'sbcorla COMMAND --help' for the options of a command.");
  app.require_subcommand(1);
  // Set before the subcommands are added, which inherit them: the parser's errors read like
  // every other ("error: ..."), and options of the root (--max-input-mb) may follow a command.
  app.failure_message([](const CLI::App* /*app*/, const CLI::Error& e) {
    std::string out = std::string("error: ") + e.what() + "\n";
    if (e.get_name() == "RequiredError" || e.get_name() == "ExtrasError" || e.get_name() == "ArgumentMismatch")
      out += "Run with --help for more information.\n";
    return out;
  });
  app.fallthrough();
  addMaxInputOption(app);
  std::vector<Command> commands{addGenerateCommand(app),   addCheckCommand(app),  addPotentialCommand(app),
                                addSolveCommand(app),      addLearnCommand(app),  addChunksCommand(app),
                                addExperimentCommand(app), addParamsCommand(app), addOnlineCommand(app),
                                addSimulateCommand(app),   addServeCommand(app),  addTuneCommand(app)};
  addVersionFlags(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kBadInput;
  }
  try {
    for (const auto& c : commands) {
      if (!c.app->parsed()) continue;
      if (!c.usesRanks && MpiWorld::launchedRanks() > 1) {
        if (MpiWorld::launchedRank() == 0)
          fmt::print(stderr,
                     "error: sbcorla {} does not share its work among MPI ranks: each of the {} would do it "
                     "whole; run it without mpirun (commands that use ranks: experiment, tune, solve --algo el and "
                     "learn with --islands)\n",
                     c.app->get_name(), MpiWorld::launchedRanks());
        return kBadInput;
      }
      return c.run();
    }
  } catch (const sbcorla::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "error: out of memory (set --max-input-mb or --memory-limit lower, or give more memory)\n");
    return kFailure;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kFailure;
  }
  return kFailure;
}

}  // namespace sbcorla::cli
