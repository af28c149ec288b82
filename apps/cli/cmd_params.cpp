// sbcorla params: every solver's parameters (key, type, range, default, meaning), from the
// parameter tables that also read them (`solve --set`, study files) and check them.

#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "sbcorla/online/online_session.hpp"
#include "sbcorla/portfolio/registry.hpp"

namespace sbcorla::cli {

namespace {

constexpr const char* kMarkdownHeader =
    "# Parameters of every solver\n"
    "\n"
    "Generated from the parameter tables (`include/sbcorla/util/param_table.hpp`) by\n"
    "`sbcorla params --markdown`; the tables also read the parameters (`sbcorla solve --set\n"
    "KEY=VALUE`, the `params` of a study file) and check them, so this page, the command line\n"
    "and the validation cannot disagree. A test fails when this page is out of date.\n"
    "\n"
    "Types: an *integer* or *number* must lie in its range (\"any\": any value of the type; counts\n"
    "are never negative); a *boolean* is true/false or 1/0; a *list of names* is written\n"
    "`a,b,c` after `--set`. EL's parameters also have the one-letter tags of the\n"
    "dissertation's Table A.3 (`sbcorla learn --help`).\n"
    "\n";

struct ParamsOptions {
  std::string algo;
  bool markdown = false;
};

int runParams(const ParamsOptions& o) {
  const std::string onlineSummary =
      "The online session (`sbcorla online`, its flags), with accommodation's parameters; `--algo` and `--set` "
      "give the improving solver's";
  if (o.markdown) {
    fmt::print("{}{}{}", kMarkdownHeader, parametersMarkdown(),
               parameterSectionMarkdown("online", onlineSummary, onlineParamTable().info()));
    return kOk;
  }
  if (o.algo == "online") {
    fmt::print("online: {}\n", onlineSummary);
    for (const ParamInfo& p : onlineParamTable().info())
      fmt::print("  {:<26} {}{}, default {}: {}\n", p.key, p.type, p.range.empty() ? "" : " " + p.range, p.defaultValue,
                 p.help);
    return kOk;
  }
  bool found = false;
  for (const SolverEntry& e : solverRegistry()) {
    if (!o.algo.empty() && e.name != o.algo) continue;
    found = true;
    fmt::print("{}: {}\n", e.name, e.summary);
    for (const ParamInfo& p : e.parameters)
      fmt::print("  {:<26} {}{}, default {}: {}\n", p.key, p.type, p.range.empty() ? "" : " " + p.range, p.defaultValue,
                 p.help);
  }
  if (!found) {
    fmt::print(stderr, "error: --algo must be one of {}, got '{}'\n", solverNames(), o.algo);
    return kBadInput;
  }
  return kOk;
}

}  // namespace

Command addParamsCommand(CLI::App& root) {
  auto o = std::make_shared<ParamsOptions>();
  CLI::App* app = root.add_subcommand(
      "params", "List every solver's parameters: key, type, range, default, meaning (what `solve --set` takes).");
  app->add_option("--algo", o->algo, "Only this algorithm's parameters");
  app->add_flag("--markdown", o->markdown, "As Markdown: the page docs/parameters.md");
  return {app, [o] { return runParams(*o); }};
}

}  // namespace sbcorla::cli
