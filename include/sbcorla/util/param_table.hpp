#pragma once
/// @file param_table.hpp
/// @brief One table per parameter struct: each parameter's key, the field it sets, its
/// type, range, default and meaning. The table reads the struct from JSON (unknown keys,
/// wrong types and values out of range rejected with the parameter named), writes it
/// back, checks a struct built in code, parses `KEY=VALUE` text and documents itself, so
/// that the registry, validation, `--set`, `--help` and the docs all come from one place.

#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

/// @brief The accessor of a field of a parameter struct, for ParamTable::add and friends:
/// `SBCORLA_FIELD(limits.perDemand)` reads and writes `p.limits.perDemand` of any `p`.
#define SBCORLA_FIELD(member) \
  [](auto& p_) -> auto& { return p_.member; }  // NOLINT(bugprone-macro-parentheses)

namespace sbcorla {

/// @brief How a parameter's command-line flag sets it.
enum class FlagKind : unsigned char {
  Value,     ///< the flag takes the value (`-p 500`)
  SetsTrue,  ///< a boolean set to true by the flag alone (`--delete-alternate-ways`)
  SetsFalse  ///< a boolean set to false by the flag alone (`--keep-going` for stop_when_complete)
};

/// @brief What the documentation says of one parameter.
struct ParamInfo {
  std::string key;           ///< JSON key and `--set` name
  std::string type;          ///< "integer", "number", "boolean", "text" or "list of names"
  std::string range;         ///< e.g. "[0, 1]", ">= 1", "" when any value of the type is fine
  std::string defaultValue;  ///< as JSON
  std::string help;
  /// The command-line option of its own that sets it, in CLI11's form ("-p,--population");
  /// empty: only `--set KEY=VALUE` sets it.
  std::string flag;
  FlagKind flagKind = FlagKind::Value;
  std::string flagHelp;  ///< the flag's help text (empty: `help`)
};

/// @brief A number as written in messages and docs: the shortest text that reads back
/// the same (1.3, 0, 1e-07, nan).
template <class T>
std::string numberText(T v) {
  if constexpr (std::is_floating_point_v<T>)
    if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

/// @brief The range of a numeric parameter: bounds (inclusive or not) or none.
template <class T>
struct Range {
  std::optional<T> low, high;
  bool lowOpen = false, highOpen = false;

  [[nodiscard]] bool contains(T v) const {
    if constexpr (std::is_floating_point_v<T>)
      if (!std::isfinite(v)) return false;
    if (low && (lowOpen ? !(v > *low) : !(v >= *low))) return false;
    if (high && (highOpen ? !(v < *high) : !(v <= *high))) return false;
    return true;
  }
  /// "[0, 1]", "(0, 1]", ">= 1", "> 0", "<= 5", or "" for none.
  [[nodiscard]] std::string text() const {
    const auto num = [](T v) { return numberText(v); };
    if (low && high) return std::string(lowOpen ? "(" : "[") + num(*low) + ", " + num(*high) + (highOpen ? ")" : "]");
    if (low) return std::string(lowOpen ? "> " : ">= ") + num(*low);
    if (high) return std::string(highOpen ? "< " : "<= ") + num(*high);
    return "";
  }
};

/// @brief Common ranges.
template <class T>
Range<T> atLeast(T low) {
  return {low, std::nullopt};
}
template <class T>
Range<T> above(T low) {
  return {low, std::nullopt, true};
}
template <class T>
Range<T> between(T low, T high, bool lowOpen = false, bool highOpen = false) {
  return {low, high, lowOpen, highOpen};
}
template <class T>
Range<T> anyValue() {
  return {};
}

/// @brief The parameters of one struct `P`, in the order they are documented.
template <class P>
class ParamTable {
 public:
  /// @brief `owner` prefixes the messages of unknown keys ("ra: unknown parameter 'x'").
  explicit ParamTable(std::string owner) : owner_(std::move(owner)) {}

  /// @brief A numeric field. `label` names it in range messages ("mutation rate (-m) must
  /// be in [0, 1], got 1.3"); empty: the key.
  template <class T, class Access>
  requires std::is_arithmetic_v<T> &&
      (!std::is_same_v<T, bool>)ParamTable& add(std::string key, Access access, Range<T> range, std::string help,
                                                std::string label = {}) {
    Entry e;
    e.label = label.empty() ? key : std::move(label);
    e.info = {key,
              std::is_integral_v<T> ? "integer" : "number",
              range.text(),
              numberText(access(defaults_)),
              std::move(help),
              {},
              FlagKind::Value,
              {}};
    const std::string l = e.label, k = key;
    e.check = [=](const P& p) {
      const T v = access(p);
      if (!range.contains(v)) throw std::invalid_argument(rangeMessage(l, range, v));
    };
    e.read = [=, owner = owner_](P& p, const nlohmann::json& j) { access(p) = readNumber<T>(owner, k, j); };
    e.write = [=](const P& p) { return nlohmann::json(access(p)); };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// @brief An optional integer field (unset: a default decided elsewhere, e.g. the team's).
  template <class Access>
  ParamTable& addOptional(std::string key, Access access, Range<int> range, std::string help, std::string label = {}) {
    Entry e;
    e.label = label.empty() ? key : std::move(label);
    e.info = {key, "integer", range.text(), "unset", std::move(help), {}, FlagKind::Value, {}};
    const std::string l = e.label, k = key;
    e.check = [=](const P& p) {
      const std::optional<int>& v = access(p);
      if (v && !range.contains(*v)) throw std::invalid_argument(rangeMessage(l, range, *v));
    };
    e.read = [=, owner = owner_](P& p, const nlohmann::json& j) { access(p) = readNumber<int>(owner, k, j); };
    e.write = [=](const P& p) {
      const std::optional<int>& v = access(p);
      return v ? nlohmann::json(*v) : nlohmann::json();
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// @brief A boolean field (JSON true/false, or 1/0).
  template <class Access>
  ParamTable& addFlag(std::string key, Access access, std::string help) {
    Entry e;
    e.label = key;
    e.info = {key, "boolean",       "", nlohmann::json(static_cast<bool>(access(defaults_))).dump(), std::move(help),
              {},  FlagKind::Value, {}};
    const std::string k = key;
    e.read = [=, owner = owner_](P& p, const nlohmann::json& j) {
      if (j.is_boolean())
        access(p) = j.get<bool>();
      else if (j.is_number_integer() && (j.get<std::int64_t>() == 0 || j.get<std::int64_t>() == 1))
        access(p) = j.get<std::int64_t>() == 1;
      else
        throw std::invalid_argument(owner + ": " + k + " must be true/false or 1/0, got " + j.dump());
    };
    e.write = [=](const P& p) { return nlohmann::json(static_cast<bool>(access(p))); };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// @brief A text field (a file name, ...).
  template <class Access>
  ParamTable& addText(std::string key, Access access, std::string help) {
    Entry e;
    e.label = key;
    e.info = {key, "text", "", nlohmann::json(access(defaults_)).dump(), std::move(help), {}, FlagKind::Value, {}};
    const std::string k = key;
    e.read = [=, owner = owner_](P& p, const nlohmann::json& j) {
      if (!j.is_string()) throw std::invalid_argument(owner + ": " + k + " must be a string, got " + j.dump());
      access(p) = j.get<std::string>();
    };
    e.write = [=](const P& p) { return nlohmann::json(access(p)); };
    e.fromText = [](std::string_view text) { return nlohmann::json(std::string(text)); };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// @brief A list of names (`--set members=ca,ra` in text).
  template <class Access>
  ParamTable& addNames(std::string key, Access access, std::string help) {
    Entry e;
    e.label = key;
    e.info = {key, "list of names", "", nlohmann::json(access(defaults_)).dump(), std::move(help),
              {},  FlagKind::Value, {}};
    const std::string k = key;
    e.read = [=, owner = owner_](P& p, const nlohmann::json& j) {
      if (!j.is_array()) throw std::invalid_argument(owner + ": " + k + " must be a list of names, got " + j.dump());
      std::vector<std::string> names;
      for (const auto& n : j) {
        if (!n.is_string()) throw std::invalid_argument(owner + ": " + k + " must be names, got " + n.dump());
        names.push_back(n.get<std::string>());
      }
      access(p) = std::move(names);
    };
    e.write = [=](const P& p) { return nlohmann::json(access(p)); };
    e.fromText = [](std::string_view text) {
      nlohmann::json list = nlohmann::json::array();
      std::string name;
      for (char c : std::string(text) + ",")
        if (c == ',') {
          if (!name.empty()) list.push_back(name);
          name.clear();
        } else if (c != ' ') {
          name += c;
        }
      return list;
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  /// @brief Every parameter of `inner`, a table of the struct that `access(p)` returns
  /// within P (its keys, ranges, rules), as parameters of P.
  template <class Q, class Access>
  ParamTable& embed(const ParamTable<Q>& inner, Access access) {
    for (const auto& ie : inner.entries_) {
      Entry e;
      e.info = ie.info;
      e.label = ie.label;
      if (ie.check) e.check = [f = ie.check, access](const P& p) { f(access(p)); };
      e.read = [f = ie.read, access](P& p, const nlohmann::json& j) { f(access(p), j); };
      e.write = [f = ie.write, access](const P& p) { return f(access(p)); };
      e.fromText = ie.fromText;
      entries_.push_back(std::move(e));
    }
    for (const auto& r : inner.rules_) rules_.push_back([r, access](const P& p) { r(access(p)); });
    return *this;
  }

  /// @brief Gives the parameter added last a command-line option of its own (`names` in
  /// CLI11's form, "-p,--population"), which the command generates from the table.
  ParamTable& flag(std::string names, FlagKind kind = FlagKind::Value, std::string help = {}) {
    if (entries_.empty()) throw std::logic_error(owner_ + ": flag() before any parameter");
    ParamInfo& info = entries_.back().info;
    if ((kind != FlagKind::Value) && info.type != "boolean")
      throw std::logic_error(owner_ + ": " + info.key + ": only a boolean can be set by a flag alone");
    info.flag = std::move(names);
    info.flagKind = kind;
    info.flagHelp = std::move(help);
    return *this;
  }

  /// @brief A check across fields (or of a field no entry exposes), run by `check`.
  ParamTable& rule(std::function<void(const P&)> f) {
    rules_.push_back(std::move(f));
    return *this;
  }

  /// @brief Throws std::invalid_argument for the first field out of range or broken rule.
  void check(const P& p) const {
    for (const Entry& e : entries_)
      if (e.check) e.check(p);
    for (const auto& r : rules_) r(p);
  }

  /// @brief `base` with the keys of `j` (a JSON object) read into it, checked.
  [[nodiscard]] P fromJson(const nlohmann::json& j, P base) const {
    if (!j.is_object()) throw std::invalid_argument(owner_ + ": parameters must be a JSON object");
    for (const auto& item : j.items()) find(item.key()).read(base, item.value());
    check(base);
    return base;
  }
  [[nodiscard]] P fromJson(const nlohmann::json& j) const { return fromJson(j, defaults_); }

  /// @brief Every parameter under its key (unset optional ones left out).
  [[nodiscard]] nlohmann::json toJson(const P& p) const {
    nlohmann::json j = nlohmann::json::object();
    for (const Entry& e : entries_)
      if (nlohmann::json v = e.write(p); !v.is_null()) j[e.info.key] = std::move(v);
    return j;
  }

  /// @brief The JSON value of `KEY=VALUE` text for `key` (a number, true/false, a name,
  /// or a comma-separated list, as the parameter's type wants).
  [[nodiscard]] nlohmann::json valueFromText(const std::string& key, std::string_view text) const {
    const Entry& e = find(key);
    if (e.fromText) return e.fromText(text);
    const nlohmann::json v = nlohmann::json::parse(text, nullptr, false);
    return v.is_discarded() ? nlohmann::json(std::string(text)) : v;
  }

  [[nodiscard]] bool has(std::string_view key) const {
    for (const Entry& e : entries_)
      if (e.info.key == key) return true;
    return false;
  }
  [[nodiscard]] std::vector<ParamInfo> info() const {
    std::vector<ParamInfo> out;
    for (const Entry& e : entries_) out.push_back(e.info);
    return out;
  }
  [[nodiscard]] std::vector<std::string_view> keys() const {
    std::vector<std::string_view> out;
    for (const Entry& e : entries_) out.push_back(e.info.key);
    return out;
  }
  [[nodiscard]] const P& defaults() const { return defaults_; }

 private:
  template <class>
  friend class ParamTable;

  struct Entry {
    ParamInfo info;
    std::string label;
    std::function<void(const P&)> check;
    std::function<void(P&, const nlohmann::json&)> read;
    std::function<nlohmann::json(const P&)> write;
    std::function<nlohmann::json(std::string_view)> fromText;
  };

  const Entry& find(const std::string& key) const {
    for (const Entry& e : entries_)
      if (e.info.key == key) return e;
    std::string known;
    for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.info.key;
    throw std::invalid_argument(owner_ + ": unknown parameter '" + key + "' (it has: " + known + ")");
  }

  template <class T>
  static std::string rangeMessage(const std::string& label, const Range<T>& range, T value) {
    std::string text = range.text();
    if (!text.empty() && (text[0] == '[' || text[0] == '(')) text = "in " + text;
    if (text.empty()) text = "finite";
    return label + " must be " + text + ", got " + numberText(value);
  }

  template <class T>
  static T readNumber(const std::string& owner, const std::string& key, const nlohmann::json& j) {
    if constexpr (std::is_integral_v<T>) {
      if (!j.is_number_integer())
        throw std::invalid_argument(owner + ": " + key + " must be an integer, got " + j.dump());
      if (j.is_number_unsigned()) {
        const auto v = j.get<std::uint64_t>();
        if (v > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
          throw std::invalid_argument(owner + ": " + key + " is too large, got " + j.dump());
        return static_cast<T>(v);
      }
      const auto v = j.get<std::int64_t>();
      if (std::is_unsigned_v<T> && v < 0)
        throw std::invalid_argument(owner + ": " + key + " must be a non-negative integer, got " + j.dump());
      if (!std::is_unsigned_v<T> && (v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
                                     v > static_cast<std::int64_t>(std::numeric_limits<T>::max())))
        throw std::invalid_argument(owner + ": " + key + " is out of range, got " + j.dump());
      return static_cast<T>(v);
    } else {
      if (!j.is_number()) throw std::invalid_argument(owner + ": " + key + " must be a number, got " + j.dump());
      return j.get<T>();
    }
  }

  std::string owner_;
  P defaults_{};
  std::vector<Entry> entries_;
  std::vector<std::function<void(const P&)>> rules_;
};

}  // namespace sbcorla
