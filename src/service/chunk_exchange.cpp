#include "sbcorla/service/chunk_exchange.hpp"

#include <algorithm>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/chunk_text.hpp"
#include "sbcorla/chunks/coalition_text.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/json_text.hpp"

namespace sbcorla::service {

namespace {

/// The execution record of an imported chunk entry's "usage" (absent: none). Only trials and
/// successes are imported: they are evidence, which adds up; an import is one harvest.
ChunkRecord recordFromJson(const nlohmann::json& entry) {
  if (!entry.contains("usage")) return {};
  const auto& u = entry.at("usage");
  ChunkRecord r{u.value("trials", std::int64_t{0}), u.value("successes", std::int64_t{0})};
  if (r.trials < 0 || r.successes < 0 || r.successes > r.trials)
    throw std::invalid_argument("chunk usage: need 0 <= successes <= trials, got " + std::to_string(r.successes) +
                                " of " + std::to_string(r.trials));
  return r;
}

/// Refuses a key of `j` (an object) that is not in `allowed`, naming `where`.
void onlyKeys(const nlohmann::json& j, std::initializer_list<std::string_view> allowed, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + " must be an object, got " + j.dump());
  for (const auto& item : j.items())
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
      throw std::invalid_argument(fmt::format("{}: unknown key '{}'", where, item.key()));
}

/// The keys of a first-level chunk (or, `coalition`, of a coalition template) as
/// chunkExchangeJson writes it, at every level; the counts it writes (`schemas`, `robots`)
/// must agree with it.
void checkKeys(const nlohmann::json& c, const std::string& where, bool coalition) {
  if (coalition)
    onlyKeys(c, {"robot_types", "nodes", "edges", "cost", "schemas", "robots", "fingerprint", "goals"}, where);
  else
    onlyKeys(c, {"output", "robot_types", "nodes", "edges", "cost", "schemas", "robots", "fingerprint", "usage"},
             where);
  if (c.contains("nodes") && c.at("nodes").is_array())
    for (std::size_t i = 0; i < c.at("nodes").size(); ++i)
      onlyKeys(c.at("nodes")[i], {"schema", "robot", "role", "about"}, fmt::format("{} node {}", where, i));
  if (c.contains("edges") && c.at("edges").is_array())
    for (std::size_t i = 0; i < c.at("edges").size(); ++i)
      onlyKeys(c.at("edges")[i], {"from", "to", "info"}, fmt::format("{} edge {}", where, i));
  if (c.contains("goals") && c.at("goals").is_array())
    for (std::size_t i = 0; i < c.at("goals").size(); ++i)
      onlyKeys(c.at("goals")[i], {"node", "robot", "info"}, fmt::format("{} goal {}", where, i));
  if (c.contains("usage"))
    onlyKeys(c.at("usage"), {"harvested", "used", "last_used", "trials", "successes"}, where + " usage");
  for (const char* count : {"schemas", "robots"}) {
    if (!c.contains(count)) continue;
    const char* of = count == std::string_view("schemas") ? "nodes" : "robot_types";
    const auto& v = c.at(count);
    if (!v.is_number_unsigned() || !c.contains(of) || !c.at(of).is_array() || v.get<std::size_t>() != c.at(of).size())
      throw std::invalid_argument(
          fmt::format("{}: '{}' must be the number of its {}, got {}", where, count, of, v.dump()));
  }
}

/// `e`'s message with its subject ("chunk: ...", "coalition goal: ...") replaced by `where`.
std::string located(const std::string& where, const std::invalid_argument& e) {
  const std::string why = e.what();
  const std::size_t colon = why.find(": ");
  return where + ": " + (colon == std::string::npos ? why : why.substr(colon + 2));
}

}  // namespace

nlohmann::ordered_json usageToJson(const ChunkUsage& u) {
  return {{"harvested", u.harvested},
          {"used", u.used},
          {"last_used", u.lastUsed},
          {"trials", u.trials},
          {"successes", u.successes}};
}

std::string chunkExchangeJson(const std::vector<StoredChunk>& chunks,
                              const std::vector<CoalitionTemplate>& coalitions) {
  nlohmann::ordered_json j;
  j["format"] = kChunkExchangeFormat;
  j["chunks"] = nlohmann::ordered_json::array();
  for (const StoredChunk& s : chunks) {
    nlohmann::ordered_json c = chunkToJson(s.chunk);
    c["usage"] = usageToJson(s.usage);
    j["chunks"].push_back(std::move(c));
  }
  // The third level, unfiltered (a template has no single output or receiving type).
  j["coalitions"] = nlohmann::ordered_json::array();
  for (const auto& c : coalitions) j["coalitions"].push_back(coalitionToJson(c));
  return j.dump(1) + "\n";
}

std::string chunkExchangeText(const std::vector<StoredChunk>& chunks,
                              const std::vector<CoalitionTemplate>& coalitions) {
  std::vector<FirstLevelChunk> plain;
  for (const StoredChunk& s : chunks) plain.push_back(s.chunk);
  return "# sbcorla chunks in the text format of the dissertation's Figure 4.2 (extended)\n" + chunksToText(plain) +
         coalitionsToText(coalitions);
}

ChunkExchange parseChunkExchange(const std::string& content, const std::string& source) {
  ChunkExchange out;
  const auto first = content.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && (content[first] == '$' || content[first] == '#')) {
    if (const std::size_t bad = invalidUtf8At(content); bad != std::string::npos)  // names go into JSON
      throw InputError(source, lineOfOffset(content, bad), 0, fmt::format("not UTF-8 text (byte {})", bad + 1));
    out.chunks = chunksFromText(content, source);  // InputError names the line
    out.coalitions = coalitionsFromText(content, source);
    return out;
  }
  const nlohmann::json j = parseJsonText(content, source);  // InputError names the line
  try {
    if (!j.is_object() || j.value("format", "") != kChunkExchangeFormat)
      throw InputError(source, 0, 0, std::string("format must be '") + kChunkExchangeFormat + "'");
    onlyKeys(j, {"format", "chunks", "coalitions"}, "the document");
    for (const auto& c : j.at("chunks")) {
      checkKeys(c, fmt::format("chunk {}", out.chunks.size()), false);
      try {
        out.chunks.push_back(chunkFromJson(c));
      } catch (const std::invalid_argument& e) {  // which chunk: "chunk 3: ..."
        throw std::invalid_argument(fmt::format("chunk {}{}", out.chunks.size(), std::string(e.what()).substr(5)));
      }
      if (const auto defect = chunkDefect(out.chunks.back()))
        throw std::invalid_argument(fmt::format("chunk {}: {}", out.chunks.size() - 1, *defect));
      const ChunkRecord r = recordFromJson(c);
      if (r.trials > 0) out.records.push_back({out.chunks.back(), r.trials, r.successes});
    }
    // Coalition templates are checked as the chunks are, before anything is stored.
    if (j.contains("coalitions"))
      for (const auto& c : j.at("coalitions")) {
        const std::string where = fmt::format("coalition {}", out.coalitions.size());
        checkKeys(c, where, true);
        try {
          out.coalitions.push_back(coalitionFromJson(c));
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(located(where, e));
        }
        if (const auto defect = coalitionDefect(out.coalitions.back()))
          throw std::invalid_argument(where + ": " + *defect);
      }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, 0, std::string("not valid chunk JSON: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(source, 0, 0, e.what());
  }
  return out;
}

}  // namespace sbcorla::service
