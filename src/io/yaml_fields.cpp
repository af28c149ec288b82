#include "sbcorla/io/yaml_fields.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include <yaml-cpp/depthguard.h>

#include "sbcorla/io/json_text.hpp"
#include "sbcorla/model/team.hpp"

namespace sbcorla::detail {

namespace {
std::string shown(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  if (node.IsNull()) return "nothing";
  return "an undefined value";
}
}  // namespace

YAML::Node YamlFields::load(const std::string& text) const {
  // yaml-cpp 0.7's LoadAll loops forever, allocating, on some malformed input such as "!a,"
  // (upstream issue jbeder/yaml-cpp#1040, found by our fuzzer), so one document is loaded
  // with Load and further documents are detected here.
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    YAML::Mark at;
    at.line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n'));
    fail(at, "a NUL byte: a YAML file is text, got binary data");
  }
  if (const auto bad = invalidUtf8At(text); bad != std::string::npos) {
    YAML::Mark at;
    at.line = lineOfOffset(text, bad) - 1;
    at.column = static_cast<int>(bad - (text.rfind('\n', bad) == std::string::npos ? 0 : text.rfind('\n', bad) + 1));
    fail(at, "not UTF-8 (byte " + std::to_string(bad + 1) + "): a YAML file is UTF-8 text");
  }
  bool content = false, ended = false;
  std::size_t line = 0;
  for (std::size_t pos = 0; pos <= text.size(); ++line) {
    const auto end = std::min(text.find('\n', pos), text.size());
    const std::string_view l(text.data() + pos, end - pos);
    pos = end + 1;
    const bool marker = l.substr(0, 3) == "---" && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    const bool finish = l.substr(0, 3) == "..." && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    const auto first = l.find_first_not_of(" \t\r");
    const bool blank = first == std::string_view::npos || l[first] == '#' || (first == 0 && l[0] == '%');
    if ((marker && content) || (!blank && !finish && ended && !marker)) {
      YAML::Mark at;
      at.line = static_cast<int>(line);
      fail(at, "a second YAML document starts here; a file holds one document");
    }
    if (finish) ended = content;
    if (!blank && !marker && !finish) content = true;
    if (marker) content = content || l.find_first_not_of(" \t\r", 3) != std::string_view::npos;
    if (end == text.size()) break;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // its message says only "bad file"
    fail(e.mark, "YAML nested too deeply (more than " + std::to_string(e.depth() - 1) + " levels)");
  } catch (const YAML::ParserException& e) {
    fail(e.mark, "YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) fail(YAML::Mark::null_mark(), "file is empty");
  return root;
}

void YamlFields::fail(const YAML::Mark& at, const std::string& message) const {
  throw InputError(source_, at.line >= 0 ? at.line + 1 : 0, at.column >= 0 ? at.column + 1 : 0, message);
}

void YamlFields::fail(const YAML::Node& at, const std::string& message) const {
  fail(at.IsDefined() ? at.Mark() : YAML::Mark::null_mark(), message);
}

void YamlFields::checkOpenMap(const YAML::Node& node, std::string_view what) const {
  if (!node.IsMap()) fail(node, std::string(what) + " must be a map, got " + shown(node));
  std::unordered_set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) fail(it->first, std::string(what) + ": keys must be plain names");
    if (!seen.insert(it->first.Scalar()).second)
      fail(it->first, std::string(what) + ": key '" + it->first.Scalar() + "' appears twice");
  }
}

void YamlFields::checkMap(const YAML::Node& node, std::string_view what,
                          std::initializer_list<std::string_view> allowed) const {
  checkOpenMap(node, what);
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    bool known = false;
    for (auto a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(it->first, std::string(what) + ": unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
}

YAML::Node YamlFields::get(const YAML::Node& map, std::string_view key) {
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.Scalar() == key) return it->second;
  return YAML::Node(YAML::NodeType::Undefined);
}

std::string YamlFields::scalar(const YAML::Node& node, std::string_view what) const {
  if (!node.IsScalar()) fail(node, std::string(what) + " must be a single value, got " + shown(node));
  return node.Scalar();
}

std::string YamlFields::name(const YAML::Node& node, std::string_view what) const {
  if (!node.IsScalar()) fail(node, std::string(what) + " must be a name, got " + shown(node));
  const std::string& s = node.Scalar();
  if (!isValidName(s))
    fail(node, std::string(what) + " '" + s + "' must be non-empty and made of letters, digits, '_', '-', '.'");
  return s;
}

namespace {
/// yaml-cpp tags a quoted scalar "!" (a plain one "?"): "2.0" is a string, as in JSON.
bool quoted(const YAML::Node& node) { return node.Tag() == "!"; }
}  // namespace

double YamlFields::number(const YAML::Node& node, std::string_view what) const {
  if (!node.IsScalar()) fail(node, std::string(what) + " must be a number, got " + shown(node));
  if (quoted(node))
    fail(node, std::string(what) + " must be a number, got the quoted string \"" + node.Scalar() +
                   "\" (write it without quotes)");
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(node, std::string(what) + " must be a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(node, std::string(what) + " must be finite, got '" + node.Scalar() + "'");
  return v;
}

long long YamlFields::integer(const YAML::Node& node, std::string_view what) const {
  if (!node.IsScalar()) fail(node, std::string(what) + " must be an integer, got " + shown(node));
  if (quoted(node))
    fail(node, std::string(what) + " must be an integer, got the quoted string \"" + node.Scalar() +
                   "\" (write it without quotes)");
  try {
    return node.as<long long>();
  } catch (const YAML::Exception&) {
    fail(node, std::string(what) + " must be an integer, got '" + node.Scalar() + "'");
  }
}

std::vector<YAML::Node> YamlFields::sequence(const YAML::Node& node, std::string_view what) const {
  std::vector<YAML::Node> out;
  if (!node.IsDefined() || node.IsNull()) return out;
  if (!node.IsSequence()) fail(node, std::string(what) + " must be a list, got " + shown(node));
  out.reserve(node.size());
  for (const auto& element : node) out.push_back(element);
  return out;
}

}  // namespace sbcorla::detail
