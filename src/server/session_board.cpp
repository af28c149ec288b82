#include "sbcorla/server/session_board.hpp"

#include <algorithm>
#include <atomic>
#include <utility>

#include <fmt/format.h>

#include "sbcorla/online/online_session.hpp"

namespace sbcorla::server {

struct SessionBoard::Session {
  std::string id;
  SessionSpec spec;
  std::shared_ptr<EventLog> log;
  std::mutex mutex;  // one post at a time; guards the fields below
  std::unique_ptr<service::OnlineDriver> driver;
  std::vector<nlohmann::json> lines;  // the event lines posted (the last keptOutputs)
  std::size_t lineCount = 0;
  std::atomic<std::uint64_t> version{0};  // of the last plan written (the improver's too)
  std::atomic<bool> cancel{false};        // cuts the improvement short when the session closes
  bool closed = false;
};

SessionBoard::SessionBoard(std::size_t maxSessions, std::size_t keptOutputs)
    : maxSessions_(maxSessions), keptOutputs_(std::max<std::size_t>(keptOutputs, 1)) {}

SessionBoard::~SessionBoard() { closeAll(); }

nlohmann::json SessionBoard::open(SessionSpec spec) {
  OnlineParams params = onlineParamTable().fromJson(spec.parameters);  // std::invalid_argument
  params.store = spec.store;
  service::OnlineDriverOptions options;
  options.improveSeconds = spec.improveSeconds;
  auto session = std::make_shared<Session>();
  options.cancel = &session->cancel;
  session->log = std::make_shared<EventLog>(keptOutputs_);
  {
    const std::lock_guard lock(mutex_);
    if (sessions_.size() >= maxSessions_)
      throw TooManySessions(
          fmt::format("{} sessions are open, the most the server holds; close one first", sessions_.size()));
    session->id = fmt::format("s{}", next_++);
    sessions_.emplace(session->id, session);  // holds its place while the first plan is made
  }
  session->spec = std::move(spec);
  Session* raw = session.get();
  const auto sink = [raw](const nlohmann::ordered_json& j) {
    const std::string type = j.value("type", "plan");
    if (type == "plan") raw->version = j.value("version", std::uint64_t{0});
    // Replaced, not thrown: an event's text echoed in a message may not be UTF-8.
    raw->log->append(type, j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace));
  };
  try {
    const std::lock_guard lock(session->mutex);
    session->driver = std::make_unique<service::OnlineDriver>(*session->spec.problem, params, options, sink);
  } catch (...) {
    const std::lock_guard lock(mutex_);
    sessions_.erase(session->id);
    throw;
  }
  const std::lock_guard lock(session->mutex);
  return describeSession(*session, true);
}

std::optional<nlohmann::json> SessionBoard::post(const std::string& id, const std::string& body) {
  const auto session = find(id);
  if (!session) return std::nullopt;
  const std::lock_guard lock(session->mutex);
  if (session->closed) throw SessionClosed(fmt::format("session {} is closed", id));
  const std::size_t before = session->log->size();
  std::size_t start = 0;
  while (start <= body.size()) {
    std::size_t end = body.find('\n', start);
    if (end == std::string::npos) end = body.size();
    const std::string line = body.substr(start, end - start);
    start = end + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::size_t number = ++session->lineCount;
    nlohmann::json entry = {{"line", number}, {"text", line}};
    session->lines.push_back(std::move(entry));
    if (session->lines.size() > keptOutputs_) session->lines.erase(session->lines.begin());
    session->driver->submit(line, number, "event");
  }
  nlohmann::json outputs = nlohmann::json::array();
  const EventLog::Slice s = session->log->readFrom(before, std::chrono::milliseconds(0), [] { return true; });
  for (const LoggedEvent& e : s.events) outputs.push_back(nlohmann::json::parse(e.data));
  return nlohmann::json{{"id", id}, {"version", session->version.load()}, {"outputs", std::move(outputs)}};
}

nlohmann::json SessionBoard::describeSession(const Session& s, bool full) {
  nlohmann::json j = {{"id", s.id},
                      {"problem", s.spec.problemId},
                      {"version", s.version.load()},
                      {"events_posted", s.lineCount},
                      {"closed", s.closed}};
  if (!s.spec.repositoryName.empty()) j["repository"] = s.spec.repositoryName;
  if (full) {
    j["events"] = s.lines;
    nlohmann::json outputs = nlohmann::json::array();
    for (const LoggedEvent& e : s.log->kept()) outputs.push_back(nlohmann::json::parse(e.data));
    j["outputs"] = std::move(outputs);
  }
  return j;
}

std::optional<nlohmann::json> SessionBoard::describe(const std::string& id) const {
  const auto session = find(id);
  if (!session) return std::nullopt;
  const std::lock_guard lock(session->mutex);
  return describeSession(*session, true);
}

std::vector<nlohmann::json> SessionBoard::list() const {
  std::vector<std::shared_ptr<Session>> all;
  {
    const std::lock_guard lock(mutex_);
    for (const auto& [id, s] : sessions_) all.push_back(s);
  }
  std::vector<nlohmann::json> out;
  for (const auto& s : all) {
    const std::lock_guard lock(s->mutex);
    out.push_back(describeSession(*s, false));
  }
  return out;
}

std::shared_ptr<const EventLog> SessionBoard::outputs(const std::string& id) const {
  const auto session = find(id);
  return session ? session->log : nullptr;
}

std::optional<nlohmann::json> SessionBoard::close(const std::string& id) {
  std::shared_ptr<Session> session;
  {
    const std::lock_guard lock(mutex_);
    const auto it = sessions_.find(id);
    if (it == sessions_.end()) return std::nullopt;
    session = it->second;
    sessions_.erase(it);
  }
  session->cancel = true;  // before the lock: a post waits for no improvement
  const std::lock_guard lock(session->mutex);
  if (session->driver) {
    session->driver->finish();  // the improvement cut short, what was learned saved
    session->driver.reset();
  }
  session->closed = true;
  session->log->close();
  return describeSession(*session, true);
}

void SessionBoard::closeAll() {
  std::vector<std::string> ids;
  {
    const std::lock_guard lock(mutex_);
    for (const auto& [id, s] : sessions_) ids.push_back(id);
  }
  for (const std::string& id : ids) close(id);
}

std::size_t SessionBoard::count() const {
  const std::lock_guard lock(mutex_);
  return sessions_.size();
}

std::shared_ptr<SessionBoard::Session> SessionBoard::find(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second;
}

}  // namespace sbcorla::server
