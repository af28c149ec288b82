#include "sbcorla/service/chunk_exchange.hpp"

#include <algorithm>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>

#include <fmt/format.h>

#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/chunk_text.hpp"
#include "sbcorla/chunks/coalition_text.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/json_text.hpp"

namespace sbcorla::service {

namespace {

/// Refuses a key of `j` (an object) that is not in `allowed`, naming `where`.
void onlyKeys(const nlohmann::json& j, std::initializer_list<std::string_view> allowed, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + " must be an object, got " + j.dump());
  for (const auto& item : j.items())
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
      throw std::invalid_argument(fmt::format("{}: unknown key '{}'", where, item.key()));
}

/// The figures of an imported chunk entry's "usage" (no usage, or no harvest figure: one
/// harvest; another figure left out: 0). Version 1 imports only the trials and successes.
ChunkUsage usageFromJson(const nlohmann::json& entry, std::size_t index, int version) {
  if (!entry.contains("usage")) return {1, 0, 0, 0, 0};
  const auto& u = entry.at("usage");
  ChunkUsage out{1, 0, 0, u.value("trials", std::int64_t{0}), u.value("successes", std::int64_t{0})};
  if (version >= 2) {
    out.harvested = u.value("harvested", std::int64_t{1});
    out.used = u.value("used", std::int64_t{0});
    out.lastUsed = u.value("last_used", std::int64_t{0});
  }
  if (const std::string why = usageDefect(out); !why.empty())
    throw std::invalid_argument(fmt::format("chunk {} usage: {}", index, why));
  return out;
}

nlohmann::ordered_json evidenceToJson(const EvidenceRow& e) {
  return {{"schema", e.schema},
          {"robot_type", e.robotType},
          {"robot", e.robot},
          {"trials", e.trials},
          {"successes", e.successes}};
}

EvidenceRow evidenceFromJson(const nlohmann::json& j, const std::string& where) {
  onlyKeys(j, {"schema", "robot_type", "robot", "trials", "successes"}, where);
  EvidenceRow e{j.at("schema").get<std::string>(), j.at("robot_type").get<std::string>(),
                j.value("robot", std::string()), j.at("trials").get<std::int64_t>(),
                j.at("successes").get<std::int64_t>()};
  if (e.trials < 0 || e.successes < 0 || e.successes > e.trials)
    throw std::invalid_argument(
        fmt::format("{}: need 0 <= successes <= trials, got {} of {}", where, e.successes, e.trials));
  return e;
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

std::string chunkExchangeJson(const std::vector<StoredChunk>& chunks, const std::vector<CoalitionTemplate>& coalitions,
                              const std::vector<EvidenceRow>& evidence) {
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
  std::vector<EvidenceRow> rows = evidence;  // a store gives them in no set order
  std::sort(rows.begin(), rows.end(), [](const EvidenceRow& a, const EvidenceRow& b) {
    return std::tie(a.schema, a.robotType, a.robot) < std::tie(b.schema, b.robotType, b.robot);
  });
  j["evidence"] = nlohmann::ordered_json::array();
  for (const EvidenceRow& e : rows) j["evidence"].push_back(evidenceToJson(e));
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
    const std::string format = j.is_object() ? j.value("format", "") : "";
    if (format != kChunkExchangeFormat && format != kChunkExchangeFormatV1)
      throw InputError(
          source, 0, 0,
          fmt::format("format must be '{}' (or the older '{}')", kChunkExchangeFormat, kChunkExchangeFormatV1));
    out.version = format == kChunkExchangeFormat ? 2 : 1;
    if (out.version == 2)
      onlyKeys(j, {"format", "chunks", "coalitions", "evidence"}, "the document");
    else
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
      const ChunkUsage u = usageFromJson(c, out.chunks.size() - 1, out.version);
      if (u.trials > 0) out.records.push_back({out.chunks.back(), u.trials, u.successes});
      if (out.version == 2) out.usage.push_back(u);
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
    if (j.contains("evidence"))
      for (const auto& e : j.at("evidence"))
        out.evidence.push_back(evidenceFromJson(e, fmt::format("evidence row {}", out.evidence.size())));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, 0, std::string("not valid chunk JSON: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(source, 0, 0, e.what());
  }
  return out;
}

LearnedResult importChunkExchange(LearnedStore& store, const ChunkExchange& exchange) {
  if (exchange.version < 2) return store.storeLearned(exchange.chunks, exchange.records, exchange.coalitions);
  std::vector<ChunkWithUsage> chunks;
  for (std::size_t i = 0; i < exchange.chunks.size(); ++i) chunks.push_back({exchange.chunks[i], exchange.usage.at(i)});
  return store.importLearned(chunks, exchange.coalitions, exchange.evidence);
}

}  // namespace sbcorla::service
