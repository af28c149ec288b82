#include "store_rows.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/coalition_roles.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/json_text.hpp"

namespace sbcorla {

std::optional<FirstLevelChunk> chunkOfRow(std::int64_t id, std::string_view body, SkippedRows* skipped) {
  std::string why;
  try {
    // UTF-8 and depth checked first (a foreign body nested 100,000 deep would crash the parser).
    return chunkFromJson(parseJsonText(body, "body"));
  } catch (const nlohmann::json::exception& e) {
    why = e.what();
  } catch (const std::invalid_argument& e) {
    why = e.what();
  } catch (const InputError& e) {
    why = e.message();
  }
  if (!skipped) throw std::runtime_error("chunk row " + std::to_string(id) + " cannot be read: " + why);
  skipped->push_back({"chunks", id, why});
  return std::nullopt;
}

std::optional<CoalitionTemplate> templateOfRow(std::int64_t id, std::string_view body, SkippedRows* skipped) {
  try {
    return coalitionFromText(body);
  } catch (const std::invalid_argument& e) {
    if (!skipped) throw std::runtime_error("coalition row " + std::to_string(id) + " cannot be read: " + e.what());
    skipped->push_back({"coalitions", id, e.what()});
    return std::nullopt;
  }
}

namespace store_rows {

void checkImport(const std::vector<ChunkWithUsage>& chunks, const std::vector<EvidenceRow>& evidence) {
  for (std::size_t i = 0; i < chunks.size(); ++i)
    if (const std::string why = usageDefect(chunks[i].usage); !why.empty())
      throw std::invalid_argument("chunk " + std::to_string(i) + " usage: " + why);
  for (const EvidenceRow& e : evidence)
    if (e.trials < 0 || e.successes < 0 || e.successes > e.trials)
      throw std::invalid_argument("evidence: need 0 <= successes <= trials, got " + std::to_string(e.successes) +
                                  " of " + std::to_string(e.trials));
}

std::string needsText(const std::vector<std::string>& needs) { return nlohmann::json(needs).dump(); }

std::vector<std::string> needsFromText(const std::string& text) {
  return nlohmann::json::parse(text).get<std::vector<std::string>>();
}

std::vector<std::string> roleSignatures(const FirstLevelChunk& chunk) {
  std::vector<std::string> out;
  for (std::size_t role = 0; role < chunk.robotCount(); ++role)
    out.push_back(needsText(roleNeeds(chunk, static_cast<ChunkRole>(role))));
  return out;
}

std::vector<std::vector<std::string>> distinctSchemaSets(const std::vector<std::vector<std::string>>& robotSchemaSets) {
  std::set<std::vector<std::string>> distinct;
  for (std::vector<std::string> names : robotSchemaSets) {
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    distinct.insert(std::move(names));
  }
  return {distinct.begin(), distinct.end()};
}

bool satisfiable(const std::vector<std::string>& needs, const std::vector<std::vector<std::string>>& robots) {
  return std::any_of(robots.begin(), robots.end(), [&](const std::vector<std::string>& has) {
    return std::includes(has.begin(), has.end(), needs.begin(), needs.end());
  });
}

bool playableBy(const FirstLevelChunk& chunk, const std::vector<std::vector<std::string>>& robots) {
  for (std::size_t role = 0; role < chunk.robotCount(); ++role)
    if (!satisfiable(roleNeeds(chunk, static_cast<ChunkRole>(role)), robots)) return false;
  return true;
}

std::string outputsText(const CoalitionTemplate& c) {
  std::set<std::string> types;
  for (const CoalitionGoal& g : c.goals) types.insert(g.info);
  std::string text;
  for (const auto& t : types) text += (text.empty() ? "" : ",") + t;
  return text;
}

std::string requiredOutputsText(std::vector<std::string> required) {
  std::sort(required.begin(), required.end());
  std::string text;
  for (const auto& t : required) text += (text.empty() ? "" : ",") + t;
  return text;
}

std::string shapeText(const CoalitionTemplate& c) {
  const std::string roles = coalitionRolesText(c);
  std::vector<std::string> parts;
  for (std::size_t at = 0; at <= roles.size();) {
    const std::size_t end = std::min(roles.find(';', at), roles.size());
    parts.push_back(roles.substr(at, end - at));
    at = end + 1;
  }
  std::sort(parts.begin(), parts.end());
  std::string text = c.graph.fingerprint;
  for (const auto& p : parts) text += ";" + p;
  return text;
}

namespace {

/// Whether some robot type can play each role of `roles` (rolesText), served or not.
bool everyRolePlayable(const CoalitionFilter& filter, std::string_view roles) {
  for (std::size_t at = 0; at <= roles.size();) {
    const std::size_t end = std::min(roles.find(';', at), roles.size());
    const std::size_t from = at < roles.size() && roles[at] == '*' ? at + 1 : at;
    if (!filter.playable(roles.substr(from, end - from))) return false;
    at = end + 1;
  }
  return true;
}

/// The distinct schema names of a roles text (coalitionRolesText), sorted, joined by ',': the
/// template's schema set (every node is on some role).
std::string schemasOfRoles(std::string_view roles) {
  std::set<std::string_view> names;
  for (std::size_t at = 0; at <= roles.size();) {
    const std::size_t end = std::min(roles.find_first_of(",;", at), roles.size());
    std::string_view name = roles.substr(at, end - at);
    if (!name.empty() && name.front() == '*') name.remove_prefix(1);
    if (!name.empty()) names.insert(name);
    at = end + 1;
  }
  std::string text;
  for (const std::string_view name : names) (text += text.empty() ? "" : ",") += name;
  return text;
}

}  // namespace

bool servingAccepts(const CoalitionFilter& filter, std::string_view roles, bool whole, std::string_view fingerprint) {
  // Playability first: it is cached per role's needs, while a definitions check hashes the
  // texts of a schema set, and sets are often all distinct (C-100: 577 of 577).
  return whole && everyRolePlayable(filter, roles) &&
         (!filter.definitionsOk || filter.definitionsOk(schemasOfRoles(roles), std::string(fingerprint)));
}

}  // namespace store_rows
}  // namespace sbcorla
