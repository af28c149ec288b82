#pragma once
/// @file json_text.hpp
/// @brief JSON text as every reader of sbcorla takes it (solution files, chunk exchanges,
/// online events, the server's bodies): UTF-8, nested at most kMaxJsonDepth levels (checked
/// before the parser, whose structures recurse), well-formed; each fault an InputError that
/// names the source and the line.

#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sbcorla {

/// @brief The deepest nesting of arrays and objects any JSON reader takes.
inline constexpr int kMaxJsonDepth = 256;

/// @brief The offset of the first byte of `text` that is not part of well-formed UTF-8
/// (overlong forms and surrogates included), or std::string_view::npos.
std::size_t invalidUtf8At(std::string_view text);

/// @brief The 1-based line of byte `offset` of `text`.
int lineOfOffset(std::string_view text, std::size_t offset);

/// @brief The offset where nesting passes kMaxJsonDepth (outside strings), or npos.
std::size_t tooDeepAt(std::string_view text);

/// @brief A key that an object of well-formed JSON `text` holds twice: the offset of its
/// second occurrence and the key (escapes decoded), or npos. JSON leaves the meaning of a
/// repeated key open and the parser keeps the last; sbcorla refuses it.
struct DuplicateKey {
  std::size_t offset = std::string_view::npos;
  std::string key;
};
DuplicateKey duplicateKeyIn(std::string_view text);

/// @brief Parses `text`; InputError(source, line, 0, "not valid JSON: ...") for text that
/// is not UTF-8, nests too deep, is not JSON, or repeats a key in an object.
nlohmann::json parseJsonText(std::string_view text, const std::string& source);

}  // namespace sbcorla
