#include "yaml_json.hpp"

namespace sbcorla::detail {

nlohmann::json scalarJson(const YamlFields& y, const YAML::Node& node, const std::string& what) {
  const std::string s = y.scalar(node, what);
  if (s.empty()) y.fail(node, what + " must not be empty");
  if (node.Tag() == "!") return s;  // quoted: a string, as "2" is in JSON
  const bool integral = s.find_first_not_of("+-0123456789") == std::string::npos;
  try {
    if (integral) return node.as<long long>();
  } catch (const YAML::Exception&) {
  }
  try {
    if (s.find_first_of("0123456789") != std::string::npos) return node.as<double>();
  } catch (const YAML::Exception&) {
  }
  if (s == "true") return true;
  if (s == "false") return false;
  return s;
}

}  // namespace sbcorla::detail
