#include "yaml_fields.hpp"

#include <cmath>
#include <unordered_set>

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
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    fail(e.mark, "YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1) fail(YAML::Mark::null_mark(), "holds " + std::to_string(docs.size()) + " YAML documents; expected one");
  if (docs.empty() || docs.front().IsNull()) fail(YAML::Mark::null_mark(), "file is empty");
  return docs.front();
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
    const std::string& key = it->first.Scalar();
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

double YamlFields::number(const YAML::Node& node, std::string_view what) const {
  if (!node.IsScalar()) fail(node, std::string(what) + " must be a number, got " + shown(node));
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
