// The web page and its assets, and what describes the server: health, the solvers, the
// applications.

#include <algorithm>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "http_json.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/util/memory.hpp"
#include "server_state.hpp"

namespace sbcorla::server {

namespace {

/// The Content-Type of an asset. Scripts and JSON are given types cpp-httplib leaves
/// uncompressed (kJsonType says why); the small text files may be compressed.
std::string_view contentType(const std::string& file) {
  const auto ends = [&](std::string_view s) { return file.ends_with(s); };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js") || ends(".mjs")) return "application/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  if (ends(".json") || ends(".map")) return kJsonType;
  return "application/octet-stream";
}

bool readFile(const std::filesystem::path& path, std::string& out) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

/// A file name of the assets folder: letters, digits, '.', '-', '_', not starting with '.'.
bool plainName(const std::string& name) {
  return !name.empty() && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
  });
}

constexpr std::string_view kNoPage =
    "<!doctype html><title>sbcorla serve</title><h1>sbcorla serve</h1>"
    "<p>The web page is not built: run <code>scripts/setup.sh</code> (it installs the page's npm packages and "
    "bundles it), or start the server with <code>--web-root DIR</code>. The API is at <code>/api/</code> "
    "(docs/openapi.yaml).</p>";

nlohmann::json capabilitiesJson(const SolverCapabilities& c) {
  return {{"seeded", c.seeded},
          {"startable", c.startable},
          {"proves_bounds", c.provesBounds},
          {"portfolio_member", c.portfolioMember},
          {"portfolio", c.portfolio},
          {"reports_generations", c.reportsGenerations},
          {"records_chunk_use", c.recordsChunkUse},
          {"reads_chunks", c.readsChunks}};
}

std::string_view storeUseName(StoreUse use) {
  switch (use) {
    case StoreUse::None: return "none";
    case StoreUse::Reads: return "reads";
    case StoreUse::Requires: return "requires";
  }
  return "?";
}

}  // namespace

void addPageRoutes(ServerState& s) {
  s.add("GET", "/", [&s](const httplib::Request&, httplib::Response& res) {
    std::string page;
    if (s.options.webRoot.empty() || !readFile(s.options.webRoot / "index.html", page)) page = kNoPage;
    res.set_content(page, "text/html; charset=utf-8");
  });
  s.add("GET", "/assets/{file}", [&s](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1];
    std::string content;
    if (!plainName(name) || s.options.webRoot.empty() || !readFile(s.options.webRoot / "assets" / name, content))
      throw HttpError(404, fmt::format("no asset '{}'", name), "file");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(content, std::string(contentType(name)));
  });
  s.add("GET", "/api/health", [&s](const httplib::Request&, httplib::Response& res) {
    const JobBoard::Counts c = s.jobs.counts();
    replyJson(res, {{"status", s.stopping ? "stopping" : "ok"},
                    {"version", SBCORLA_SERVER_VERSION},
                    {"jobs", {{"queued", c.queued}, {"running", c.running}, {"ended", c.ended}, {"limit", c.limit}}},
                    {"sessions", s.sessions.count()},
                    {"streams", s.streams.load()},
                    {"memory",
                     {{"resident_mb", static_cast<double>(residentMemoryBytes()) / 1048576.0},
                      {"heap_in_use_mb", static_cast<double>(heapInUseBytes()) / 1048576.0}}}});
  });
  s.add("GET", "/api/solvers", [](const httplib::Request&, httplib::Response& res) {
    nlohmann::json all = nlohmann::json::array();
    for (const SolverEntry& e : solverRegistry()) {
      nlohmann::json params = nlohmann::json::array();
      for (const ParamInfo& p : e.parameters)
        params.push_back(
            {{"key", p.key}, {"type", p.type}, {"range", p.range}, {"default", p.defaultValue}, {"help", p.help}});
      all.push_back({{"name", e.name},
                     {"summary", e.summary},
                     {"store", std::string(storeUseName(e.store))},
                     {"capabilities", capabilitiesJson(e.can)},
                     {"parameters", std::move(params)}});
    }
    replyJson(res, all);
  });
  s.add("GET", "/api/applications", [](const httplib::Request&, httplib::Response& res) {
    nlohmann::json all = nlohmann::json::array();
    for (const ApplicationInfo& a : applications()) {
      // generateApplication's smallest sizes (application.hpp)
      const int least = a.app == Application::A ? 1 : a.app == Application::D ? 3 : 2;
      all.push_back({{"key", a.letter}, {"name", a.name}, {"description", a.summary}, {"min_robots", least}});
    }
    replyJson(res, all);
  });
}

}  // namespace sbcorla::server
