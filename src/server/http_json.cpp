#include "http_json.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/solution_file.hpp"

namespace sbcorla::server {

HttpError::HttpError(int status, const std::string& message, std::string field, int line)
    : std::runtime_error(message), status_(status), field_(std::move(field)), line_(line) {}

nlohmann::json HttpError::body() const { return errorBody(what(), field_, line_); }

nlohmann::json errorBody(const std::string& message, const std::string& field, int line) {
  nlohmann::json j = {{"error", message}};
  if (!field.empty()) j["field"] = field;
  if (line > 0) j["line"] = line;
  return j;
}

void replyJson(httplib::Response& res, const nlohmann::json& body, int status) {
  res.status = status;
  // Replaced, not thrown: a message may quote a client's bytes that are not UTF-8.
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", kJsonType);
}

namespace {

/// Refuses a text that is not UTF-8 or nests too deep for the parsers.
void checkText(const std::string& text, const std::string& what, const std::string& field = {}) {
  if (const std::size_t bad = invalidUtf8At(text); bad != std::string_view::npos)
    throw HttpError(400, fmt::format("{} is not UTF-8 (byte {})", what, bad + 1), field, lineOfOffset(text, bad));
  if (const std::size_t deep = tooDeepAt(text); deep != std::string_view::npos)
    throw HttpError(400, fmt::format("{} nests deeper than {} levels", what, kMaxJsonDepth), field,
                    lineOfOffset(text, deep));
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)  // the parser would stop there
    throw HttpError(400, fmt::format("{} holds a NUL byte (byte {})", what, nul + 1), field, lineOfOffset(text, nul));
}

nlohmann::json parseJson(const std::string& text, const std::string& what) {
  checkText(text, what);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw HttpError(400, fmt::format("{} is not JSON: {}", what, e.what()), {}, lineOfOffset(text, e.byte - 1));
  }
  if (const DuplicateKey twice = duplicateKeyIn(text); twice.offset != std::string_view::npos)
    throw HttpError(400, fmt::format("{} has the key \"{}\" twice in one object", what, twice.key), {},
                    lineOfOffset(text, twice.offset));
  return j;
}

std::string kindOf(const nlohmann::json& v) { return v.type_name(); }

}  // namespace

JsonBody::JsonBody(const std::string& text)
    : json_(text.find_first_not_of(" \t\r\n") == std::string::npos ? nlohmann::json::object()
                                                                   : parseJson(text, "the body")) {
  if (!json_.is_object()) throw HttpError(400, "the body must be a JSON object, got " + kindOf(json_));
}

JsonBody::JsonBody(nlohmann::json object, std::string prefix) : json_(std::move(object)), prefix_(std::move(prefix)) {
  if (!json_.is_object())
    throw HttpError(400,
                    fmt::format("{} must be an object, got {}", prefix_.empty() ? "the body" : prefix_, kindOf(json_)),
                    prefix_);
}

bool JsonBody::has(const std::string& name) const { return json_.contains(name); }

std::optional<nlohmann::json> JsonBody::value(const std::string& name) {
  taken_.push_back(name);
  if (!json_.contains(name) || json_[name].is_null()) return std::nullopt;
  return json_[name];
}

std::optional<std::string> JsonBody::string(const std::string& name) {
  auto v = value(name);
  if (!v) return std::nullopt;
  if (!v->is_string())
    throw HttpError(400, fmt::format("{} must be a string, got {}", field(name), v->dump()), field(name));
  return v->get<std::string>();
}

std::optional<double> JsonBody::number(const std::string& name, double min, double max) {
  auto v = value(name);
  if (!v) return std::nullopt;
  if (!v->is_number())
    throw HttpError(400, fmt::format("{} must be a number, got {}", field(name), v->dump()), field(name));
  const double x = v->get<double>();
  if (!(std::isfinite(x) && x >= min && x <= max))
    throw HttpError(400, fmt::format("{} must be in [{}, {}], got {}", field(name), min, max, v->dump()), field(name));
  return x;
}

std::optional<long long> JsonBody::integer(const std::string& name, long long min, long long max) {
  auto v = value(name);
  if (!v) return std::nullopt;
  if (!v->is_number_integer())
    throw HttpError(400, fmt::format("{} must be an integer, got {}", field(name), v->dump()), field(name));
  const bool huge = v->is_number_unsigned() && v->get<unsigned long long>() > static_cast<unsigned long long>(max);
  if (huge || v->get<long long>() < min || v->get<long long>() > max)
    throw HttpError(400, fmt::format("{} must be in [{}, {}], got {}", field(name), min, max, v->dump()), field(name));
  return v->get<long long>();
}

std::optional<nlohmann::json> JsonBody::object(const std::string& name) {
  auto v = value(name);
  if (!v) return std::nullopt;
  if (!v->is_object())
    throw HttpError(400, fmt::format("{} must be an object, got {}", field(name), v->dump()), field(name));
  return v;
}

void JsonBody::finish() const {
  for (const auto& item : json_.items())
    if (std::find(taken_.begin(), taken_.end(), item.key()) == taken_.end())
      throw HttpError(400, fmt::format("unknown field '{}'", field(item.key())), field(item.key()));
}

namespace {

HeldProblem addTexts(ProblemStore& store, const std::string& team, const std::optional<std::string>& task,
                     const std::string& teamSource, const std::string& taskSource) {
  checkText(team, teamSource, teamSource);
  if (task) checkText(*task, taskSource, taskSource);
  try {
    return store.add(team, task, teamSource, taskSource);
  } catch (const InputError& e) {
    throw HttpError(400, e.what(), e.file(), e.line());
  }
}

}  // namespace

HeldProblem resolveProblem(ProblemStore& store, const nlohmann::json& value, const std::string& field) {
  if (value.is_string()) {
    if (auto held = store.find(value.get<std::string>())) return *held;
    throw HttpError(
        404, fmt::format("{}: no problem '{}' (post it to /api/problems first)", field, value.get<std::string>()),
        field);
  }
  JsonBody texts(value, field + ".");
  const auto team = texts.string("team");
  const auto task = texts.string("task");
  texts.finish();
  if (!team) throw HttpError(400, fmt::format("{}.team is required (a team file's text)", field), field + ".team");
  return addTexts(store, *team, task, field + ".team", field + ".task");
}

HeldProblem problemFromBody(ProblemStore& store, const std::string& body) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos)
    throw HttpError(400, "the body is empty: give a problem file's YAML or JSON, or {\"team\": TEXT, \"task\": TEXT}");
  checkText(body, "the body");
  const std::size_t first = body.find_first_not_of(" \t\r\n");
  if (body[first] == '{') {
    nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
    if (!j.is_discarded() && j.is_object() && j.contains("team") && j["team"].is_string()) {
      if (const DuplicateKey twice = duplicateKeyIn(body); twice.offset != std::string_view::npos)
        throw HttpError(400, fmt::format("the body has the key \"{}\" twice in one object", twice.key), {},
                        lineOfOffset(body, twice.offset));
      JsonBody texts(std::move(j));
      const auto team = texts.string("team");
      const auto task = texts.string("task");
      texts.finish();
      return addTexts(store, *team, task, "team", "task");
    }
  }
  return addTexts(store, body, std::nullopt, "body", "task");
}

/// The solution document a request gives in `field`: a solution file as a JSON object, or its
/// text (then messages name its lines).
SolutionDocument solutionFromField(const nlohmann::json& value, const std::string& field) {
  if (!value.is_object() && !value.is_string())
    throw HttpError(400, fmt::format("{} must be a solution file (an object, or its text)", field), field);
  const std::string text = value.is_string() ? value.get<std::string>() : value.dump(1);
  try {
    return parseSolutionText(text, field);
  } catch (const InputError& e) {
    throw HttpError(400, e.line() > 0 ? e.what() : e.message(), field, e.line());  // the field already names it
  }
}

CheckedSolution checkedSolutionFrom(ProblemStore& store, const std::string& body) {
  JsonBody fields(body);
  const auto problem = fields.value("problem");
  const auto solution = fields.value("solution");
  fields.finish();
  if (!problem) throw HttpError(400, "problem is required (an id, or {team, task})", "problem");
  if (!solution) throw HttpError(400, "solution is required (a solution file)", "solution");
  CheckedSolution out{resolveProblem(store, *problem, "problem"), solutionFromField(*solution, "solution"), {}};
  out.report = checkSolution(*out.problem.problem, out.document);
  return out;
}

}  // namespace sbcorla::server
