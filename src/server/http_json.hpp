#pragma once
// The server's JSON conventions: errors as {"error", "field"?, "line"?} with a status, request
// bodies read field by field with messages that name the field, and the problem a request
// refers to (an id, or texts given inline).

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "sbcorla/io/json_text.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/server/problem_store.hpp"

namespace sbcorla::server {

/// A request the server refuses: its status and the error object's fields.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, const std::string& message, std::string field = {}, int line = 0);
  [[nodiscard]] int status() const { return status_; }
  [[nodiscard]] nlohmann::json body() const;

 private:
  int status_;
  std::string field_;
  int line_;
};

/// The Content-Type of JSON replies. With its charset it is not one of the types cpp-httplib
/// compresses: Debian's build compresses with Brotli at its slowest setting for any client that
/// accepts it (browsers do), which took 3 s for the page's 2 MB script.
inline constexpr const char* kJsonType = "application/json; charset=utf-8";

/// Writes `body` as the JSON reply with `status`.
void replyJson(httplib::Response& res, const nlohmann::json& body, int status = 200);
/// The JSON error object a status gets when nothing more precise was said.
nlohmann::json errorBody(const std::string& message, const std::string& field = {}, int line = 0);

/// A JSON request body read field by field: every field is taken once, with its kind
/// checked; whatever is left unknown is an error naming it (finish()).
class JsonBody {
 public:
  /// Parses `text`; a malformed body is a 400 naming its line. An empty body is {}.
  explicit JsonBody(const std::string& text);
  explicit JsonBody(nlohmann::json object, std::string prefix = {});

  [[nodiscard]] bool has(const std::string& name) const;
  std::optional<std::string> string(const std::string& name);
  std::optional<double> number(const std::string& name, double min, double max);
  std::optional<long long> integer(const std::string& name, long long min, long long max);
  std::optional<nlohmann::json> object(const std::string& name);
  /// The raw value (any kind).
  std::optional<nlohmann::json> value(const std::string& name);
  /// Refuses the fields no one took.
  void finish() const;

 private:
  [[nodiscard]] std::string field(const std::string& name) const { return prefix_ + name; }
  nlohmann::json json_;
  std::string prefix_;
  std::vector<std::string> taken_;
};

/// The problem a request names in `field`: a held problem's id, or an object
/// {team: TEXT, task?: TEXT} parsed and held. Bad texts are a 400 naming the field and line.
HeldProblem resolveProblem(ProblemStore& store, const nlohmann::json& value, const std::string& field);
/// A problem body (POST /api/problems): a combined file's YAML or JSON, or {team, task} texts.
HeldProblem problemFromBody(ProblemStore& store, const std::string& body);

/// The solution document a request gives in `field`: a solution file as a JSON object, or
/// its text (then messages name its lines). A malformed one is a 400 naming the line.
SolutionDocument solutionFromField(const nlohmann::json& value, const std::string& field);

/// A body `{problem, solution}` (check, harvest): the problem resolved, the solution read and
/// validated against it.
struct CheckedSolution {
  HeldProblem problem;
  SolutionDocument document;
  ValidationReport report;
};
CheckedSolution checkedSolutionFrom(ProblemStore& store, const std::string& body);

}  // namespace sbcorla::server
