#include "sbcorla/io/json_text.hpp"

#include <string>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>

#include "sbcorla/io/input_error.hpp"

namespace sbcorla {

std::size_t invalidUtf8At(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t more = 0;
    if (c < 0x80)
      more = 0;
    else if (c >= 0xc2 && c <= 0xdf)
      more = 1;
    else if (c >= 0xe0 && c <= 0xef)
      more = 2;
    else if (c >= 0xf0 && c <= 0xf4)
      more = 3;
    else
      return i;
    for (std::size_t k = 1; k <= more; ++k)
      if (i + k >= text.size() || (static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) return i;
    if (more >= 2) {  // overlong forms, surrogates, beyond U+10FFFF
      const auto d = static_cast<unsigned char>(text[i + 1]);
      if ((c == 0xe0 && d < 0xa0) || (c == 0xed && d >= 0xa0) || (c == 0xf0 && d < 0x90) || (c == 0xf4 && d >= 0x90))
        return i;
    }
    i += more + 1;
  }
  return std::string_view::npos;
}

int lineOfOffset(std::string_view text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

std::size_t tooDeepAt(std::string_view text) {
  int depth = 0;
  bool inString = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return std::string_view::npos;
}

namespace {
/// A key token's text with its escapes decoded (as it is, should it not be a JSON string).
std::string decodedKey(std::string_view raw) {
  const nlohmann::json j = nlohmann::json::parse(raw, nullptr, false);
  return j.is_string() ? j.get<std::string>() : std::string(raw);
}
}  // namespace

DuplicateKey duplicateKeyIn(std::string_view text) {
  // The text is well-formed JSON: a string right after '{' or ',' inside an object is a key.
  struct Level {
    bool object = false;
    std::unordered_set<std::string> keys;
  };
  std::vector<Level> stack;
  std::size_t depth = 0;  // levels in use; the stack keeps the sets of closed levels for reuse
  bool expectKey = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      std::size_t end = i + 1;
      bool escapes = false;
      while (end < text.size() && text[end] != '"') {
        if (text[end] == '\\') {
          escapes = true;
          ++end;
        }
        ++end;
      }
      if (expectKey && depth > 0) {
        const std::string_view raw = text.substr(i, end + 1 - i);
        std::string key = escapes ? decodedKey(raw) : std::string(raw.substr(1, raw.size() - 2));
        if (!stack[depth - 1].keys.insert(key).second) return {i, std::move(key)};
        expectKey = false;
      }
      i = end;
    } else if (c == '{' || c == '[') {
      if (stack.size() == depth) stack.emplace_back();
      stack[depth].object = c == '{';
      stack[depth].keys.clear();
      ++depth;
      expectKey = c == '{';
    } else if (c == '}' || c == ']') {
      if (depth > 0) --depth;
      expectKey = false;
    } else if (c == ',') {
      expectKey = depth > 0 && stack[depth - 1].object;
    }
  }
  return {};
}

nlohmann::json parseJsonText(std::string_view text, const std::string& source) {
  if (const std::size_t bad = invalidUtf8At(text); bad != std::string_view::npos)
    throw InputError(source, lineOfOffset(text, bad), 0, fmt::format("not valid JSON: not UTF-8 (byte {})", bad + 1));
  if (const std::size_t deep = tooDeepAt(text); deep != std::string_view::npos)
    throw InputError(source, lineOfOffset(text, deep), 0,
                     fmt::format("not valid JSON: nested deeper than {} levels", kMaxJsonDepth));
  // The parser takes a NUL byte for the end of the input and would ignore what follows.
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw InputError(source, lineOfOffset(text, nul), 0, fmt::format("not valid JSON: a NUL byte (byte {})", nul + 1));
  try {
    nlohmann::json j = nlohmann::json::parse(text);
    if (const DuplicateKey twice = duplicateKeyIn(text); twice.offset != std::string_view::npos)
      throw InputError(source, lineOfOffset(text, twice.offset), 0,
                       fmt::format("not valid JSON: the key \"{}\" appears twice in one object", twice.key));
    return j;
  } catch (const nlohmann::json::parse_error& e) {
    std::string why = e.what();
    if (const auto pos = why.find("parse error"); pos != std::string::npos) why = why.substr(pos);
    throw InputError(source, e.byte > 0 ? lineOfOffset(text, e.byte - 1) : 0, 0, "not valid JSON: " + why);
  } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
    std::string why = e.what();
    if (const auto pos = why.find("] "); pos != std::string::npos) why = why.substr(pos + 2);
    throw InputError(source, 0, 0, "not valid JSON: " + why);
  }
}

}  // namespace sbcorla
