#pragma once
// The subcommands of the sbcorla tool. Each adds itself to the root app and returns the
// function that runs it once the command line is parsed.

#include <functional>

#include <CLI/CLI.hpp>

namespace sbcorla::cli {

/// Exit statuses shared by all commands (documented in --help).
enum Exit : int { kOk = 0, kInvalid = 1, kBadInput = 2, kSolverInput = 3, kFailure = 4 };

struct Command {
  CLI::App* app;
  std::function<int()> run;
  /// Whether it shares its work among the ranks of an mpirun; the others refuse to be run
  /// under one, where each rank would do the whole work.
  bool usesRanks = false;
};

Command addCheckCommand(CLI::App& root);
Command addGenerateCommand(CLI::App& root);
Command addPotentialCommand(CLI::App& root);
Command addSolveCommand(CLI::App& root);
Command addChunksCommand(CLI::App& root);
Command addLearnCommand(CLI::App& root);
Command addExperimentCommand(CLI::App& root);
Command addParamsCommand(CLI::App& root);
Command addOnlineCommand(CLI::App& root);
Command addSimulateCommand(CLI::App& root);
Command addServeCommand(CLI::App& root);
Command addTuneCommand(CLI::App& root);

/// The whole command: parses `argv`, runs the subcommand and returns the exit status. It
/// never calls exit(), so that the fuzz target can run it again and again.
int runCli(int argc, char** argv);

}  // namespace sbcorla::cli
