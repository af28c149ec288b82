#include "server/server_fixture.hpp"

#include <fstream>
#include <sstream>
#include <utility>

#include <gtest/gtest.h>

#include "support/paths.hpp"

namespace sbcorla::test {

RunningServer::RunningServer(server::ServerOptions options) {
  options.port = 0;
  server_ = std::make_unique<server::PlanningServer>(std::move(options));
  server_->bind();
  serving_ = std::thread([this] { server_->serve(); });
}

RunningServer::~RunningServer() { stop(); }

void RunningServer::stop() {
  if (!serving_.joinable()) return;
  server_->stop();
  serving_.join();
}

std::unique_ptr<httplib::Client> RunningServer::client(const std::string& token) const {
  auto c = std::make_unique<httplib::Client>("127.0.0.1", port());
  c->set_read_timeout(120, 0);
  if (!token.empty()) c->set_bearer_token_auth(token.c_str());
  return c;
}

nlohmann::json bodyOf(const httplib::Result& res) {
  if (!res) {
    ADD_FAILURE() << "no response: " << httplib::to_string(res.error());
    return {};
  }
  try {
    return nlohmann::json::parse(res->body);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "not JSON (" << e.what() << "): " << res->body.substr(0, 300);
    return {};
  }
}

httplib::Result postJson(httplib::Client& client, const std::string& path, const nlohmann::json& body) {
  return client.Post(path.c_str(), body.dump(), "application/json");
}

namespace {

std::string fileText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

nlohmann::json dissertationTexts() {
  const auto dir = sourceDir() / "examples" / "dissertation";
  return {{"team", fileText(dir / "team.yaml")}, {"task", fileText(dir / "task.yaml")}};
}

nlohmann::json waitForJob(httplib::Client& client, const std::string& id, std::chrono::seconds patience) {
  const auto until = std::chrono::steady_clock::now() + patience;
  for (;;) {
    const auto res = client.Get(("/api/jobs/" + id).c_str());
    nlohmann::json job = bodyOf(res);
    const std::string state = job.value("state", "");
    if (state != "queued" && state != "running") return job;
    if (std::chrono::steady_clock::now() > until) {
      ADD_FAILURE() << "job " << id << " still " << state;
      return job;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::vector<StreamedEvent> readStream(httplib::Client& client, const std::string& path,
                                      const std::function<bool(const std::vector<StreamedEvent>&)>& enough) {
  std::vector<StreamedEvent> events;
  std::string pending;
  client.Get(path.c_str(), [&](const char* data, std::size_t size) {
    pending.append(data, size);
    for (std::size_t end; (end = pending.find("\n\n")) != std::string::npos;) {
      const std::string block = pending.substr(0, end);
      pending.erase(0, end + 2);
      StreamedEvent e;
      std::istringstream lines(block);
      for (std::string line; std::getline(lines, line);) {
        if (line.starts_with("event: ")) e.name = line.substr(7);
        if (line.starts_with("data: ")) e.data = nlohmann::json::parse(line.substr(6));
      }
      if (!e.name.empty()) events.push_back(std::move(e));
    }
    return !(enough && enough(events));
  });
  return events;
}

}  // namespace sbcorla::test
