// sbcorla: plan how a team of heterogeneous robots shares sensing and computation.

#include <cstdio>
#include <exception>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "sbcorla/io/input_error.hpp"

int main(int argc, char** argv) {
  using namespace sbcorla::cli;
  CLI::App app{"sbcorla: schema-based coalition planning for heterogeneous robot teams (SB-CoRLA)."};
  app.footer(
      "Exit status: 0 success (check: valid), 1 check: invalid solution, 2 bad input file or "
      "command line, 3 input a solver cannot take, 4 other failure.\n"
      "Run 'sbcorla COMMAND --help' for the options of a command.");
  app.require_subcommand(1);
  std::vector<Command> commands{addGenerateCommand(app),   addCheckCommand(app), addPotentialCommand(app),
                                addSolveCommand(app),      addLearnCommand(app), addChunksCommand(app),
                                addExperimentCommand(app), addParamsCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kBadInput;
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const sbcorla::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kFailure;
  }
  return kFailure;
}
